// crush/campaign/design.hpp: the particle design of a campaign: one bonded grain for every test,
// or a packing recipe (shape, packing options, bond rule) packed once or afresh for each test.
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/concepts.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/agglomerate/orientation.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/campaign/parameters.hpp>
#include <crush/core/error.hpp>
#include <crush/core/random.hpp>

#include <concepts>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <utility>

namespace crush {

namespace detail {
/// FNV-1a (Fowler, Noll, Vo) over bytes: a fingerprint of a grain read from files.
inline void fnv1a(std::uint64_t& h, const void* data, std::size_t n) noexcept {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001B3ULL;  // FNV 64-bit prime
  }
}
}  // namespace detail

/// The 64-bit FNV-1a fingerprint of a grain's sub-spheres, bonds, reference lengths and diameter.
template <std::floating_point T>
std::uint64_t grain_fingerprint(const agglomerate<T>& g) noexcept {
  std::uint64_t h = 0xCBF29CE484222325ULL;  // FNV 64-bit offset basis
  for (const auto& c : g.centres)
    for (int k = 0; k < 3; ++k) {
      const T x = c[k];
      detail::fnv1a(h, &x, sizeof x);
    }
  detail::fnv1a(h, g.radii.data(), g.radii.size() * sizeof(T));
  for (const bond_pair& b : g.bonds) {
    detail::fnv1a(h, &b.i, sizeof b.i);
    detail::fnv1a(h, &b.j, sizeof b.j);
  }
  detail::fnv1a(h, g.bond_length.data(), g.bond_length.size() * sizeof(T));
  detail::fnv1a(h, &g.diameter, sizeof g.diameter);
  return h;
}

/// What a campaign tests: a grain, or how to make one. Per test k (seed s_k = stream_seed(master, k)):
///  - with new_packing_per_test, the recipe is packed with seed stream_seed(s_k, 1) and bonded;
///    otherwise every test uses the same grain (packed once with the recipe's own seed);
///  - with random_orientation, the grain is rotated uniformly on SO(3) by make_stream(s_k, 2).
/// A packed grain keeps its largest bonded fragment (a loose sub-sphere is dropped); less than
/// min_connected_fraction of the sub-spheres in it is an error.
template <std::floating_point T>
class particle_design {
 public:
  /// Packs a grain from packing options (the Shape is bound in); empty for a fixed grain.
  using packer_type = std::function<packing_result<T>(const packing_options<T>&)>;

  /// A bonded grain used as is (for instance read from CSV files); it must be connected.
  static particle_design from_grain(agglomerate<T> grain) {
    grain.validate();
    if (grain.bond_count() == 0) throw invalid_argument("campaign design: the grain has no bonds");
    require_connected(grain, "campaign design: the grain");
    particle_design d;
    d.grain_ = std::make_shared<const agglomerate<T>>(std::move(grain));
    d.params_.set("design.source", "grain");
    d.params_.set("design.n_spheres", static_cast<std::uint64_t>(d.grain_->size()));
    d.params_.set("design.n_bonds", static_cast<std::uint64_t>(d.grain_->bond_count()));
    char hex[17];
    const std::uint64_t h = grain_fingerprint(*d.grain_);
    for (int k = 0; k < 16; ++k) hex[k] = "0123456789abcdef"[(h >> (60 - 4 * k)) & 15u];
    hex[16] = '\0';
    d.params_.set("design.fingerprint", hex);
    return d;
  }

  /// A sphere of diameter d (m) packed with `packing` (count and/or radius, polydispersity; its
  /// seed makes the fixed packing) and bonded by `rule` (the paper's particle: d = 0.6 mm,
  /// 500 sub-spheres of radius 0.03 mm, interaction factor 1.1).
  static particle_design packed_sphere(T diameter, packing_options<T> packing,
                                       bond_rule<T> rule = bond_rule<T>::interaction_factor(default_interaction_factor<T>)) {
    require_positive("grain diameter", diameter, "m");
    campaign_parameters shape;
    shape.set("design.shape", "sphere");
    shape.set("design.diameter", diameter);
    return packed(sphere_shape<T>(diameter), packing, rule, shape);
  }

  /// Any Shape, packed by crush::pack. `shape_parameters` identify the shape in campaign.json
  /// (keys "design.shape", ...): two shapes with the same parameters must be the same shape.
  template <Shape S>
    requires std::same_as<typename S::value_type, T>
  static particle_design packed(S shape, packing_options<T> packing, bond_rule<T> rule,
                                const campaign_parameters& shape_parameters) {
    if (packing.count == 0 && !(packing.radius > T(0)))
      throw invalid_argument("campaign design: give the sub-sphere radius, the count, or both (both are 0)");
    particle_design d;
    d.packer_ = [shape = std::move(shape)](const packing_options<T>& o) { return pack(shape, o); };
    d.packing_ = packing;
    d.rule_ = rule;
    d.params_.set("design.source", "packing");
    for (const auto& [k, v] : shape_parameters.items()) d.params_.set_value(k, v);
    d.params_.set("design.count", static_cast<std::uint64_t>(packing.count));
    d.params_.set("design.radius", packing.radius);
    d.params_.set("design.polydispersity", packing.polydispersity);
    d.params_.set("design.inflation", packing.inflation);
    d.params_.set("design.max_iterations", static_cast<std::uint64_t>(packing.max_iterations));
    d.params_.set("design.jam", packing.jam);
    d.params_.set("design.bond_rule", rule.type == bond_rule<T>::kind::gap ? "gap" : "interaction_factor");
    d.params_.set("design.bond_value", rule.value);
    return d;
  }

  /// Pack afresh for every test (seed stream_seed(s_k, 1)) instead of once.
  particle_design& new_packing_per_test(bool on = true) {
    if (on && !packer_) throw invalid_argument("campaign design: new_packing_per_test needs a packing recipe, not a fixed grain");
    per_test_packing_ = on;
    return *this;
  }
  /// Rotate the grain of every test uniformly at random (stream 2 of the test's seed).
  particle_design& random_orientation(bool on = true) {
    orientation_ = on;
    return *this;
  }
  /// Smallest share of the packed sub-spheres that the bonded grain must keep (default 0.9).
  particle_design& min_connected_fraction(T f) {
    require_in_range("minimum connected fraction", f, T(0), T(1));
    min_connected_ = f;
    return *this;
  }

  bool is_packed() const noexcept { return static_cast<bool>(packer_); }  ///< made by a packing recipe
  bool packs_per_test() const noexcept { return per_test_packing_; }  ///< new_packing_per_test is on
  bool orients_per_test() const noexcept { return orientation_; }     ///< random_orientation is on
  /// True when every test uses the same grain (no per-test packing or orientation).
  bool same_grain_for_every_test() const noexcept { return !per_test_packing_ && !orientation_; }
  /// The packing recipe (its seed packs the shared grain); default options for a fixed grain.
  const packing_options<T>& packing() const noexcept { return packing_; }

  /// The parameters that define the design (campaign.json, under "design.").
  campaign_parameters parameters() const {
    campaign_parameters p = params_;
    if (packer_ && !per_test_packing_) p.set("design.packing_seed", packing_.seed);
    p.set("design.new_packing_per_test", per_test_packing_);
    p.set("design.random_orientation", orientation_);
    if (packer_) p.set("design.min_connected_fraction", min_connected_);
    return p;
  }

  /// The grain shared by the tests: the fixed grain, or the recipe packed with its own seed.
  /// With new_packing_per_test there is none (nullptr).
  std::shared_ptr<const agglomerate<T>> base_grain() const {
    if (grain_) return grain_;
    if (per_test_packing_) return nullptr;
    return std::make_shared<const agglomerate<T>>(packed_grain(packing_.seed, "the design's packing"));
  }

  /// The grain of the test of seed `test_seed`, from the shared grain `base` (nullptr with
  /// new_packing_per_test).
  agglomerate<T> grain_for_test(const agglomerate<T>* base, std::uint64_t test_seed) const {
    agglomerate<T> g = per_test_packing_ ? packed_grain(stream_seed(test_seed, 1), "the test's packing") : *base;
    if (orientation_) {
      random_engine e = make_stream(test_seed, 2);
      randomly_orient(g, e);
    }
    return g;
  }

 private:
  agglomerate<T> packed_grain(std::uint64_t seed, const char* what) const {
    packing_options<T> o = packing_;
    o.seed = seed;
    agglomerate<T> g = packer_(o).grain;
    const std::size_t packed_count = g.size();
    detect_bonds(g, rule_);
    g = keep_largest_fragment(g);
    if (static_cast<T>(g.size()) < min_connected_ * static_cast<T>(packed_count) || g.bond_count() == 0)
      throw invalid_argument(detail::cat("campaign design: ", what, " (seed ", seed, ") is not connected: its largest bonded "
                                         "fragment holds ", g.size(), " of ", packed_count,
                                         " sub-spheres; raise the interaction factor or pack more densely"));
    return g;
  }

  std::shared_ptr<const agglomerate<T>> grain_;
  packer_type packer_;
  packing_options<T> packing_{};
  bond_rule<T> rule_{};
  campaign_parameters params_;
  bool per_test_packing_ = false;
  bool orientation_ = false;
  T min_connected_ = T(0.9);
};

}  // namespace crush
