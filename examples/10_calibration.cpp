// 10_calibration: find the bond-strength law N(Av, SD) that gives a measured Weibull law
// (m*, sigma_0*): the inverse of examples 08-09.
//
// Usage: example_10_calibration
// (Small campaigns of 24 tests of the 60-sub-sphere grain, to stay short: the sampling error of m
// is then ~16 %; `crush calibrate` uses 300 tests per evaluation by default.)
// The idea (docs/theory.md, "Calibration"): with common random numbers z (same seeds), a bond's
// cohesion is max(0, Av + SD z) = Av max(0, 1 + (SD/Av) z). So
//   - at a fixed ratio r = SD/Av, every bond strength, hence (for a rate-independent solver) every
//     peak force, scales with Av: m does not change and sigma_0 is proportional to Av;
//   - m depends on r alone (the flaw share Phi(-1/r) and the scatter of the rest).
// Calibration is then a 1-D search of r for m*, and one rescaling Av <- Av sigma_0*/sigma_0.
// Part 1 checks both facts with campaigns (crush/campaign); part 2 runs crush's calibration
// (crush/calibrate/calibrate.hpp, `crush calibrate`) on a target made in part 1.
#include <crush/campaign/campaign.hpp>
#include <crush/io/agglomerate_csv.hpp>
#if __has_include(<crush/calibrate/calibrate.hpp>)
#include <crush/calibrate/calibrate.hpp>
#include <crush/calibrate/campaign_model.hpp>
#define HAVE_CALIBRATE 1
#endif

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

using T = double;

int main() try {
  const std::string dir = std::string(CRUSH_SOURCE_DIR) + "/tests/data/grains/";
  crush::agglomerate<T> g = crush::io::read_spheres_csv<T>(dir + "small60_spheres.csv");
  crush::io::read_bonds_csv<T>(dir + "small60_bonds.csv", g);
  const auto design = crush::particle_design<T>::from_grain(g);
  crush::test_setup<T> setup;  // the event-driven solver: rate-independent
  setup.integrator = crush::integrator_kind::event;
  setup.moments = true;
  setup.seat = true;
  crush::campaign_options opt;  // in memory
  opt.tests = 24;
  opt.seed = 1;                 // the same seeds at every (Av, SD): common random numbers
  opt.threads = 2;
  opt.convergence_every = 20;
  auto campaign = [&](T av, T sd) {
    const auto r = crush::run_campaign(design, crush::rectified_normal<T>(av, sd), setup, opt);
    if (!r.summary.fit) throw crush::error("no Weibull fit: " + r.summary.fit_error);
    std::printf("  Av = %4.0f kPa, SD = %4.0f kPa (r = %.2f): m = %.3f [%.3f, %.3f], sigma_0 = %.4g Pa\n", av / 1e3,
                sd / 1e3, sd / av, r.summary.fit->m, r.summary.bounds.m_low, r.summary.bounds.m_high,
                r.summary.fit->sigma0);
    return *r.summary.fit;
  };

  // Part 1a: doubling Av and SD together changes sigma_0 only.
  std::printf("scaling at fixed r = SD/Av:\n");
  const auto a = campaign(T(500e3), T(700e3));
  const auto b = campaign(T(1000e3), T(1400e3));
  // The bonds alone would scale exactly (a linear network between breaks); what does not scale
  // is the geometry: the gaps between the platens and the sub-spheres not yet touching them are
  // fixed lengths, so at twice the load more sub-spheres meet the platens. The proportionality is
  // therefore a first guess, which crush::calibrate checks and corrects (secant steps on Av).
  std::printf("  m ratio %.4f, sigma_0 ratio %.4f (2 if exactly proportional)\n", b.m / a.m, b.sigma0 / a.sigma0);

  // Part 1b: m as a function of r (at Av = 500 kPa; any Av gives the same m).
  std::printf("m against r = SD/Av:\n");
  const T ratios[] = {0.3, 0.7, 1.4};
  T m_of_r[3];
  for (int k = 0; k < 3; ++k) m_of_r[k] = campaign(T(500e3), T(500e3) * ratios[k]).m;
  // More scatter in the bonds, more scatter in the grains: m falls as r grows (a finding of the
  // paper, Fig. 7, reported here rather than required: 40 tests have a sampling error of ~13 %).
  std::printf("  m falls with r: %s\n", m_of_r[0] > m_of_r[1] && m_of_r[1] > m_of_r[2] ? "yes" : "no");

#ifdef HAVE_CALIBRATE
  // Part 2: calibrate to the law of r = 0.7, Av = 700 kPa, found in part 1b: m* = m(0.7) and
  // sigma_0* = sigma_0(0.7) x 700/500 (by part 1a). The answer is known: r = 0.7, Av = 700 kPa.
  const auto at = campaign(T(700e3), T(490e3));
  (void)m_of_r;
  crush::calibration_target<T> target{at.m, at.sigma0};
  crush::calibration_options c;
  c.ratio_min = 0.2;
  c.ratio_max = 2.0;
  c.scan_points = 3;
  c.tests = opt.tests;
  c.seed = opt.seed;  // the target's own seeds: the search can meet it exactly
  c.verify_tests = opt.tests;
  c.max_evaluations = 8;  // a short demonstration: the budget may end before the tolerances are met
  crush::campaign_model<T> model(design, setup, opt, "calibration");  // campaigns in ./calibration/...
  const crush::calibration_result<T> res = crush::calibrate(target, c, model);
  std::printf("calibration to m* = %.3f, sigma_0* = %.4g Pa: %s after %zu evaluations: Av = %.4g Pa, SD = %.4g Pa "
              "(r = %.3f)\n",
              target.m, target.sigma0, std::string(crush::name(res.status)).c_str(), res.model_calls, res.mean, res.sd,
              res.ratio);
  if (res.verification)
    std::printf("verification on fresh seeds: m = %.3f [%.3f, %.3f], sigma_0 = %.4g Pa [%.4g, %.4g]\n",
                res.verification->fit.m, res.verification->bounds.m_low, res.verification->bounds.m_high,
                res.verification->fit.sigma0, res.verification->bounds.sigma0_low, res.verification->bounds.sigma0_high);
  // With 24 tests per evaluation the m(r) curve is noisy and the budget small: "not_converged"
  // (best point kept) is a possible, honest outcome here. The target was made from a law inside
  // the searched range, so "unreachable" would be a failure.
  const bool calibrated = res.status != crush::calibration_status::unreachable && !res.evaluations.empty();
#else
  // Without crush/calibrate: the same by hand, linear interpolation of ln m on ln r.
  const T target_m = 0.5 * (m_of_r[0] + m_of_r[1]);
  const T r = std::exp(std::log(ratios[0]) + (std::log(target_m) - std::log(m_of_r[0])) /
                                              (std::log(m_of_r[1]) - std::log(m_of_r[0])) *
                                              (std::log(ratios[1]) - std::log(ratios[0])));
  std::printf("m* = %.3f: r = %.3f by interpolation; then Av = 500 kPa x sigma_0*/sigma_0(r)\n", target_m, r);
  const bool calibrated = r > ratios[0] && r < ratios[1];
#endif
  return calibrated ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "10_calibration: %s\n", e.what());
  return 1;
}
