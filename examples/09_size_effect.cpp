// 09_size_effect: larger grains are weaker. Weibull's weakest link (the paper's Eq. 2):
//   P_s(d) = exp(-(d/d0)^3 (sigma/sigma_0)^m)  =>  sigma_0*(d) = sigma_0 (d/d0)^(-3/m),
// so ln sigma_0* against ln d is a line of slope -3/m.
//
// Usage: example_09_size_effect [--full]
// Part 1 analyses tests/data/weibull/sizes.csv (strengths drawn from m = 2.1 at three diameters).
// Part 2 makes the same analysis of DEM campaigns: spheres of three diameters packed with sub-spheres
// of one radius (so the count grows as d^3), 20 tests each (--full: 200 tests of 0.3, 0.42 and
// 0.6 mm grains, up to 500 sub-spheres: hours).
// Grains of a few dozen sub-spheres are far from the many independent flaws that the weakest-link
// argument assumes: whether the small DEM grains follow Eq. 2 is reported, not required.
// Writes size_effect.csv (diameter_m, strength_Pa) of part 2; `crush fit --sizes` reads the same.
#include <crush/campaign/campaign.hpp>
#include <crush/io/csv.hpp>
#include <crush/stats/size_effect.hpp>

#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

using T = double;

// Prints the per-size fits, the fitted slope and the slope -3/m that Eq. 2 predicts.
static crush::stats::size_effect_fit<T> analyse(const std::vector<T>& d, const std::vector<T>& sigma) {
  const auto f = crush::stats::fit_size_effect<T>(d, sigma);
  for (const auto& g : f.per_size)
    std::printf("  d = %.3g mm: n = %3zu, m = %.2f [%.2f, %.2f], sigma_0* = %.4g Pa [%.4g, %.4g]\n",
                g.diameter * 1e3, g.n, g.fit.m, g.bounds.m_low, g.bounds.m_high, g.fit.sigma0, g.bounds.sigma0_low,
                g.bounds.sigma0_high);
  std::printf("  joint fit of Eq. 2 (d0 = %.3g mm): m = %.3f [%.3f, %.3f], sigma_0 = %.4g Pa\n", f.d0 * 1e3, f.joint.m,
              f.joint_bounds.m_low, f.joint_bounds.m_high, f.joint.sigma0);
  std::printf("  slope of ln sigma_0* on ln d: %.3f [%.3f, %.3f]; Eq. 2 predicts -3/m = %.3f [%.3f, %.3f]\n", f.slope,
              f.slope_low, f.slope_high, f.expected_slope, f.expected_slope_low, f.expected_slope_high);
  return f;
}

int main(int argc, char** argv) try {
  const bool full = argc > 1 && std::string(argv[1]) == "--full";

  // Part 1: the statistics alone, on data with a known answer.
  const auto table = crush::io::read_csv_file(std::string(CRUSH_SOURCE_DIR) + "/tests/data/weibull/sizes.csv");
  const auto d1 = table.numbers<T>(table.column_index("diameter"));
  const auto s1 = table.numbers<T>(table.column_index("strength"));
  std::printf("sizes.csv (drawn from m = 2.1, so the slope is -3/2.1 = -1.429):\n");
  const auto f1 = analyse(d1, s1);
  // The true slope within the 90 % bounds of the fitted one (fixed data: this is a fixed check).
  bool ok = f1.slope_low <= -3 / 2.1 && -3 / 2.1 <= f1.slope_high;

  // Part 2: DEM. Sub-spheres of radius 31 um; d from 0.24 to 0.36 mm (--full: 0.3 to 0.6 mm).
  const std::vector<T> diameters = full ? std::vector<T>{0.3e-3, 0.42e-3, 0.6e-3} : std::vector<T>{0.24e-3, 0.3e-3, 0.36e-3};
  crush::test_setup<T> setup;  // event-driven solver with moments, seated (example 08)
  setup.integrator = crush::integrator_kind::event;
  setup.moments = true;
  setup.seat = true;
  const crush::rectified_normal<T> strengths(T(500e3), T(700e3));
  std::vector<T> d2, s2;
  for (T d : diameters) {
    crush::packing_options<T> o;
    o.radius = T(31e-6);  // as many as fit: the count follows the volume
    o.seed = 7;
    const auto design = crush::particle_design<T>::packed_sphere(d, o);
    crush::campaign_options opt;  // in memory: no directory
    opt.tests = full ? 200 : 20;
    opt.seed = 1;
    opt.threads = 2;
    opt.convergence_every = 10;
    const auto r = crush::run_campaign(design, strengths, setup, opt);
    std::printf("d = %.3g mm: %.0f sub-spheres, %zu tests in %.1f s\n", d * 1e3, r.summary.n_spheres_mean,
                r.rows.size(), r.summary.wall_seconds);
    for (const auto& row : r.rows)
      if (row.sigma > 0) {  // a grain that carried nothing is not a Weibull strength
        d2.push_back(d);
        s2.push_back(row.sigma);
      }
  }
  std::ofstream out("size_effect.csv");
  out << "diameter_m,strength_Pa\n";
  for (std::size_t k = 0; k < d2.size(); ++k) out << d2[k] << ',' << s2[k] << '\n';
  std::printf("DEM campaigns:\n");
  const auto f2 = analyse(d2, s2);
  // Whether the DEM grains follow Eq. 2 is a finding, not a requirement: report it.
  const bool consistent = f2.slope_low <= f2.expected_slope_high && f2.expected_slope_low <= f2.slope_high;
  std::printf("slope and -3/m bounds overlap (consistent with Eq. 2): %s\n", consistent ? "yes" : "no");
  ok = ok && f2.per_size.size() == diameters.size();
  return ok ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "09_size_effect: %s\n", e.what());
  return 1;
}
