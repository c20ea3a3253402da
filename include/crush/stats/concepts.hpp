// crush/stats/concepts.hpp: what the statistics algorithms accept: samples of real numbers and
// Weibull estimators (callables turning a sample into a fit). No formulas here.
#pragma once

#include <concepts>
#include <cstddef>
#include <memory>
#include <ranges>
#include <span>
#include <type_traits>

namespace crush::stats {

template <std::floating_point T>
struct weibull_fit;

/// A contiguous, sized range of floating-point values (std::vector<double>, std::array, a span):
/// every function taking std::span<const T> also accepts one of these.
template <class R>
concept RealSample = std::ranges::contiguous_range<R> && std::ranges::sized_range<R> &&
                     std::floating_point<std::remove_cv_t<std::ranges::range_value_t<R>>>;

/// The scalar type of a RealSample.
template <RealSample R>
using sample_value_t = std::remove_cv_t<std::ranges::range_value_t<R>>;

/// True for std::span<const T>: the overloads taking a RealSample step aside for it.
template <class R>
inline constexpr bool is_const_span_v = false;
template <class T, std::size_t E>
inline constexpr bool is_const_span_v<std::span<const T, E>> = true;

/// A RealSample that is not already a std::span<const T>.
template <class R>
concept ConvertibleSample = RealSample<R> && !is_const_span_v<std::remove_cvref_t<R>>;

/// The sample as a span of const values.
template <RealSample R>
std::span<const sample_value_t<R>> as_sample(const R& r) noexcept {
  return {std::ranges::data(r), std::ranges::size(r)};
}

/// Right-censoring flags: a sized range of values convertible to bool (std::vector<bool> too).
template <class B>
concept CensoringFlags = std::ranges::sized_range<B> && std::ranges::input_range<B> &&
                         std::convertible_to<std::ranges::range_reference_t<const B&>, bool>;

/// Censoring flags as a std::span<const bool>: the range itself when it is contiguous bool
/// storage, otherwise a copy (std::vector<bool> packs its bits and has no such view).
class flags_view {
 public:
  /// Views `flags` if it is contiguous bool storage (it must then outlive this object); else copies them.
  template <CensoringFlags B>
  explicit flags_view(const B& flags) {
    if constexpr (std::convertible_to<const B&, std::span<const bool>>) {
      view_ = std::span<const bool>(flags);
    } else {
      copy_ = std::make_unique<bool[]>(std::ranges::size(flags));
      std::size_t i = 0;
      for (auto&& f : flags) copy_[i++] = static_cast<bool>(f);
      view_ = std::span<const bool>(copy_.get(), i);
    }
  }
  /// The flags, in the order of the range (true: censored).
  std::span<const bool> span() const noexcept { return view_; }

 private:
  std::unique_ptr<bool[]> copy_;
  std::span<const bool> view_;
};

/// A Weibull estimator: called with a sample, returns its fit. It must be equivariant under
/// x -> a x^b (m -> m/b, sigma0 -> a sigma0^b), as maximum likelihood and least squares on the
/// Weibull plot are: the parametric bootstrap relies on it to simulate standard samples only.
template <class E, class T>
concept WeibullEstimator = std::floating_point<T> && requires(const E& e, std::span<const T> x) {
  { e(x) } -> std::convertible_to<weibull_fit<T>>;
};

}  // namespace crush::stats
