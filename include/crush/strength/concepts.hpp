// crush/strength/concepts.hpp: what a bond-strength distribution must provide (DESIGN.md section 2).
// Sampling by inverse CDF on crush::uniform01 keeps the draws identical on every platform (no std distribution).
#pragma once

#include <crush/core/random.hpp>

#include <concepts>

namespace crush {

/// A distribution of bond strengths (a cohesion in Pa, or a force in N): a value type with
/// `value_type`, `sample(engine)` and the free functions `cdf(d, x)` and `mean(d)`, found by ADL
/// (Boost.Math's style). Shipped ones sample by inverse CDF from one crush::uniform01 per draw.
template <class D>
concept StrengthDistribution = requires(const D& d, random_engine& g, typename D::value_type x) {
  requires std::floating_point<typename D::value_type>;
  { d.sample(g) } -> std::same_as<typename D::value_type>;
  { cdf(d, x) } -> std::convertible_to<typename D::value_type>;
  { mean(d) } -> std::convertible_to<typename D::value_type>;
};

/// A StrengthDistribution with a free `quantile(d, p)`, p in (0, 1): needed to draw a bond's normal
/// and shear strengths from one uniform (strength_sampling::one_draw).
template <class D>
concept QuantileDistribution = StrengthDistribution<D> && requires(const D& d, typename D::value_type p) {
  { quantile(d, p) } -> std::convertible_to<typename D::value_type>;
};

}  // namespace crush
