// Benchmarks of crush/agglomerate: packing (FIRE relaxation to the requested radius and count) and
// bond detection (cell list) for 500 and 3000 sub-spheres (the paper) and 20 000 (feasibility).
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

// Radius for n sub-spheres at solid fraction phi in a grain of diameter d.
double radius_for(std::size_t n, double phi, double d) { return 0.5 * d * std::cbrt(phi / static_cast<double>(n)); }

crush::packing_options<double> paper_options(std::size_t n) {
  crush::packing_options<double> o;
  o.count = n;
  // The paper's radii for 500 and 3000; solid fraction 0.55 for 20 000.
  o.radius = n == 500 ? 0.030e-3 : n == 3000 ? 0.017e-3 : radius_for(n, 0.55, 0.6e-3);
  return o;
}

void bm_pack_sphere(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const crush::sphere_shape<double> s(0.6e-3);
  auto o = paper_options(n);
  std::uint64_t seed = 1;
  std::size_t iterations = 0;
  for (auto _ : state) {
    o.seed = seed++;
    auto r = crush::pack(s, o);
    iterations += r.report.iterations;
    benchmark::DoNotOptimize(r.grain.centres.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["fire_steps"] = benchmark::Counter(static_cast<double>(iterations) / static_cast<double>(state.iterations()));
}
BENCHMARK(bm_pack_sphere)->Arg(500)->Arg(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_pack_sphere)->Arg(20000)->Iterations(1)->Unit(benchmark::kMillisecond);

void bm_pack_mesh(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto s = crush::mesh_shape<double>::with_volume_diameter(crush::make_icosphere<double>(4), 0.6e-3);
  auto o = paper_options(n);
  for (auto _ : state) benchmark::DoNotOptimize(crush::pack(s, o).grain.centres.data());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
BENCHMARK(bm_pack_mesh)->Arg(500)->Arg(3000)->Unit(benchmark::kMillisecond);

void bm_bonds(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const crush::sphere_shape<double> s(0.6e-3);
  auto grain = crush::pack(s, paper_options(n)).grain;
  const auto rule = crush::bond_rule<double>::interaction_factor(1.1);
  for (auto _ : state) {
    crush::detect_bonds(grain, rule);
    benchmark::DoNotOptimize(grain.bonds.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["coordination"] = grain.coordination();
}
BENCHMARK(bm_bonds)->Arg(500)->Arg(3000)->Arg(20000)->Unit(benchmark::kMicrosecond);

void bm_connected_components(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const crush::sphere_shape<double> s(0.6e-3);
  auto grain = crush::pack(s, paper_options(n)).grain;
  crush::detect_bonds(grain, crush::bond_rule<double>::interaction_factor(1.1));
  crush::components c;
  crush::union_find uf;
  std::vector<std::uint8_t> intact(grain.bonds.size(), 1);
  for (auto _ : state) {
    crush::connected_components(grain.size(), grain.bonds, intact, c, uf);
    benchmark::DoNotOptimize(c.count);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * grain.bonds.size()));
}
BENCHMARK(bm_connected_components)->Arg(500)->Arg(3000)->Unit(benchmark::kMicrosecond);

}  // namespace
