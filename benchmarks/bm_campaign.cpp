// Throughput of a Monte Carlo campaign on 1 and 2 threads: the same 16 tests of the paper's
// particle (500 sub-spheres of radius 0.03 mm in 0.6 mm, bonds N(500 kPa, 700 kPa) rectified,
// solved by the campaigns' default engine, the event-driven solver with bond moments, about 1.5 s
// of CPU per test), run in memory by crush::run_campaign.
// BM_campaign_scaling runs the campaign on 1 thread and then on 2 in each iteration and reports
// the ratio of the two wall times (`speedup`, the goal is >= 1.8 on 2 free cores); run it with
// --benchmark_repetitions=5 for the median. BM_campaign/threads reports tests per second.
#include <crush/campaign/campaign.hpp>

#include <benchmark/benchmark.h>

#include <chrono>

namespace {

using namespace crush;

constexpr std::size_t tests = 16;

const particle_design<double>& paper_design() {
  static const particle_design<double> d = [] {
    packing_options<double> o;
    o.count = 500;
    o.radius = 0.03e-3;
    o.seed = 1;
    return particle_design<double>::packed_sphere(0.6e-3, o);
  }();
  return d;
}

test_setup<double> setup() {
  test_setup<double> s;
  s.integrator = integrator_kind::event;  // as `crush campaign` (docs/campaign.md)
  s.moments = true;
  return s;
}

double campaign_seconds(unsigned threads) {
  campaign_options o;
  o.tests = tests;
  o.seed = 1;
  o.threads = threads;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_campaign(paper_design(), rectified_normal<double>(500e3, 700e3), setup(), o);
  benchmark::DoNotOptimize(r.summary.n_done);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_campaign(benchmark::State& state) {
  const auto threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) state.SetIterationTime(campaign_seconds(threads));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * tests));
  state.counters["threads"] = threads;
}
BENCHMARK(BM_campaign)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_campaign_scaling(benchmark::State& state) {
  double one = 0, two = 0;
  for (auto _ : state) {
    one += campaign_seconds(1);
    two += campaign_seconds(2);
  }
  state.counters["seconds_1_thread"] = one / static_cast<double>(state.iterations());
  state.counters["seconds_2_threads"] = two / static_cast<double>(state.iterations());
  state.counters["speedup"] = one / two;  // throughput on 2 threads over throughput on 1
}
BENCHMARK(BM_campaign_scaling)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
