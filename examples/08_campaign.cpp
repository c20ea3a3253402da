// 08_campaign: a small Monte Carlo campaign: N diametral tests of one particle, each with its own
// bond strengths, their Weibull fit, and a resumed run.
//
// Usage: example_08_campaign [--full]
//   default: 60 tests of the 60-sub-sphere grain (a few seconds);
//   --full:  the paper's campaign: 600 tests of the paper's particle (4-9 s per test measured on
//            2 shared cores with the event solver: 20-45 min).
// Writes the campaign directory ./campaign (campaign.json, results.csv, summary.json,
// convergence.csv, survival.csv: what `crush campaign --out` writes); plot it with
//   /usr/bin/python3 scripts/plot_campaign.py campaign
//
// Test k of master seed S draws its bond strengths from the stream stream_seed(S, k): its result
// depends on (S, k) only, not on the threads nor on the order in which tests finish. That is what
// makes a campaign resumable: a stopped run leaves results.csv; running again with resume = true
// checks that the parameters are the same and runs only the missing tests.
#include <crush/agglomerate/packing.hpp>
#include <crush/campaign/campaign.hpp>
#include <crush/io/agglomerate_csv.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

using T = double;

int main(int argc, char** argv) try {
  const bool full = argc > 1 && std::string(argv[1]) == "--full";

  // 1. The particle design: a fixed grain (read here), or a packing recipe
  //    (particle_design::packed_sphere) that can also be re-packed for every test.
  crush::particle_design<T> design = [&] {
    if (full) {
      crush::packing_options<T> o;
      o.count = 500;
      o.radius = T(0.03e-3);
      return crush::particle_design<T>::packed_sphere(T(0.6e-3), o);  // interaction factor 1.1
    }
    const std::string dir = std::string(CRUSH_SOURCE_DIR) + "/tests/data/grains/";
    crush::agglomerate<T> g = crush::io::read_spheres_csv<T>(dir + "small60_spheres.csv");
    crush::io::read_bonds_csv<T>(dir + "small60_bonds.csv", g);
    return crush::particle_design<T>::from_grain(g);
  }();

  // 2. The bond strengths: the paper's rectified N(500 kPa, 700 kPa) for tension and shear (any
  //    StrengthDistribution, e.g. the one of example 03, or crush::strength_pair{normal, shear}).
  const crush::rectified_normal<T> strengths(T(500e3), T(700e3));

  // 3. The test: the event-driven solver with moments, seated grain (the campaign default of the
  //    crush program; example 07 compares the solvers).
  crush::test_setup<T> setup;
  setup.integrator = crush::integrator_kind::event;
  setup.moments = true;
  setup.seat = true;

  // 4. The campaign. First run: stop after 25 tests, as if interrupted.
  const std::filesystem::path dir = "campaign";
  std::filesystem::remove_all(dir);  // start afresh every time the example runs
  crush::campaign_options opt;
  opt.tests = full ? 600 : 60;
  opt.seed = 1;
  opt.threads = 2;
  opt.out = dir;
  opt.convergence_every = full ? 50 : 20;
  opt.max_new_tests = full ? 200 : 25;
  const crush::campaign_result<T> first = crush::run_campaign(design, strengths, setup, opt);
  std::printf("first run: %zu tests done, complete: %s\n", first.rows.size(), first.complete ? "yes" : "no");

  // 5. Resume: the same parameters (a change would throw crush::campaign_mismatch), the rest
  //    of the tests.
  opt.resume = true;
  opt.max_new_tests = 0;
  const crush::campaign_result<T> r = crush::run_campaign(design, strengths, setup, opt);
  std::printf("resumed: %zu results read back, %zu new tests, complete: %s\n", r.resume.rows_loaded, r.new_tests,
              r.complete ? "yes" : "no");

  // 6. The Weibull fit of sigma = F/d^2 over the tests (zeros, grains that carried nothing, are
  //    counted apart: they are not Weibull strengths).
  const crush::campaign_summary<T>& s = r.summary;
  if (!s.fit) {
    std::fprintf(stderr, "no fit: %s\n", s.fit_error.c_str());
    return 1;
  }
  std::printf("%zu strengths (%zu zeros): m = %.3f [%.3f, %.3f], sigma_0 = %.4g Pa [%.4g, %.4g] (%.0f %%)\n",
              s.n_fitted, s.n_zero, s.fit->m, s.bounds.m_low, s.bounds.m_high, s.fit->sigma0, s.bounds.sigma0_low,
              s.bounds.sigma0_high, 100 * s.confidence);
  std::printf("Anderson-Darling A^2 = %.3f; mean broken bonds %.1f of %.1f; %.2f s of tests\n", s.anderson_darling,
              s.bonds_broken_mean, s.bonds_initial_mean, s.test_seconds);
  std::printf("running fit (convergence.csv):\n");
  for (const auto& p : s.convergence)
    std::printf("  n = %4zu  m = %.3f [%.3f, %.3f]\n", p.n, p.fit.m, p.bounds.m_low, p.bounds.m_high);

  // The resumed campaign must equal a campaign run in one go: same rows, same fit.
  crush::campaign_options once = opt;
  once.out.clear();  // in memory only
  once.resume = false;
  const crush::campaign_result<T> ref = crush::run_campaign(design, strengths, setup, once);
  bool same = ref.rows.size() == r.rows.size();
  for (std::size_t k = 0; same && k < r.rows.size(); ++k) same = ref.rows[k].same_result(r.rows[k]);
  std::printf("resumed campaign == campaign in one run: %s\n", same ? "yes" : "NO");
  return same && r.complete ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "08_campaign: %s\n", e.what());
  return 1;
}
