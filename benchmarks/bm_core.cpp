// Benchmarks of the core: stream creation and uniform variates (they feed every bond sample).
#include <crush/core/random.hpp>

#include <benchmark/benchmark.h>

static void bm_make_stream(benchmark::State& state) {
  std::uint64_t k = 0;
  for (auto _ : state) {
    auto g = crush::make_stream(1, k++);
    benchmark::DoNotOptimize(g());
  }
}
BENCHMARK(bm_make_stream);

template <class T>
static void bm_uniform01(benchmark::State& state) {
  auto g = crush::make_stream(1, 0);
  for (auto _ : state) benchmark::DoNotOptimize(crush::uniform01<T>(g));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(bm_uniform01<float>);
BENCHMARK(bm_uniform01<double>);
BENCHMARK(bm_uniform01<long double>);
