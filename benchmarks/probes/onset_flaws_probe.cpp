// Probe (not built by CMake): the event-driven solver with the flaws (bonds of zero normal or shear
// strength) broken before the test, as FIRE and the explicit runs break them at the onset
// (docs/engine.md, "Flaws at the onset"), against the solver as it is, which breaks a flaw only
// when a demand first fails it. The grain with the flaws removed keeps its largest connected piece
// (the pieces cut off would be ejected at the first break: --event-loose eject). The campaign's
// settings: moments, tension-or-shear, rectified N(500, 700) kPa, make_stream(seed, 0),
// d = --diameter. docs/data/count-event/README.md. Reproduce with:
//   g++ -std=c++20 -O2 -DNDEBUG -Iinclude -isystem /usr/include/eigen3 benchmarks/probes/onset_flaws_probe.cpp -o /tmp/onset_flaws_probe
//   crush pack --diameter 0.6e-3 --count 2000 --radius 0.019843e-3 --out P
//   /tmp/onset_flaws_probe P/spheres.csv P/bonds.csv 0.6e-3 SEED...
#include <crush/agglomerate/connectivity.hpp>
#include <crush/core/random.hpp>
#include <crush/io/agglomerate_csv.hpp>
#include <crush/solve/event_driven.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace crush;

namespace {

// A flaw under tension_or_shear: a bond that any tension or any shear breaks.
bool is_flaw(const bond_strengths<double>& st, std::size_t b) { return !(st.normal[b] > 0 && st.shear[b] > 0); }

// The grain's bonds without the flaws, reduced to the largest connected piece (sub-spheres and
// bonds renumbered in order), with the strengths of the bonds kept.
std::pair<agglomerate<double>, bond_strengths<double>> without_flaws(const agglomerate<double>& g,
                                                                    const bond_strengths<double>& st) {
  std::vector<std::uint8_t> keep(g.bond_count());
  for (std::size_t b = 0; b < keep.size(); ++b) keep[b] = !is_flaw(st, b);
  const components c = connected_components(g.size(), g.bonds, keep);
  std::uint32_t big = 0;
  for (std::uint32_t k = 0; k < c.count; ++k)
    if (c.sizes[k] > c.sizes[big]) big = k;
  std::vector<std::uint32_t> id(g.size(), UINT32_MAX);
  agglomerate<double> out;
  out.diameter = g.diameter;
  for (std::size_t s = 0; s < g.size(); ++s)
    if (c.label[s] == big) {
      id[s] = static_cast<std::uint32_t>(out.centres.size());
      out.centres.push_back(g.centres[s]);
      out.radii.push_back(g.radii[s]);
    }
  bond_strengths<double> ost;
  for (std::size_t b = 0; b < g.bond_count(); ++b) {
    if (!keep[b] || id[g.bonds[b].i] == UINT32_MAX) continue;
    out.bonds.push_back({id[g.bonds[b].i], id[g.bonds[b].j]});
    out.bond_length.push_back(g.bond_length[b]);
    ost.normal.push_back(st.normal[b]);
    ost.shear.push_back(st.shear[b]);
  }
  return {std::move(out), std::move(ost)};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s spheres.csv bonds.csv diameter_m seed...\n", argv[0]);
    return 2;
  }
  agglomerate<double> g = io::read_spheres_csv<double>(argv[1]);
  io::read_bonds_csv<double>(argv[2], g);
  test_options<double> o;
  o.diameter = std::stod(argv[3]);
  event_options<double> ev;
  ev.moments = true;
  const rectified_normal<double> law(500e3, 700e3);
  std::printf("seed,sigma_Pa,reason,flaws_removed_sigma_Pa,flaws_removed_reason,flaws,spheres_kept,bonds_kept\n");
  for (int a = 4; a < argc; ++a) {
    const std::uint64_t seed = std::strtoull(argv[a], nullptr, 10);
    auto eng = make_stream(seed, 0);
    const auto st = sample_bond_strengths(g, law, law, eng);
    const auto as_is = event_driven_test<double>(g, material<double>{}, 1e12, o, tension_or_shear{}, ev).run(st);
    const auto [h, hst] = without_flaws(g, st);
    const auto first = event_driven_test<double>(h, material<double>{}, 1e12, o, tension_or_shear{}, ev).run(hst);
    std::size_t flaws = 0;
    for (std::size_t b = 0; b < g.bond_count(); ++b) flaws += is_flaw(st, b);
    std::printf("%llu,%.10g,%s,%.10g,%s,%zu,%zu,%zu\n", static_cast<unsigned long long>(seed), as_is.sigma,
                to_string(as_is.reason), first.sigma, to_string(first.reason), flaws, h.size(), h.bond_count());
    std::fflush(stdout);
  }
}
