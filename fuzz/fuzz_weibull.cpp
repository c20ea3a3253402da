// fuzz/fuzz_weibull.cpp: the Weibull estimators and what follows a fit (crush/stats) on numbers
// made of arbitrary bytes. Byte 0 chooses the scalar type (bit 0: float), censoring (bit 1: the
// low bit of each value's last byte), least squares (bit 2), its plotting positions (bits 3-4)
// and direction (bit 5), a size-effect fit (bit 6) and a bootstrap (bit 7); the rest are the raw
// bits of the values (8 bytes for double, 4 for float: NaN, infinities, subnormals, negatives).
// Contract: an estimator returns finite m > 0 and sigma0 > 0 or throws crush::invalid_argument
// (bad sample) or crush::numerical_error (a result not representable); bounds, fit quality,
// the survival table and the size effect keep their promises on every sample a fit accepts.
#include "fuzz_common.hpp"

#include <crush/stats.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <vector>

namespace {

namespace cs = crush::stats;
using crush::fuzz::require;

template <class T>
bool finite_positive(T v) {
  return std::isfinite(v) && v > T(0);
}

template <class T>
void check_bounds(const cs::weibull_bounds<T>& b) {
  // Every bound is finite or an overflow to infinity, never NaN; the order holds.
  require(!std::isnan(b.m_low) && !std::isnan(b.m_high) && !std::isnan(b.sigma0_low) && !std::isnan(b.sigma0_high),
          "a bound is NaN");
  require(b.m_low <= b.m_high && b.sigma0_low <= b.sigma0_high, "bounds out of order");
}

template <class T>
void check_fit(const cs::weibull_fit<T>& f, std::size_t n) {
  require(finite_positive(f.m), "fit: m not finite and > 0");
  require(finite_positive(f.sigma0), "fit: sigma0 not finite and > 0");
  require(!std::isnan(f.log_likelihood), "fit: log-likelihood is NaN");
  require(f.n == n && f.failures <= n && f.failures >= 1, "fit: counts");
}

template <class T>
void run(const std::uint8_t flags, std::span<const std::uint8_t> bytes) {
  constexpr std::size_t w = sizeof(T) == 4 ? 4 : 8;
  using U = std::conditional_t<w == 4, std::uint32_t, std::uint64_t>;
  const std::size_t n = std::min<std::size_t>(bytes.size() / w, 256);
  std::vector<T> x(n);
  const bool censor = flags & 2;
  std::unique_ptr<bool[]> cflags(new bool[n == 0 ? 1 : n]);
  std::size_t n_censored = 0;
  for (std::size_t i = 0; i < n; ++i) {
    U u;
    std::memcpy(&u, bytes.data() + w * i, w);
    std::memcpy(&x[i], &u, w);
    cflags[i] = censor && (bytes[w * i + w - 1] & 1);
    n_censored += cflags[i];
  }
  const std::span<const T> xs(x);
  const std::span<const bool> cs_flags = censor ? std::span<const bool>(cflags.get(), n) : std::span<const bool>{};
  const bool ls = flags & 4;
  const auto pos = static_cast<cs::plotting_position>(((flags >> 3) & 3) % 3);
  const auto dir = (flags & 32) ? cs::regression_direction::x_on_y : cs::regression_direction::y_on_x;

  cs::weibull_fit<T> f;
  try {
    f = ls ? cs::fit_weibull_ls<T>(xs, cs_flags, pos, dir) : cs::fit_weibull_mle<T>(xs, cs_flags);
  } catch (const crush::invalid_argument&) {
    return;
  } catch (const crush::numerical_error&) {
    return;
  }
  check_fit(f, n);
  const bool complete = n_censored == 0;

  try {
    const auto mle = ls ? cs::fit_weibull_mle<T>(xs, cs_flags) : f;
    check_fit(mle, n);
    check_bounds(cs::wald_bounds<T>(xs, cs_flags, mle, T(0.9)));
  } catch (const crush::numerical_error&) {
  }
  if (complete && !ls) {
    check_bounds(cs::confidence_bounds(f, T(0.9)));
    if (n >= 5) require(finite_positive(cs::unbiased_modulus(f)), "unbiased modulus not finite and > 0");
  }
  if (complete) {
    const T a2 = cs::anderson_darling<T>(xs, f);
    require(!std::isnan(a2), "A^2 is NaN");
    const auto ks = cs::kolmogorov_smirnov<T>(xs, f);
    require(ks.statistic >= T(0) && ks.statistic <= T(1), "KS D outside [0, 1]");
    require(ks.p_value >= T(0) && ks.p_value <= T(1), "KS p outside [0, 1]");
  }
  const auto table = cs::survival_table<T>(xs, cs_flags, f, pos);
  require(table.size() == n, "survival table size");
  for (const auto& p : table) require(p.fitted_survival >= T(0) && p.fitted_survival <= T(1), "fitted survival outside [0, 1]");

  if (complete && !ls && n >= 4) {
    try {
      const auto r = cs::running_fit<T>(xs, 2, T(0.9));
      require(!r.points.empty() && r.points.back().n == n, "running fit: last checkpoint");
    } catch (const crush::invalid_argument&) {  // an early checkpoint without scatter
    } catch (const crush::numerical_error&) {
    }
  }
  if (flags & 64) {  // two sizes: the first half at diameter 1, the rest at 2
    std::vector<T> d(n);
    for (std::size_t i = 0; i < n; ++i) d[i] = i < n / 2 ? T(1) : T(2);
    try {
      const auto e = cs::fit_size_effect<T>(d, xs, cs_flags, T(0), T(0.9));
      check_fit(e.joint, n);
      require(!std::isnan(e.slope) && !std::isnan(e.expected_slope), "size effect: slope is NaN");
    } catch (const crush::invalid_argument&) {
    } catch (const crush::numerical_error&) {
    }
  }
  if ((flags & 128) && complete && n <= 32) {
    const auto b = ls ? cs::bootstrap_bounds<T>(xs, T(0.9), 100, 1, cs::ls_estimator{pos, dir})
                      : cs::bootstrap_bounds<T>(xs, T(0.9), 100, 1);
    check_bounds(b);
    const auto p = ls ? cs::bootstrap_p_values<T>(xs, f, 100, 1, cs::ls_estimator{pos, dir})
                      : cs::bootstrap_p_values<T>(xs, f, 100, 1);
    require(p.anderson_darling_p > T(0) && p.anderson_darling_p <= T(1) && p.ks_p > T(0) && p.ks_p <= T(1),
            "bootstrap p outside (0, 1]");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::span<const std::uint8_t> rest(data + 1, size - 1);
  if (data[0] & 1) run<float>(data[0], rest);
  else run<double>(data[0], rest);
  return 0;
}
