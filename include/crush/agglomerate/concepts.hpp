// crush/agglomerate/concepts.hpp: what a grain shape must provide to be packed (the Shape concept).
// The boundary query is a signed distance (1-Lipschitz, Osher & Fedkiw 2003), which the packer uses to bound work.
#pragma once

#include <crush/core/vec3.hpp>

#include <concepts>

namespace crush {

/// The answer of a shape to "where is the boundary from p": the signed distance to the nearest
/// boundary point (> 0 inside, < 0 outside) and the outward unit normal there.
template <std::floating_point T>
struct boundary_query {
  T depth;           ///< m: distance from p to the boundary, positive inside the shape
  vec3<T> normal;    ///< outward unit normal at the boundary point nearest to p
};

/// A closed region of space that can be filled with sub-spheres. `query` must return an exact
/// signed distance (the packer relies on |depth(p) - depth(q)| <= |p - q|); `inradius` is the
/// radius of the largest ball inside the shape (exact or a lower bound, as documented);
/// `nominal_diameter` is the grain diameter d used for sigma = F / d^2.
template <class S>
concept Shape = requires(const S& s, const vec3<typename S::value_type>& p) {
  requires std::floating_point<typename S::value_type>;
  { s.query(p) } -> std::same_as<boundary_query<typename S::value_type>>;
  { s.contains(p) } -> std::same_as<bool>;
  { s.volume() } -> std::same_as<typename S::value_type>;
  { s.inradius() } -> std::same_as<typename S::value_type>;
  { s.nominal_diameter() } -> std::same_as<typename S::value_type>;
  { s.lower_corner() } -> std::same_as<vec3<typename S::value_type>>;
  { s.upper_corner() } -> std::same_as<vec3<typename S::value_type>>;
};

}  // namespace crush
