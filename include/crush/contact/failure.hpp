// crush/contact/failure.hpp: failure criteria of bonds, as policies. A bond law states the
// demand on a bond and its capacity in tension and in shear; a criterion decides if it breaks.
// Sources: YADE Law2_ScGeom6D_CohFrictPhys_CohesionMoment (tension OR shear); Tedesco et al.
// (the paper's wording, tension AND shear); LAMMPS BPM bond styles (linear interaction sum).
#pragma once

#include <concepts>
#include <cstdint>
#include <limits>

namespace crush {

/// How a bond ended: still intact, broken in tension, broken in shear.
enum class failure_mode : std::uint8_t { intact = 0, tension = 1, shear = 2 };

/// "intact", "tension" or "shear".
inline constexpr const char* to_string(failure_mode m) noexcept {
  switch (m) {
    case failure_mode::tension: return "tension";
    case failure_mode::shear: return "shear";
    default: return "intact";
  }
}

/// What a bond carries at one instant, in the units of its strengths (N for YADE's law, where
/// tension = -Fn and shear = |Fs|; the same ratios as stresses for a parallel bond).
template <std::floating_point T>
struct bond_demand {
  T tension;           ///< tensile demand; <= 0 when the bond is in compression
  T tension_capacity;  ///< >= 0; 0 is a flaw
  T shear;             ///< >= 0
  T shear_capacity;    ///< >= 0 (YADE: max(0, a_s + Fn tan(phi)))
};

/// A failure criterion: `crit(demand)` gives failure_mode::intact, failure_mode::tension or failure_mode::shear.
template <class C, class T = double>
concept FailureCriterion = std::floating_point<T> && requires(const C& c, const bond_demand<T>& d) {
  { c(d) } -> std::same_as<failure_mode>;
};

namespace detail {
/// True when the criterion never breaks a bond whose demands are both at or below capacity (it
/// lets bond laws skip work in the common case). A criterion says so with a static member
/// `holds_below_capacity = true`, or a member function of that name when it is known only at run
/// time; without either, the law always asks the criterion.
template <class C>
constexpr bool holds_below_capacity(const C& c) {
  if constexpr (requires { C::holds_below_capacity; } && !requires { c.holds_below_capacity(); })
    return C::holds_below_capacity;
  else if constexpr (requires { { c.holds_below_capacity() } -> std::convertible_to<bool>; })
    return c.holds_below_capacity();
  else
    return false;
}
}  // namespace detail

/// YADE's rule: a bond breaks when tension exceeds its capacity, or else when shear does.
/// Tension is checked first (as YADE does before updating the shear force).
struct tension_or_shear {
  static constexpr bool holds_below_capacity = true;  ///< never breaks a bond below both capacities
  /// failure_mode::tension if tension > tension_capacity, else shear if shear > shear_capacity.
  template <std::floating_point T>
  constexpr failure_mode operator()(const bond_demand<T>& d) const noexcept {
    if (d.tension > d.tension_capacity) return failure_mode::tension;  // YADE: -Fn > normalAdhesion
    if (d.shear > d.shear_capacity) return failure_mode::shear;        // YADE: |Fs| > maxFs
    return failure_mode::intact;
  }
};

/// The paper's wording: "contacts fall apart when both the tangential and normal adhesion are
/// exceeded". The reported mode is the one with the larger demand-to-capacity ratio.
struct tension_and_shear {
  static constexpr bool holds_below_capacity = true;  ///< never breaks a bond below both capacities
  /// Intact unless both demands exceed their capacities; then the mode of the larger ratio
  /// (tension on a tie).
  template <std::floating_point T>
  constexpr failure_mode operator()(const bond_demand<T>& d) const noexcept {
    if (!(d.tension > d.tension_capacity && d.shear > d.shear_capacity)) return failure_mode::intact;
    // Compare t/tc with s/sc without dividing (a capacity may be 0): t*sc >= s*tc.
    return d.tension * d.shear_capacity >= d.shear * d.tension_capacity ? failure_mode::tension
                                                                        : failure_mode::shear;
  }
};

/// LAMMPS BPM's linear interaction: breaks when max(tension,0)/tc + shear/sc >= 1. A zero
/// capacity makes its term infinite as soon as its demand is positive (a flaw).
struct linear_interaction_sum {
  /// Intact unless max(tension,0)/tension_capacity + shear/shear_capacity >= 1; then the mode of
  /// the larger term (tension on a tie).
  template <std::floating_point T>
  constexpr failure_mode operator()(const bond_demand<T>& d) const noexcept {
    const T t = d.tension > T(0) ? d.tension : T(0);
    const T inf = std::numeric_limits<T>::infinity();
    const T rt = d.tension_capacity > T(0) ? t / d.tension_capacity : (t > T(0) ? inf : T(0));
    const T rs = d.shear_capacity > T(0) ? d.shear / d.shear_capacity : (d.shear > T(0) ? inf : T(0));
    if (!(rt + rs >= T(1))) return failure_mode::intact;
    return rt >= rs ? failure_mode::tension : failure_mode::shear;
  }
};

/// The shipped criteria by name, for programs that choose one at run time.
enum class failure_rule : std::uint8_t { tension_or_shear, tension_and_shear, linear_interaction_sum };

/// "tension-or-shear", "tension-and-shear" or "linear-sum".
inline constexpr const char* to_string(failure_rule r) noexcept {
  switch (r) {
    case failure_rule::tension_and_shear: return "tension-and-shear";
    case failure_rule::linear_interaction_sum: return "linear-sum";
    default: return "tension-or-shear";
  }
}

/// One of the shipped criteria, chosen at run time (one instantiation instead of three; the
/// switch is on the rare path only, where a demand exceeds a capacity).
struct selectable_criterion {
  failure_rule rule = failure_rule::tension_or_shear;  ///< the criterion applied
  /// True unless the rule is linear_interaction_sum, which can break a bond below both capacities.
  constexpr bool holds_below_capacity() const noexcept { return rule != failure_rule::linear_interaction_sum; }
  /// The verdict of the criterion named by `rule`.
  template <std::floating_point T>
  constexpr failure_mode operator()(const bond_demand<T>& d) const noexcept {
    switch (rule) {
      case failure_rule::tension_and_shear: return tension_and_shear{}(d);
      case failure_rule::linear_interaction_sum: return linear_interaction_sum{}(d);
      default: return tension_or_shear{}(d);
    }
  }
};

/// A criterion under which no bond ever breaks (elastic checks, stiffness measurements).
struct unbreakable {
  static constexpr bool holds_below_capacity = true;  ///< never breaks a bond below both capacities
  /// Always failure_mode::intact.
  template <std::floating_point T>
  constexpr failure_mode operator()(const bond_demand<T>&) const noexcept {
    return failure_mode::intact;
  }
};

}  // namespace crush
