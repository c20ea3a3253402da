// Benchmarks of the Weibull statistics: the MLE of a 600-test campaign (the paper's sample size)
// per scalar type, bounds, a 1000-resample bootstrap, least squares, the multi-size fit, KS p-values.
#include <crush/stats.hpp>

#include <benchmark/benchmark.h>

#include <vector>

namespace cs = crush::stats;

namespace {

template <class T>
std::vector<T> sample(std::size_t n, T m = T(3.2), T sigma0 = T(2.9e6), std::uint64_t seed = 1) {
  auto g = crush::make_stream(seed, 0);
  std::vector<T> x(n);
  for (T& v : x) v = cs::sample_weibull(g, m, sigma0);
  return x;
}

}  // namespace

template <class T>
static void bm_mle(benchmark::State& state) {
  const auto x = sample<T>(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(cs::fit_weibull_mle(x));
  std::vector<T> y(x.size());
  cs::detail::shifted_logs<T>(x, *std::max_element(x.begin(), x.end()), y);
  state.counters["evaluations"] = cs::detail::solve_profile<T>(y, {}, {}).evaluations;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}
BENCHMARK(bm_mle<float>)->Arg(600);
BENCHMARK(bm_mle<double>)->Arg(30)->Arg(600)->Arg(100000);
BENCHMARK(bm_mle<long double>)->Arg(600);

static void bm_mle_censored(benchmark::State& state) {
  auto x = sample<double>(600);
  bool flags[600];
  for (std::size_t i = 0; i < 600; ++i) {
    flags[i] = x[i] > 3.5e6;
    if (flags[i]) x[i] = 3.5e6;
  }
  for (auto _ : state) benchmark::DoNotOptimize(cs::fit_weibull_mle<double>(x, std::span<const bool>(flags, 600)));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 600);
}
BENCHMARK(bm_mle_censored);

static void bm_least_squares(benchmark::State& state) {
  const auto x = sample<double>(600);
  for (auto _ : state) benchmark::DoNotOptimize(cs::fit_weibull_ls(x));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 600);
}
BENCHMARK(bm_least_squares);

static void bm_pivotal_bounds(benchmark::State& state) {
  const auto f = cs::fit_weibull_mle(sample<double>(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(cs::confidence_bounds(f, 0.9));
}
BENCHMARK(bm_pivotal_bounds)->Arg(57)->Arg(600);

static void bm_wald_bounds(benchmark::State& state) {
  const auto x = sample<double>(600);
  const auto f = cs::fit_weibull_mle(x);
  for (auto _ : state) benchmark::DoNotOptimize(cs::wald_bounds(x, f, 0.9));
}
BENCHMARK(bm_wald_bounds);

static void bm_bootstrap_bounds(benchmark::State& state) {
  const auto x = sample<double>(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(cs::bootstrap_bounds(x, 0.9, 1000, 7));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1000);  // resamples
}
BENCHMARK(bm_bootstrap_bounds)->Arg(30)->Arg(600)->Unit(benchmark::kMillisecond);

static void bm_bootstrap_p_values(benchmark::State& state) {
  const auto x = sample<double>(600);
  const auto f = cs::fit_weibull_mle(x);
  for (auto _ : state) benchmark::DoNotOptimize(cs::bootstrap_p_values(x, f, 1000, 7));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1000);
}
BENCHMARK(bm_bootstrap_p_values)->Unit(benchmark::kMillisecond);

static void bm_size_effect(benchmark::State& state) {
  // The paper's size study: 0.48, 0.60, 0.72 mm, 600 tests each, Eq. 2 with m = 2.1.
  std::vector<double> d, s;
  auto g = crush::make_stream(3, 0);
  for (double di : {0.48e-3, 0.60e-3, 0.72e-3})
    for (int i = 0; i < 600; ++i) {
      d.push_back(di);
      s.push_back(cs::sample_weibull(g, 2.1, 4e6 * std::pow(di / 0.6e-3, -3 / 2.1)));
    }
  for (auto _ : state) benchmark::DoNotOptimize(cs::fit_size_effect<double>(d, s));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1800);
}
BENCHMARK(bm_size_effect);

static void bm_joint_size_fit(benchmark::State& state) {
  std::vector<double> d, s;
  auto g = crush::make_stream(3, 0);
  for (double di : {0.48e-3, 0.60e-3, 0.72e-3})
    for (int i = 0; i < 600; ++i) {
      d.push_back(di);
      s.push_back(cs::sample_weibull(g, 2.1, 4e6 * std::pow(di / 0.6e-3, -3 / 2.1)));
    }
  for (auto _ : state) benchmark::DoNotOptimize(cs::fit_weibull_sizes<double>(d, s));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1800);
}
BENCHMARK(bm_joint_size_fit);

static void bm_goodness_of_fit(benchmark::State& state) {
  const auto x = sample<double>(600);
  const auto f = cs::fit_weibull_mle(x);
  for (auto _ : state) {
    benchmark::DoNotOptimize(cs::anderson_darling(x, f));
    benchmark::DoNotOptimize(cs::kolmogorov_smirnov(x, f));
  }
}
BENCHMARK(bm_goodness_of_fit);

static void bm_ks_p_value(benchmark::State& state) {
  // Exact Marsaglia–Tsang–Wang matrix power: cost ~ order^3 log n; order 2 floor(n d) + 1.
  const auto n = static_cast<std::size_t>(state.range(0));
  const double d = 0.9 / std::sqrt(static_cast<double>(n));
  for (auto _ : state) benchmark::DoNotOptimize(cs::kolmogorov_smirnov_p_value(n, d));
  state.counters["order"] = static_cast<double>(cs::kolmogorov_smirnov_matrix_order(n, d));
}
BENCHMARK(bm_ks_p_value)->Arg(30)->Arg(100)->Arg(600)->Arg(1000000);

static void bm_running_fit(benchmark::State& state) {
  const auto x = sample<double>(600);
  for (auto _ : state) benchmark::DoNotOptimize(cs::running_fit(x, 50, 0.9));
}
BENCHMARK(bm_running_fit);
