// 01_weibull_fit: fit a Weibull law to laboratory crushing strengths.
//
// Usage: example_01_weibull_fit [strengths.csv [column]]
//   Without arguments it reads tests/data/weibull/strengths.csv (60 strengths in Pa, column
//   "strength"). Any CSV with a header works: name the column that holds the strengths.
// Writes weibull_survival.csv (the Weibull-plot table) in the working directory; plot it with
//   /usr/bin/python3 scripts/plot_weibull.py --help   (it reads the same columns as `crush fit`).
//
// What it shows:
//   - the maximum-likelihood fit (m, sigma_0) of P_s = exp(-(sigma/sigma_0)^m) (Weibull 1951),
//   - its 90 % confidence bounds (pivotal quantities, ASTM C1239 / ISO 20501),
//   - the unbiased modulus b(n) m_hat,
//   - the least-squares fit on the Weibull plot, for comparison (the paper's method),
//   - the fit quality: Anderson-Darling A^2 and Kolmogorov-Smirnov D with bootstrap p-values.
// Only public headers are used: <crush/stats.hpp> and <crush/io/csv.hpp>.
#include <crush/io/csv.hpp>
#include <crush/stats.hpp>

#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

int main(int argc, char** argv) try {
  namespace st = crush::stats;
  const std::string path = argc > 1 ? argv[1] : std::string(CRUSH_SOURCE_DIR) + "/tests/data/weibull/strengths.csv";
  const std::string column = argc > 2 ? argv[2] : "strength";

  // 1. Read the strengths. read_csv_file skips '#' comment lines and detects the header; a bad
  //    field is an error naming the file, line and column.
  const crush::io::csv_table table = crush::io::read_csv_file(path);
  const std::vector<double> sigma = table.numbers<double>(table.column_index(column));
  std::printf("%zu strengths from %s\n", sigma.size(), path.c_str());

  // 2. Maximum likelihood: the estimator with the smallest spread (docs/weibull.md). The fit
  //    throws crush::invalid_argument on a sample that has no finite fit (a zero, no scatter...).
  const st::weibull_fit<double> mle = st::fit_weibull_mle(sigma);
  const st::weibull_bounds<double> b = st::confidence_bounds(mle, 0.90);
  std::printf("maximum likelihood: m = %.3f  [%.3f, %.3f]   sigma_0 = %.4g Pa  [%.4g, %.4g]  (90 %%)\n",
              mle.m, b.m_low, b.m_high, mle.sigma0, b.sigma0_low, b.sigma0_high);
  // m_hat is biased upwards for small n; b(n) m_hat is unbiased (ASTM C1239, table of b(n)).
  std::printf("unbiased modulus b(n) m_hat = %.3f\n", st::unbiased_modulus(mle));

  // 3. Least squares on the Weibull plot ln(-ln P_s) vs ln(sigma), Hazen positions (i-0.5)/n.
  const st::weibull_fit<double> ls = st::fit_weibull_ls(sigma, st::plotting_position::hazen);
  std::printf("least squares:      m = %.3f   sigma_0 = %.4g Pa   R^2 = %.4f\n", ls.m, ls.sigma0, ls.r_squared);

  // 4. Fit quality. With parameters estimated from the same sample, the textbook K-S p-value is
  //    too large (Lilliefors 1967); the parametric bootstrap re-fits every resample instead.
  const auto p = st::bootstrap_p_values(sigma, mle, /*resamples=*/400, /*seed=*/1);
  std::printf("Anderson-Darling A^2 = %.3f (bootstrap p = %.2f); K-S D = %.3f (bootstrap p = %.2f)\n",
              p.anderson_darling, p.anderson_darling_p, p.ks_statistic, p.ks_p);

  // 5. How many tests would pin m down to +-10 % (90 %)? The pivotal bounds answer it.
  std::printf("tests for a +-10 %% bound on m: %zu\n", st::required_sample_size(0.10, 0.90));

  // 6. The Weibull-plot table, for a plot or a spreadsheet.
  std::ofstream out("weibull_survival.csv");
  out << "strength,censored,rank,empirical_survival,fitted_survival,ln_strength,weibull_y\n";
  for (const auto& q : st::survival_table(sigma, mle))
    out << q.strength << ",0," << q.rank << ',' << q.empirical_survival << ',' << q.fitted_survival << ','
        << q.weibull_x << ',' << q.weibull_y << '\n';
  std::printf("wrote weibull_survival.csv\n");

  // The data file says it was drawn from m = 3.2, sigma_0 = 2.9 MPa: both should be in the bounds
  // (a 90 % interval misses the truth one time in ten; this sample is fixed, so the check is too).
  return (b.m_low <= 3.2 && 3.2 <= b.m_high && b.sigma0_low <= 2.9e6 && 2.9e6 <= b.sigma0_high) || argc > 1 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "01_weibull_fit: %s\n", e.what());
  return 1;
}
