// crush/campaign/strengths.hpp: the bond strengths of one test of a campaign, drawn from a
// StrengthModel (crush/strength/sampling.hpp; YADE's area rule, C min(R1,R2)^2).
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/campaign/concepts.hpp>
#include <crush/core/random.hpp>
#include <crush/strength/bond_strengths.hpp>
#include <crush/strength/sampling.hpp>

#include <concepts>
#include <variant>

namespace crush {

/// Normal and shear strengths from two laws (a plain StrengthDistribution serves both).
template <StrengthDistribution N, StrengthDistribution S = N>
struct strength_pair {
  N normal;  ///< law of the normal (tensile) cohesion of a bond, Pa
  S shear;   ///< law of the shear cohesion of a bond, Pa
};

/// Fills `out` with one sample of bond strengths (N) for `grain` from `model`, drawing from
/// `engine` (per bond, in bond order: the normal then the shear value; or one draw for both).
template <std::floating_point T, StrengthModel M>
void sample_strengths(const M& model, const agglomerate<T>& grain, random_engine& engine, bond_strengths<T>& out,
                      strength_draw draw = strength_draw::independent) {
  if constexpr (StrengthDistribution<M>) {
    sample_bond_strengths(grain, model, model, engine, out, draw);
  } else if constexpr (detail::is_distribution_variant<M>::value) {
    std::visit([&](const auto& d) { sample_bond_strengths(grain, d, d, engine, out, draw); }, model);
  } else {
    sample_bond_strengths(grain, model.normal, model.shear, engine, out, draw);
  }
}

}  // namespace crush
