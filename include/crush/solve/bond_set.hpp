// crush/solve/bond_set.hpp: the active bonds of a scene and the loop that steps them. The
// generic set stores each law's constants and history as structs and calls its scalar step();
// a law may provide a batched set (structure of arrays, a loop the compiler can vectorise),
// which must give the same numbers. No formulas here beyond those of the laws.
#pragma once

#include <crush/contact/concepts.hpp>
#include <crush/contact/kinematics.hpp>
#include <crush/core/vec3.hpp>

#include <cstdint>
#include <type_traits>
#include <vector>

namespace crush {

/// Where the bond loop reads the spheres' state: displacement, velocity, spin (AoS, 3 scalars
/// per sphere, contiguous), radius, and orientations when the law needs them.
template <std::floating_point T>
struct sphere_view {
  const T* u = nullptr;  ///< m, 3 per sphere
  const T* v = nullptr;  ///< m/s
  const T* w = nullptr;  ///< rad/s; nullptr without rotations
  const T* radius = nullptr;  ///< m, 1 per sphere
  const Eigen::Quaternion<T>* q = nullptr;  ///< nullptr unless the law needs orientations
};

/// Where a bond set may add the forces and torques of bonds that did nothing special this step
/// (flat arrays of 3 per sphere; torque nullptr without rotations).
template <std::floating_point T>
struct force_view {
  T* f = nullptr;  ///< N, 3 per sphere
  T* t = nullptr;  ///< N m, 3 per sphere; nullptr without rotations
};

/// The generic bond set: one struct of constants and one of history per bond.
template <class Law>
class generic_bond_set {
 public:
  using T = typename Law::value_type;            ///< scalar type of the law
  using bond_type = typename Law::bond_type;    ///< the law's per-bond constants
  using state_type = typename Law::state_type;  ///< the law's per-bond history

  /// Number of bonds in the set (active bonds; `b` below is a position in 0..size()-1).
  std::size_t size() const noexcept { return i_.size(); }
  /// Index of bond b's first sphere.
  std::uint32_t i(std::size_t b) const noexcept { return i_[b]; }
  /// Index of bond b's second sphere.
  std::uint32_t j(std::size_t b) const noexcept { return j_[b]; }
  /// Bond b's index into agglomerate::bonds (stable across compact()).
  std::uint32_t id(std::size_t b) const noexcept { return id_[b]; }
  /// Bond b's reference separation x0[j] - x0[i] (m).
  const vec3<T>& d0(std::size_t b) const noexcept { return d0_[b]; }
  /// A copy of bond b's constants.
  bond_type constants(std::size_t b) const noexcept { return c_[b]; }
  /// A copy of bond b's history.
  state_type state(std::size_t b) const noexcept { return s_[b]; }
  /// Replaces bond b's constants and history.
  void set(std::size_t b, const bond_type& c, const state_type& s) noexcept { c_[b] = c, s_[b] = s; }

  /// Reserves room for n bonds.
  void reserve(std::size_t n) {
    i_.reserve(n), j_.reserve(n), id_.reserve(n), d0_.reserve(n), c_.reserve(n), s_.reserve(n);
  }
  /// Appends a bond between spheres i and j with agglomerate index `id`, reference separation d0
  /// (m), constants and history; the two radii (m) are for batched sets, the generic one ignores them.
  void push(std::uint32_t i, std::uint32_t j, std::uint32_t id, const vec3<T>& d0, const bond_type& c,
            const state_type& s, T, T) {
    i_.push_back(i), j_.push_back(j), id_.push_back(id), d0_.push_back(d0), c_.push_back(c), s_.push_back(s);
  }

  /// Steps every bond; calls sink(b, response) for each, in order (the generic set does not
  /// use the force view: the sink accumulates).
  template <class Criterion, class Sink>
  void step_all(const typename Law::params_type& p, const sphere_view<T>& sv, T dt, const Criterion& crit,
                const force_view<T>&, Sink&& sink) {
    for (std::size_t b = 0; b < i_.size(); ++b) sink(b, Law::step(p, c_[b], s_[b], kinematics(sv, b), dt, crit));
  }

  /// Removes the bonds at the sorted positions `gone`, keeping the order of the others.
  void compact(const std::vector<std::uint32_t>& gone) {
    std::size_t out = 0, next = 0;
    for (std::size_t b = 0; b < i_.size(); ++b) {
      if (next < gone.size() && gone[next] == b) {
        ++next;
        continue;
      }
      if (out != b) i_[out] = i_[b], j_[out] = j_[b], id_[out] = id_[b], d0_[out] = d0_[b], c_[out] = c_[b], s_[out] = s_[b];
      ++out;
    }
    i_.resize(out), j_.resize(out), id_.resize(out), d0_.resize(out), c_.resize(out), s_.resize(out);
  }

  /// The pair kinematics of bond b from the spheres' current state.
  pair_kinematics<T> kinematics(const sphere_view<T>& sv, std::size_t b) const noexcept {
    return make_kinematics(sv, i_[b], j_[b], d0_[b]);
  }

  /// The pair kinematics of spheres i and j with reference separation d0 (m): separation, velocities,
  /// spins (zero without rotations), radii and, when present, orientations.
  static pair_kinematics<T> make_kinematics(const sphere_view<T>& sv, std::uint32_t i, std::uint32_t j,
                                            const vec3<T>& d0) noexcept {
    pair_kinematics<T> k;
    const std::size_t a = 3 * std::size_t{i}, c = 3 * std::size_t{j};
    k.d = d0 + vec3<T>(sv.u[c] - sv.u[a], sv.u[c + 1] - sv.u[a + 1], sv.u[c + 2] - sv.u[a + 2]);
    k.v1 = vec3<T>(sv.v[a], sv.v[a + 1], sv.v[a + 2]);
    k.v2 = vec3<T>(sv.v[c], sv.v[c + 1], sv.v[c + 2]);
    if (sv.w) {
      k.w1 = vec3<T>(sv.w[a], sv.w[a + 1], sv.w[a + 2]);
      k.w2 = vec3<T>(sv.w[c], sv.w[c + 1], sv.w[c + 2]);
    } else {
      k.w1.setZero();
      k.w2.setZero();
    }
    k.r1 = sv.radius[i];
    k.r2 = sv.radius[j];
    if (sv.q) {
      k.q1 = sv.q[i];
      k.q2 = sv.q[j];
    }
    return k;
  }

 private:
  std::vector<std::uint32_t> i_, j_, id_;
  std::vector<vec3<T>> d0_;  // m, x0[j] - x0[i]
  std::vector<bond_type> c_;
  std::vector<state_type> s_;
};

namespace detail {
template <class Law>
struct bond_set_of {
  using type = generic_bond_set<Law>;
};
/// A law opts into a batched set by specialising bond_set_of (see yade_cohesive_batch.hpp).
}  // namespace detail

/// The bond set a scene uses for Law: the generic one unless the law provides a batched set.
template <class Law>
using bond_set_for = typename detail::bond_set_of<Law>::type;

}  // namespace crush
