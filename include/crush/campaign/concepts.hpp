// crush/campaign/concepts.hpp: what a Monte Carlo campaign needs from its strength model and
// what its observers may provide (docs/campaign.md). No formulas.
#pragma once

#include <crush/strength/concepts.hpp>

#include <concepts>
#include <type_traits>
#include <variant>

namespace crush {

namespace detail {
template <class V>
struct is_distribution_variant : std::false_type {};
template <class... Ds>
struct is_distribution_variant<std::variant<Ds...>> : std::bool_constant<(StrengthDistribution<Ds> && ...)> {};
}  // namespace detail

/// Where the bond strengths of each test come from: one StrengthDistribution for both the normal
/// and the shear strength of every bond, a std::variant of StrengthDistributions (chosen at run
/// time), or an object with members `normal` and `shear` that are StrengthDistributions
/// (crush::strength_pair).
template <class M>
concept StrengthModel =
    StrengthDistribution<M> || detail::is_distribution_variant<M>::value || requires(const M& m) {
      requires StrengthDistribution<std::decay_t<decltype(m.normal)>>;
      requires StrengthDistribution<std::decay_t<decltype(m.shear)>>;
    };

}  // namespace crush
