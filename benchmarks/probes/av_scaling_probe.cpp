// Probe (not built by CMake): why sigma_0 grows faster than Av at fixed SD/Av under the event
// solver (docs/reproducing-the-paper.md, claim 8). The event solver is piecewise linear and its
// failure criteria are positively homogeneous in the forces, so a test with every strength scaled
// by c is the test with every platen gap, and every other length of the solver, divided by c, its
// forces and displacements multiplied by c. The lengths that do not scale: the gaps between the
// sub-spheres and the platens (the spheres that are not touching a platen at the start), the
// displacement cap, the free travel (the smallest radius: the most platen travel at zero
// stiffness, and the largest jump of a sphere at fixed displacement after a break, before the
// test ends as a mechanism; in the scaled frame it can only end a test earlier), and the
// solver's length tolerance (relative to max |u| + D, which contain the seating's rigid motion,
// so a fixed length). Prediction, if the gaps are the cause: a
// test in which no sub-sphere with a gap takes platen load before the peak, at either c, has
// peaks exactly in the ratio of the c; the tests whose peak is super-proportional are those in
// which more sub-spheres touch the platens at the peak. The first c is the reference of ratios.
//
// Each test k: the paper's particle (500 sub-spheres of 0.03 mm in a 0.6 mm sphere, interaction
// factor 1.1, packing seed 1), event solver with moments (the campaigns' default), strengths from
// make_stream(stream_seed(1, k), 0) as in crush::campaign_runner, rectified normal with Av =
// 500 kPa and SD = r Av, then scaled by each c. Reproduce with:
//   g++ -std=c++20 -O2 -DNDEBUG -Iinclude -isystem /usr/include/eigen3 benchmarks/probes/av_scaling_probe.cpp -o /tmp/av_probe
//   /tmp/av_probe R TESTS C1 C2 ...   (e.g. /tmp/av_probe 1.947 100 0.01 0.1 0.3 1 2 4)
//   PROBE_FIRST=50 /tmp/av_probe 1.947 100 ...   (tests 50-99 only, to split a run over processes)
//   PROBE_SOLVER=fire PROBE_SEAT=1 /tmp/av_probe 1.947 20 1 2   (FIRE: contacts not counted)
// Prints one CSV row per test and scale: k,c,peak_N,disp_at_peak_m,contacts_start,contacts_at_peak,
// gap_spheres_loaded_before_peak,reason. benchmarks/probes/av_scaling_summary.py makes the paired
// ratios, the Weibull fits and the plot from it.
#include <crush/campaign/design.hpp>
#include <crush/core/random.hpp>
#include <crush/fixture/configured_test.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using T = double;

// Records the platen contacts at the start and at the peak, and how many sub-spheres that did not
// touch a platen at the start carried platen force (overlap > 0) once the grain had been loaded
// (a force > 0 on the top platen at an earlier step) and before the peak. The equilibrium at a
// platen displacement is unique for a given set of intact bonds (the energy is convex), so the
// path scales with c exactly unless such a sphere takes load: spheres with zero gap may leave and
// come back (that scales), and the spheres that reach a platen before any load (to 1e-12 of the
// grain's height) are the seating, a rigid motion that is the same at every c, after which the
// forces are homogeneous in the travel beyond it. Overlaps from the observers' view:
// u_z + D - gap_top, -u_z - gap_bottom.
struct contact_watch {
  std::size_t start = 0, at_peak = 0, joins = 0, joins_at_peak = 0;
  T peak = -1, tol = 0;
  bool loaded = false;
  std::vector<T> gap_top, gap_bottom;  // m, at the start (platens at the grain's extremes, as the solver)
  std::vector<std::uint8_t> counted;   // sphere seated before the load or already counted
  template <class S>
  static constexpr bool event_view = requires(const S& s) { s.contacts_top(); };
  template <class S>
  void on_start(const S& s) {
    if constexpr (event_view<S>) {
      start = s.contacts_top() + s.contacts_bottom();
      const auto& p = s.particles();
      T zt = -1e300, zb = 1e300;
      for (std::size_t k = 0; k < p.size(); ++k) {
        zt = std::max(zt, p.x0[k].z() + p.radius[k]);
        zb = std::min(zb, p.x0[k].z() - p.radius[k]);
      }
      gap_top.resize(p.size());
      gap_bottom.resize(p.size());
      for (std::size_t k = 0; k < p.size(); ++k) {
        gap_top[k] = zt - (p.x0[k].z() + p.radius[k]);
        gap_bottom[k] = (p.x0[k].z() - p.radius[k]) - zb;
      }
      tol = T(1e-12) * (zt - zb);
      counted.assign(p.size(), 0);
    }
  }
  template <class S>
  void on_step(const S& s, const crush::step_info<T>& i) {
    std::size_t now = 0;
    // Set before the scan: a sphere that reaches a platen at the first report with a force is
    // joining a loaded grain, not seating.
    loaded = loaded || i.force_top > T(0);
    if constexpr (event_view<S>) {
      now = s.contacts_top() + s.contacts_bottom();
      const auto& p = s.particles();
      const T d = s.displacement();
      for (std::size_t k = 0; k < p.size(); ++k) {
        if (counted[k]) continue;
        const T ot = p.u[k].z() + d - gap_top[k], ob = -p.u[k].z() - gap_bottom[k];
        if (!loaded) {  // seating: these spheres are part of the unloaded start
          if (ot > -tol || ob > -tol) counted[k] = 1;
        } else if ((gap_top[k] > 0 && ot > 0) || (gap_bottom[k] > 0 && ob > 0)) {
          counted[k] = 1;
          ++joins;
        }
      }
    }
    if (i.force_top > peak) {
      peak = i.force_top;
      at_peak = now;
      joins_at_peak = joins;
    }
  }
};

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: av_probe R TESTS C1 C2 ...\n");
    return 2;
  }
  auto positive = [](const char* what, const char* text) {
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (end == text || *end != '\0' || !(v > 0) || !std::isfinite(v)) {
      std::fprintf(stderr, "av_probe: %s must be a finite number > 0, got '%s'\n", what, text);
      std::exit(2);
    }
    return T(v);
  };
  const T r = positive("R (SD/Av)", argv[1]);
  const T tests = positive("TESTS", argv[2]);
  const auto n = static_cast<std::size_t>(tests);
  if (T(n) != tests) {
    std::fprintf(stderr, "av_probe: TESTS must be a whole number, got '%s'\n", argv[2]);
    return 2;
  }
  std::vector<T> cs;
  for (int a = 3; a < argc; ++a) cs.push_back(positive("a scale factor c", argv[a]));

  crush::packing_options<T> p;
  p.count = 500;
  p.radius = T(0.03e-3);
  p.seed = 1;
  const auto design = crush::particle_design<T>::packed_sphere(T(0.6e-3), p);
  const auto grain = design.base_grain();
  // --solver event --moments --max-strain 0.3 (the calibration runs), or, with the environment
  // variable PROBE_SOLVER=fire, FIRE at its defaults; PROBE_SEAT=1 seats the grain first.
  crush::test_setup<T> setup;
  setup.test.max_strain = T(0.3);
  setup.moments = true;
  const char* solver = std::getenv("PROBE_SOLVER");
  const bool fire = solver && std::string(solver) == "fire";
  setup.integrator = fire ? crush::integrator_kind::fire : crush::integrator_kind::event;
  const char* seat = std::getenv("PROBE_SEAT");
  setup.seat = seat && std::string(seat) == "1";
  std::fprintf(stderr, "solver %s, seat %d\n", fire ? "fire" : "event", setup.seat ? 1 : 0);
  const crush::configured_test<T> test(*grain, setup);
  const T av = T(500e3);
  const crush::rectified_normal<T> law(av, r * av);

  std::printf("k,c,peak_N,disp_at_peak_m,contacts_start,contacts_at_peak,gap_spheres_loaded_before_peak,reason\n");
  const char* first_env = std::getenv("PROBE_FIRST");  // tests PROBE_FIRST .. TESTS-1 (to split a run)
  const std::size_t first = first_env ? std::strtoul(first_env, nullptr, 10) : 0;
  for (std::size_t k = first; k < n; ++k) {
    crush::random_engine e = crush::make_stream(crush::stream_seed(1, k), 0);
    const crush::bond_strengths<T> base = crush::sample_bond_strengths(*grain, law, law, e);
    for (std::size_t j = 0; j < cs.size(); ++j) {
      crush::bond_strengths<T> s = base;
      for (auto& x : s.normal) x *= cs[j];
      for (auto& x : s.shear) x *= cs[j];
      contact_watch w;
      const crush::test_result<T> res = test.run(s, w);
      std::printf("%zu,%g,%.9g,%.6g,%zu,%zu,%zu,%s\n", k, cs[j], res.peak_force, res.displacement_at_peak, w.start,
                  w.at_peak, w.joins_at_peak, crush::to_string(res.reason));
      std::fflush(stdout);  // the rows so far survive an interrupted run
    }
  }
}
