// 07_quasi_static: the same grain and bond strengths under three solvers: the explicit engine,
// FIRE quasi-static loading, and the event-driven sequentially linear solver.
//
// Usage: example_07_quasi_static [--full]
//   default: the 60-sub-sphere test grain; --full: the paper's particle (500 sub-spheres),
//   explicit solver at 0.1 mm/s excluded (several minutes per test; see example 05 --full).
// Writes quasi_static.csv (solver, peak_N, sigma_Pa, displacement_at_peak_m, bonds_broken, seconds).
//
// Why: at the paper's platen speed the explicit solver needs millions of time steps per test.
// The load is slow enough to be quasi-static, so one may instead
//   - FIRE (Bitzek et al. 2006): move the platen by small increments and relax the grain to
//     equilibrium after each (crush/solve/fire.hpp); same nonlinear laws; the bonds that break
//     at an equilibrium release their load by the explicit dynamics at fixed platen;
//   - the event-driven solver (Rots et al. 2008, sequentially linear analysis): the bonded network
//     is linear between two breaks, so the platen displacement of the next break is found
//     exactly, the factorised stiffness matrix updated by rank-1 changes (crush/solve/event_driven.hpp;
//     docs/event-driven.md). On the paper's particle with moments (--full, 2 shared cores, 2026-12-13):
//     FIRE 11 s, the event-driven solver 2 s.
// All three need the bending and twisting moments: without them, the network left after the
// flaws break is a mechanism (docs/engine.md).
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/orientation.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/contact/yade_cohesive.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/io/agglomerate_csv.hpp>
#include <crush/solve/event_driven.hpp>
#include <crush/solve/fire.hpp>
#include <crush/solve/integrators.hpp>
#include <crush/solve/scene.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

using T = double;

int main(int argc, char** argv) try {
  const bool full = argc > 1 && std::string(argv[1]) == "--full";
  crush::agglomerate<T> grain;
  if (full) {
    crush::packing_options<T> o;
    o.count = 500;
    o.radius = T(0.03e-3);
    grain = crush::pack(crush::sphere_shape<T>(T(0.6e-3)), o).grain;
    crush::detect_bonds(grain, crush::bond_rule<T>::interaction_factor(T(1.1)));
  } else {
    const std::string dir = std::string(CRUSH_SOURCE_DIR) + "/tests/data/grains/";
    grain = crush::io::read_spheres_csv<T>(dir + "small60_spheres.csv");
    crush::io::read_bonds_csv<T>(dir + "small60_bonds.csv", grain);
  }
  // Between frictionless platens a grain resting on one sub-sphere rolls away when squeezed:
  // rotate it first to a stable seat (a local minimum of its height; DESIGN.md 3, item 7).
  crush::seat_stably(grain);
  crush::random_engine engine = crush::make_stream(3, 0);
  const crush::rectified_normal<T> law_pa(T(500e3), T(700e3));
  const crush::bond_strengths<T> strengths = crush::sample_bond_strengths(grain, law_pa, law_pa, engine);

  using scene = crush::scene<T, crush::yade_features, crush::yade_cohesive<T, true>, crush::tension_or_shear>;
  const scene::parameters params;  // YADE's defaults (example 05)
  crush::test_options<T> opts;     // the stop rules are the same for every solver
  opts.max_strain = T(0.05);
  std::ofstream out("quasi_static.csv");
  out << "solver,peak_N,sigma_Pa,displacement_at_peak_m,bonds_broken,seconds\n";
  auto report = [&](const char* name, const crush::test_result<T>& r) {
    std::printf("%-10s peak %.4g N at %.3g um, sigma %.4g Pa, %zu bonds broke, %.2f s, stopped by %s\n", name,
                r.peak_force, r.displacement_at_peak * 1e6, r.sigma, r.bonds_broken, r.wall_seconds,
                crush::to_string(r.reason));
    out << name << ',' << r.peak_force << ',' << r.sigma << ',' << r.displacement_at_peak << ',' << r.bonds_broken
        << ',' << r.wall_seconds << '\n';
  };

  // 1. Explicit (small grain only), slow enough that the peak is near its quasi-static value.
  if (!full) {
    crush::test_options<T> o = opts;
    o.velocity = T(2e-3);  // m/s
    const crush::diametral_test<scene> explicit_test(grain, params, o);
    report("explicit", explicit_test.run(strengths));
  }

  // 2. FIRE: load steps of increment_strain x d; each relaxed until the largest residual force
  //    is below force_tolerance x (kn x increment), every evaluation starting from the springs'
  //    history at the last equilibrium (the relaxation's path must not enter the incremental
  //    shear springs); the avalanche after a break runs the explicit damped dynamics at fixed
  //    platen (docs/theory.md). The flaws break at the onset (as they do within nanometres in an
  //    explicit run at any speed; docs/engine.md).
  crush::fire_relaxation fire;
  fire.options.increment_strain = 2e-5;
  const crush::diametral_test<scene, crush::fire_relaxation> fire_test(grain, params, opts, fire);
  const crush::test_result<T> rf = fire_test.run(strengths);
  report("fire", rf);

  // 3. Event-driven: the same material, platens and stop rules; moments switched on here.
  crush::event_options<T> ev;
  ev.moments = true;
  const crush::event_driven_test<T, crush::tension_or_shear> event_test(grain, params.spheres, params.platen_young,
                                                                        opts, {}, ev);
  const crush::event_result<T> re = event_test.run_detailed(strengths);
  report("event", re.test);
  std::printf("event solver: %llu events, %llu breaks, %llu linear solves, %llu factorisations, %llu rank-1 updates\n",
              static_cast<unsigned long long>(re.stats.events), static_cast<unsigned long long>(re.stats.breaks),
              static_cast<unsigned long long>(re.stats.solves), static_cast<unsigned long long>(re.stats.factorizations),
              static_cast<unsigned long long>(re.stats.rank1));

  // Single tests differ between the solvers (inertia, the equilibrium tolerance, the
  // linearisation, what a broken bond becomes: on this grain the peaks differ by up to a factor
  // 2.4); docs/validation.md compares them over campaigns. Here we require only that each found a peak.
  return rf.peak_force > 0 && re.test.peak_force > 0 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "07_quasi_static: %s\n", e.what());
  return 1;
}
