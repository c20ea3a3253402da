// crush/strength/sampling.hpp: per-test bond strengths (N) drawn for every bond of an agglomerate.
// Stress to force by an area rule; YADE CohFrictPhys: normalAdhesion = C_n min(R1,R2)^2 (no pi), same for shear.
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/core/random.hpp>
#include <crush/strength/bond_strengths.hpp>
#include <crush/strength/concepts.hpp>

#include <cmath>
#include <concepts>
#include <numbers>

namespace crush {

/// Area rules: the area (m^2) that turns a cohesion (Pa) into a strength (N) for a bond of radii r1, r2.
struct yade_area {  // YADE: min(R1, R2)^2, no pi (DESIGN.md section 3)
  /// YADE's rule min(r1, r2)^2 (m^2, no pi; DESIGN.md section 3).
  template <std::floating_point T>
  T operator()(T r1, T r2) const noexcept { return yade_bond_area(r1, r2); }
};
/// The cross-section of a parallel bond of radius min(R1, R2) (Potyondy & Cundall 2004).
struct disc_area {
  /// pi min(r1, r2)^2, m^2.
  template <std::floating_point T>
  T operator()(T r1, T r2) const noexcept { return std::numbers::pi_v<T> * yade_bond_area(r1, r2); }
};
/// The distributions are already forces (N).
struct force_units {
  /// Always 1: strengths are the distributions' draws.
  template <std::floating_point T>
  T operator()(T, T) const noexcept { return T(1); }
};

/// How the two strengths of a bond are drawn.
enum class strength_draw {
  independent,  ///< the paper: normal then shear, each from its own uniform
  one_draw      ///< one uniform per bond through both quantiles (comonotone: a weak bond is weak in both)
};

namespace detail {
template <class A, class T>
concept area_rule = requires(const A& a, T r) {
  { a(r, r) } -> std::convertible_to<T>;
};
}  // namespace detail

/// Fills `out` with the strengths (N) of every bond of `a`: draws from `normal` and `shear`
/// (cohesions in Pa unless the area rule is force_units) times the area rule. Deterministic for
/// the engine's state; allocation-free once `out` has the right size (call it once per test).
template <std::floating_point T, StrengthDistribution N, StrengthDistribution S, class Engine, class Area = yade_area>
  requires detail::area_rule<Area, T>
void sample_bond_strengths(const agglomerate<T>& a, const N& normal, const S& shear, Engine& engine,
                           bond_strengths<T>& out, strength_draw mode = strength_draw::independent,
                           const Area& area = {}) {
  const std::size_t nb = a.bonds.size();
  out.normal.resize(nb);
  out.shear.resize(nb);
  if (mode == strength_draw::one_draw) {
    if constexpr (QuantileDistribution<N> && QuantileDistribution<S>) {
      for (std::size_t b = 0; b < nb; ++b) {
        const T ar = static_cast<T>(area(a.radii[a.bonds[b].i], a.radii[a.bonds[b].j]));
        const T u = uniform01<T>(engine);
        out.normal[b] = ar * static_cast<T>(quantile(normal, static_cast<typename N::value_type>(u)));
        out.shear[b] = ar * static_cast<T>(quantile(shear, static_cast<typename S::value_type>(u)));
      }
      return;
    } else {
      throw invalid_argument("strength_draw::one_draw needs distributions with a free quantile(d, p)");
    }
  }
  for (std::size_t b = 0; b < nb; ++b) {
    const T ar = static_cast<T>(area(a.radii[a.bonds[b].i], a.radii[a.bonds[b].j]));
    out.normal[b] = ar * static_cast<T>(normal.sample(engine));
    out.shear[b] = ar * static_cast<T>(shear.sample(engine));
  }
}

/// The same, returning a fresh bond_strengths.
template <std::floating_point T, StrengthDistribution N, StrengthDistribution S, class Engine, class Area = yade_area>
  requires detail::area_rule<Area, T>
bond_strengths<T> sample_bond_strengths(const agglomerate<T>& a, const N& normal, const S& shear, Engine& engine,
                                        strength_draw mode = strength_draw::independent, const Area& area = {}) {
  bond_strengths<T> out;
  sample_bond_strengths(a, normal, shear, engine, out, mode, area);
  return out;
}

/// Turns cohesions (Pa) given per bond into strengths (N) by the area rule (for bonds read from a file).
template <std::floating_point T, class Area = yade_area>
bond_strengths<T> strengths_from_cohesion(const agglomerate<T>& a, const std::vector<T>& normal_pa,
                                          const std::vector<T>& shear_pa, const Area& area = {}) {
  if (normal_pa.size() != a.bonds.size() || shear_pa.size() != a.bonds.size())
    throw invalid_argument(detail::cat("cohesions: ", normal_pa.size(), " normal and ", shear_pa.size(),
                                       " shear values for ", a.bonds.size(), " bonds"));
  bond_strengths<T> out;
  out.normal.resize(a.bonds.size());
  out.shear.resize(a.bonds.size());
  for (std::size_t b = 0; b < a.bonds.size(); ++b) {
    const T ar = static_cast<T>(area(a.radii[a.bonds[b].i], a.radii[a.bonds[b].j]));
    out.normal[b] = ar * normal_pa[b];
    out.shear[b] = ar * shear_pa[b];
  }
  return out;
}

}  // namespace crush
