// Benchmarks of the event-driven sequentially linear solver on the paper's particle (the 488
// sub-spheres YADE packed, benchmarks/yade/data/paper_particle_spheres.csv; bonds at interaction
// factor 1.1; strengths rectified N(500, 700) kPa by YADE's area rule): time per test and what it
// met (events, breaks, solves, factorisations), and the cost of one factorisation, one solve and
// one bond's rank-k modification of the factor, against Eigen's SimplicialLDLT on the same matrix.
#include "yade/paper_particle.hpp"

#include <crush/agglomerate/bonds.hpp>
#include <crush/core/random.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/solve/event_driven.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <Eigen/SparseCholesky>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace {

using namespace crush;

template <class T>
const agglomerate<T>& paper_particle() {
  static const agglomerate<T> g = yade_data::paper_particle<T>();
  return g;
}

template <class T>
bond_strengths<T> sample(std::uint64_t seed) {
  auto eng = make_stream(seed, 0);
  const rectified_normal<T> d(T(500e3), T(700e3));
  return sample_bond_strengths(paper_particle<T>(), d, d, eng);
}

struct config {
  bool moments;
  avalanche_rule avalanche;
  factor_update update;
};

template <class T>
const event_driven_test<T>& solver(const config& c) {
  static std::map<std::tuple<bool, int, int>, std::unique_ptr<event_driven_test<T>>> cache;
  auto& slot = cache[{c.moments, static_cast<int>(c.avalanche), static_cast<int>(c.update)}];
  if (!slot) {
    event_options<T> ev;
    ev.moments = c.moments;
    ev.avalanche = c.avalanche;
    ev.update = c.update;
    slot = std::make_unique<event_driven_test<T>>(paper_particle<T>(), material<T>{}, T(1e12), test_options<T>{},
                                                  tension_or_shear{}, ev);
  }
  return *slot;
}

// One test per iteration, on bond samples 1, 2, ... (seeds of crush::make_stream); the counters
// are means per test.
template <class T>
void bm_test(benchmark::State& state, config c) {
  const auto& t = solver<T>(c);
  std::vector<bond_strengths<T>> samples;
  for (std::uint64_t s = 1; s <= 8; ++s) samples.push_back(sample<T>(s));
  std::size_t k = 0;
  double events = 0, breaks = 0, solves = 0, factors = 0, peak = 0, mech = 0, lost = 0, cap = 0;
  double tf = 0, tu = 0, ts = 0, tscan = 0;
  for (auto _ : state) {
    const auto r = t.run_detailed(samples[k++ % samples.size()]);
    events += static_cast<double>(r.stats.events);
    breaks += static_cast<double>(r.stats.breaks);
    solves += static_cast<double>(r.stats.solves);
    factors += static_cast<double>(r.stats.factorizations);
    peak += static_cast<double>(r.test.peak_force);
    mech += r.test.reason == stop_reason::mechanism;
    lost += r.test.reason == stop_reason::load_path_lost;
    cap += r.test.reason == stop_reason::displacement_cap;
    tf += r.stats.factor_seconds;
    tu += r.stats.update_seconds;
    ts += r.stats.solve_seconds;
    tscan += r.stats.scan_seconds;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["events"] = events / n;
  state.counters["breaks"] = breaks / n;
  state.counters["solves"] = solves / n;
  state.counters["factorizations"] = factors / n;
  state.counters["peak_mN"] = 1e3 * peak / n;
  state.counters["mechanism"] = mech / n;
  state.counters["load_path_lost"] = lost / n;
  state.counters["cap"] = cap / n;
  state.counters["factor_s"] = tf / n;
  state.counters["update_s"] = tu / n;
  state.counters["solve_s"] = ts / n;
  state.counters["scan_s"] = tscan / n;
  state.counters["unknowns"] = static_cast<double>(t.unknowns());
  state.counters["L_nonzeros"] = static_cast<double>(t.factor_nonzeros());
}

// The pieces, on the intact network's matrix (with moments: 4 pinned rigid modes).
template <class T>
const event_driven_test<T>& intact() {
  return solver<T>({true, avalanche_rule::most_overloaded, factor_update::low_rank});
}

void bm_factorize_own(benchmark::State& state) {
  const auto& t = intact<double>();
  sparse_ldlt<double> f = t.initial_factor();
  for (auto _ : state) benchmark::DoNotOptimize(f.factorize(t.initial_matrix(), t.unknown_scales()));
  state.counters["L_nonzeros"] = static_cast<double>(f.factor_nonzeros());
}

// Eigen's SimplicialLDLT (AMD, its own symbolic analysis reused) on the same matrix made
// definite by 1e-9 of each diagonal (it has no way to pin the null pivots; timing only).
void bm_factorize_eigen(benchmark::State& state) {
  const auto& t = intact<double>();
  const auto& f0 = t.initial_factor();
  const auto& ax = t.initial_matrix();
  std::vector<Eigen::Triplet<double>> tr;
  const auto& ap = f0.column_pointers();
  const auto& ai = f0.row_indices();
  for (int c = 0; c < f0.size(); ++c)
    for (int p = ap[static_cast<std::size_t>(c)]; p < ap[static_cast<std::size_t>(c) + 1]; ++p)
      tr.emplace_back(ai[static_cast<std::size_t>(p)], c,
                      ax[static_cast<std::size_t>(p)] * (ai[static_cast<std::size_t>(p)] == c ? 1 + 1e-9 : 1.0));
  Eigen::SparseMatrix<double> a(f0.size(), f0.size());
  a.setFromTriplets(tr.begin(), tr.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper> ldlt;
  ldlt.analyzePattern(a);
  for (auto _ : state) ldlt.factorize(a);
  state.counters["L_nonzeros"] = static_cast<double>(ldlt.matrixL().nestedExpression().nonZeros());
}

// The state and its rate: two right-hand sides, reset before each solve, so that every iteration
// solves the same system (solved in place again and again, they would be multiplied by K^-1 each
// time). `width` 1: the column-by-column sweep (sparse_ldlt::limit_supernodes), for the ratio
// against the supernodal one.
void bm_solve(benchmark::State& state, std::size_t width) {
  const auto& t = intact<double>();
  sparse_ldlt<double> f = t.initial_factor();
  f.limit_supernodes(width);
  const std::vector<double> b0(2 * t.unknowns(), 1.0);
  std::vector<double> b = b0;
  for (auto _ : state) {
    std::copy(b0.begin(), b0.end(), b.begin());
    f.solve_in_place(b.data(), 2);
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["supernodes"] = static_cast<double>(f.supernodes());
}

// One bond's six spring terms (normal, two shear, twist, two bending) removed and put back: two
// rank-6 modifications of the factor on the unknowns of a bond's two spheres (unit vectors: the
// cost does not depend on the values), averaged over 64 bonds.
void bm_bond_update(benchmark::State& state) {
  const auto& t = intact<double>();
  sparse_ldlt<double> f = t.initial_factor();
  const auto& g = paper_particle<double>();
  std::vector<std::vector<int>> idx;
  for (std::size_t b = 0; b < g.bond_count(); b += g.bond_count() / 64) {
    std::vector<int> v;
    for (int k = 0; k < 6; ++k) v.push_back(t.first_unknown(g.bonds[b].i) + k);
    for (int k = 0; k < 6; ++k) v.push_back(t.first_unknown(g.bonds[b].j) + k);
    idx.push_back(v);
  }
  std::vector<double> val(6 * 12, 0.0);
  for (int m = 0; m < 6; ++m) {
    val[static_cast<std::size_t>(m * 12 + m)] = -1;
    val[static_cast<std::size_t>(m * 12 + 6 + m)] = 1;
  }
  const std::vector<double> minus(6, -1e-3), plus(6, 1e-3);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& v = idx[k++ % idx.size()];
    f.modify(6, plus.data(), v.data(), val.data(), 12, t.unknown_scales());
    f.modify(6, minus.data(), v.data(), val.data(), 12, t.unknown_scales());
  }
}

// The fragment count that the event solver takes after every group of breaks (eject_loose, with
// loose pieces ejected; crush::fragment_statistics with labels): the paper's particle with the
// flaws of bond sample 1 broken (the bonds of zero normal or shear strength, 586 of 1449), to set
// against one solve (pieces/solve_two_rhs) or one bond's rank-6 modification, which every group needs.
void bm_fragment_statistics(benchmark::State& state) {
  const auto& g = paper_particle<double>();
  const auto st = sample<double>(1);
  std::vector<std::uint8_t> intact(g.bond_count(), 1);
  std::size_t flaws = 0;
  for (std::size_t b = 0; b < g.bond_count(); ++b)
    if (st.normal[b] == 0.0 || st.shear[b] == 0.0) intact[b] = 0, ++flaws;
  std::vector<std::uint32_t> labels;
  std::uint32_t main = 0;
  std::size_t fragments = 0;
  for (auto _ : state) {
    fragments = fragment_statistics(g, intact, &labels, &main).first;
    benchmark::DoNotOptimize(labels.data());
  }
  state.counters["bonds_broken"] = static_cast<double>(flaws);
  state.counters["fragments"] = static_cast<double>(fragments);
}

const int registered = [] {
  auto add = [](const char* name, config c) {
    benchmark::RegisterBenchmark(name, [c](benchmark::State& st) { bm_test<double>(st, c); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(8);
  };
  add("paper_test/no_moments/most_overloaded", {false, avalanche_rule::most_overloaded, factor_update::low_rank});
  add("paper_test/no_moments/all_overloaded", {false, avalanche_rule::all_overloaded, factor_update::low_rank});
  add("paper_test/moments/most_overloaded", {true, avalanche_rule::most_overloaded, factor_update::low_rank});
  add("paper_test/moments/all_overloaded", {true, avalanche_rule::all_overloaded, factor_update::low_rank});
  add("paper_test/moments/most_overloaded/refactorize", {true, avalanche_rule::most_overloaded, factor_update::refactorize});
  benchmark::RegisterBenchmark("pieces/factorize_own_ldlt", bm_factorize_own)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("pieces/factorize_eigen_simplicial_ldlt", bm_factorize_eigen)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("pieces/solve_two_rhs", bm_solve, sparse_ldlt<double>::max_super)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("pieces/solve_two_rhs/column_sweep", bm_solve, std::size_t{1})
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("pieces/bond_rank6_remove_and_restore", bm_bond_update)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("pieces/fragment_statistics", bm_fragment_statistics)->Unit(benchmark::kMicrosecond);
  return 0;
}();

}  // namespace
