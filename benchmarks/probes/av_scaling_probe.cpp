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
// gap_spheres_loaded_before_peak,reason; then, for each c != first, the ratio peak(c)/((c/c1) peak(c1)),
// split by whether a sub-sphere with a gap took platen load before the peak in either run.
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

struct row {
  T peak = 0, disp = 0;
  std::size_t c0 = 0, cpeak = 0, joins = 0;
  std::string reason;
};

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
  T peak = -1, zt = 0, zb = 0;
  bool loaded = false;
  std::vector<std::uint8_t> counted;  // sphere seated before the load or already counted
  template <class S>
  static constexpr bool event_view = requires(const S& s) { s.contacts_top(); };
  template <class S>
  void on_start(const S& s) {
    if constexpr (event_view<S>) {
      start = s.contacts_top() + s.contacts_bottom();
      const auto& p = s.particles();
      zt = -1e300;
      zb = 1e300;
      for (std::size_t k = 0; k < p.size(); ++k) {
        zt = std::max(zt, p.x0[k].z() + p.radius[k]);
        zb = std::min(zb, p.x0[k].z() - p.radius[k]);
      }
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
      const T d = s.displacement(), tol = T(1e-12) * (zt - zb);
      for (std::size_t k = 0; k < p.size(); ++k) {
        if (counted[k]) continue;
        const T gt = zt - (p.x0[k].z() + p.radius[k]), gb = (p.x0[k].z() - p.radius[k]) - zb;
        const T ot = p.u[k].z() + d - gt, ob = -p.u[k].z() - gb;
        if (!loaded) {  // seating: these spheres are part of the unloaded start
          if (ot > -tol || ob > -tol) counted[k] = 1;
        } else if ((gt > 0 && ot > 0) || (gb > 0 && ob > 0)) {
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
  const T r = std::strtod(argv[1], nullptr);
  const std::size_t n = std::strtoul(argv[2], nullptr, 10);
  std::vector<T> cs;
  for (int a = 3; a < argc; ++a) cs.push_back(std::strtod(argv[a], nullptr));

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

  std::vector<std::vector<row>> rows(cs.size(), std::vector<row>(n));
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
      rows[j][k] = {res.peak_force, res.displacement_at_peak, w.start, w.at_peak, w.joins_at_peak,
                    crush::to_string(res.reason)};
      std::printf("%zu,%g,%.9g,%.6g,%zu,%zu,%zu,%s\n", k, cs[j], res.peak_force, res.displacement_at_peak, w.start,
                  w.at_peak, w.joins_at_peak, rows[j][k].reason.c_str());
      std::fflush(stdout);
    }
  }
  for (std::size_t j = 1; j < cs.size(); ++j) {
    std::vector<T> none, some;
    double mean_c1 = 0, mean_cj = 0;
    for (std::size_t k = first; k < n; ++k) {
      const row& a = rows[0][k];
      const row& b = rows[j][k];
      const T ratio = b.peak / (cs[j] / cs[0] * a.peak);
      (a.joins == 0 && b.joins == 0 ? none : some).push_back(ratio);
      mean_c1 += static_cast<double>(a.cpeak);
      mean_cj += static_cast<double>(b.cpeak);
    }
    auto summary = [](const char* what, std::vector<T> v) {
      if (v.empty()) {
        std::printf("# %s: none\n", what);
        return;
      }
      std::sort(v.begin(), v.end());
      double m = 0;
      for (T x : v) m += std::log(x);
      std::printf("# %s: %zu tests, ratio min %.9g median %.9g max %.9g geometric mean %.6g\n", what, v.size(),
                  v.front(), v[v.size() / 2], v.back(), std::exp(m / static_cast<double>(v.size())));
    };
    std::printf("# c = %g against c = %g; mean platen contacts at the peak %.3g and %.3g\n", cs[j], cs[0],
                mean_cj / static_cast<double>(n - first), mean_c1 / static_cast<double>(n - first));
    summary("no sub-sphere with a gap loaded by a platen before either peak", none);
    summary("some loaded, before a peak", some);
  }
}
