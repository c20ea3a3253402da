// benchmarks/weibull_tables.cpp: generates the pivotal-quantity tables of the Weibull maximum
// likelihood estimator (ASTM C1239 / ISO 20501 method) by Monte Carlo, multi-threaded, seeded.
//
// For a complete sample of size n, m_hat/m and m_hat ln(sigma0_hat/sigma0) have distributions that
// depend on n only (Thoman, Bain & Antle 1969, Technometrics 11:445), so they are simulated with
// m = sigma0 = 1. For each n the program draws rounds of 20 batches of samples, every batch from
// its own stream crush::make_stream(seed, n * 2^20 + batch) (the result does not depend on the
// number of threads), and stops when every factor's standard error, estimated by batch means
// (sd of the 20k batch estimates / sqrt(20k)), is below --target (relative), or after --max-rounds.
// Outputs: a header (include/crush/stats/detail/weibull_tables.hpp) and a CSV with the standard
// errors. Usage: weibull_tables [--seed S] [--threads T] [--n-max N] [--header FILE] [--csv FILE]
#include <crush/core/random.hpp>
#include <crush/stats/mle.hpp>
#include <crush/stats/weibull_sample.hpp>

#include <CLI/CLI.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numeric>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

constexpr std::array<double, 8> probabilities = {0.01, 0.025, 0.05, 0.10, 0.90, 0.95, 0.975, 0.99};
constexpr std::array<double, 4> levels = {0.80, 0.90, 0.95, 0.98};
constexpr int batches_per_round = 20;
constexpr int b_n_min = 5;  // E[m_hat] is infinite for n = 2 and its variance for n = 3: b(n) from 5 on

// Asymptotic variances (Fisher information of the Weibull law, Lawless 2003 Table 4.1 form):
// n Var(m_hat/m) -> 6/pi^2, n Var(m ln(sigma0_hat/sigma0)) -> 1 + 6 (1 - gamma)^2 / pi^2.
const double var_q = 6.0 / (std::numbers::pi * std::numbers::pi);
const double var_t =
    1.0 + 6.0 * (1.0 - std::numbers::egamma) * (1.0 - std::numbers::egamma) / (std::numbers::pi * std::numbers::pi);

struct estimate {
  double value = 0;
  double se = 0;  // standard error by batch means
  double rel() const { return value != 0 ? se / std::abs(value) : 0; }
};

struct row {
  int n = 0;
  long samples = 0;
  estimate b;
  std::array<estimate, 8> q, t;
  double max_rel_se() const {
    double r = n >= b_n_min ? b.rel() : 0;
    for (int k = 0; k < 8; ++k) r = std::max({r, q[k].rel(), t[k].rel()});
    return r;
  }
};

// Type-7 sample quantile (linear interpolation between order statistics, Hyndman & Fan 1996).
double quantile(std::vector<double>& v, double p) {
  const double h = (static_cast<double>(v.size()) - 1) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
  const double a = v[lo];
  if (lo + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(lo) + 1, v.end());
  return a + (h - static_cast<double>(lo)) * (b - a);
}

// What one batch contributes: its mean of m_hat and its quantiles of both pivots.
struct batch_result {
  double mean_m = 0;
  std::array<double, 8> q{}, t{};
};

// One batch: `count` samples of size n from stream (seed, n * 2^20 + batch), simulated with
// m = sigma0 = 1 through the library's own estimator (detail::fit_weibull_mle_into).
void run_batch(std::uint64_t seed, int n, int batch, int count, batch_result& out) {
  auto engine = crush::make_stream(seed, (static_cast<std::uint64_t>(n) << 20) + static_cast<std::uint64_t>(batch));
  std::vector<double> x(static_cast<std::size_t>(n)), work;
  std::vector<double> m_hat(static_cast<std::size_t>(count)), t_hat(static_cast<std::size_t>(count));
  for (std::size_t s = 0; s < m_hat.size(); ++s) {
    for (auto& v : x) v = crush::stats::sample_standard_weibull<double>(engine);
    const auto f = crush::stats::detail::fit_weibull_mle_into<double>(x, {}, work);
    m_hat[s] = f.m;
    t_hat[s] = f.m * std::log(f.sigma0);
  }
  out.mean_m = std::accumulate(m_hat.begin(), m_hat.end(), 0.0) / static_cast<double>(count);
  for (std::size_t k = 0; k < 8; ++k) {
    out.q[k] = quantile(m_hat, probabilities[k]);
    out.t[k] = quantile(t_hat, probabilities[k]);
  }
}

// The estimate of a factor is the mean of its batch estimates and its standard error is their
// standard deviation over sqrt(batches) (batch means). A batch of 50 000 samples biases a quantile
// by O(1/50 000) relative, far below the 0.1 % target, so pooling the batches gains nothing.
estimate batch_mean(const std::vector<batch_result>& batches, auto get) {
  const double k = static_cast<double>(batches.size());
  double mean = 0, ss = 0;
  for (const auto& b : batches) mean += get(b);
  mean /= k;
  for (const auto& b : batches) ss += (get(b) - mean) * (get(b) - mean);
  return {mean, std::sqrt(ss / (k - 1) / k)};
}

row simulate(int n, std::uint64_t seed, int threads, int batch_size, double target, int max_rounds) {
  std::vector<batch_result> batches;
  row r;
  r.n = n;
  for (int round = 0; round < max_rounds; ++round) {
    const int first = static_cast<int>(batches.size());
    batches.resize(batches.size() + batches_per_round);
    std::atomic<int> next{first};
    std::vector<std::thread> pool;
    for (int k = 0; k < threads; ++k)
      pool.emplace_back([&] {
        for (int b; (b = next.fetch_add(1)) < static_cast<int>(batches.size());)
          run_batch(seed, n, b, batch_size, batches[static_cast<std::size_t>(b)]);
      });
    for (auto& th : pool) th.join();

    r.samples = static_cast<long>(batches.size()) * batch_size;
    const estimate mean = batch_mean(batches, [](const batch_result& b) { return b.mean_m; });
    r.b = {1.0 / mean.value, mean.se / (mean.value * mean.value)};  // delta method
    for (std::size_t k = 0; k < 8; ++k) {
      r.q[k] = batch_mean(batches, [k](const batch_result& b) { return b.q[k]; });
      r.t[k] = batch_mean(batches, [k](const batch_result& b) { return b.t[k]; });
    }
    if (r.max_rel_se() <= target) break;
  }
  return r;
}

// Least squares of residual(n) on two basis functions over the rows with n >= n_lo.
template <class Res, class B1, class B2>
std::array<double, 2> fit2(const std::vector<row>& rows, int n_lo, Res res, B1 f1, B2 f2) {
  double a11 = 0, a12 = 0, a22 = 0, c1 = 0, c2 = 0;
  for (const auto& r : rows) {
    if (r.n < n_lo) continue;
    const double n = r.n, y = res(r), u = f1(n), v = f2(n);
    a11 += u * u, a12 += u * v, a22 += v * v, c1 += u * y, c2 += v * y;
  }
  const double det = a11 * a22 - a12 * a12;
  return {(c1 * a22 - c2 * a12) / det, (a11 * c2 - a12 * c1) / det};
}

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(9) << v;
  return os.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Monte Carlo tables of the Weibull MLE pivotal quantities (ASTM C1239 method)"};
  std::uint64_t seed = 20251;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int n_max = 120;
  int batch_size = 50000;
  int dense_to = 50;
  int step = 5;
  int max_rounds = 200;
  double target = 0.001;
  std::vector<int> check_n = {200, 400};
  std::string header_path = std::string(CRUSH_SOURCE_DIR) + "/include/crush/stats/detail/weibull_tables.hpp";
  std::string csv_path = std::string(CRUSH_SOURCE_DIR) + "/tests/data/weibull/pivotal_tables.csv";
  app.add_option("--seed", seed, "master seed");
  app.add_option("--threads", threads, "worker threads")->check(CLI::PositiveNumber);
  app.add_option("--n-max", n_max, "largest tabulated n (every n from 2)")->check(CLI::Range(10, 1000));
  app.add_option("--dense-to", dense_to, "every n up to this one, then every --step")->check(CLI::PositiveNumber);
  app.add_option("--step", step, "spacing of n beyond --dense-to")->check(CLI::PositiveNumber);
  app.add_option("--batch", batch_size, "samples per batch (20 batches per round)")->check(CLI::PositiveNumber);
  app.add_option("--max-rounds", max_rounds, "rounds at most per n")->check(CLI::PositiveNumber);
  app.add_option("--target", target, "relative standard error to reach for every factor");
  app.add_option("--check", check_n, "sizes beyond --n-max simulated to validate the asymptotic formulas");
  app.add_option("--header", header_path, "output header");
  app.add_option("--csv", csv_path, "output CSV");
  CLI11_PARSE(app, argc, argv);

  const auto start = std::chrono::steady_clock::now();
  std::vector<row> rows, checks;
  double worst = 0;
  for (int n = 2; n <= n_max; n += (n < dense_to ? 1 : step)) {
    rows.push_back(simulate(n, seed, threads, batch_size, target, max_rounds));
    worst = std::max(worst, rows.back().max_rel_se());
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "n=%4d samples=%9ld max rel se=%.5f%%  q05=%.5f q95=%.5f t05=%.5f t95=%.5f b=%.5f  [%.0f s]\n", n,
                 rows.back().samples, 100 * rows.back().max_rel_se(), rows.back().q[2].value, rows.back().q[5].value,
                 rows.back().t[2].value, rows.back().t[5].value, rows.back().b.value, el);
  }
  for (int n : check_n) {
    checks.push_back(simulate(n, seed, threads, batch_size, target, max_rounds));
    std::fprintf(stderr, "check n=%d samples=%ld max rel se=%.5f%%\n", n, checks.back().samples,
                 100 * checks.back().max_rel_se());
  }

  // Asymptotic formulas beyond n_max (Cornish–Fisher form: the O(n^-1/2) term is fixed by the
  // Fisher information, the O(1/n) and O(n^-3/2) terms are fitted on n >= n_fit):
  //   q_p(n) = 1 + z_p sqrt(var_q / n) + a/n + c/n^1.5,  t_p(n) = z_p sqrt(var_t / n) + a/n + c/n^1.5,
  //   b(n)   = 1 + a/n + c/n^2.
  const int n_fit = std::max(20, n_max / 3);
  boost::math::normal_distribution<double> normal;
  std::array<double, 8> z{};
  std::array<std::array<double, 2>, 8> qc{}, tc{};
  for (std::size_t k = 0; k < 8; ++k) {
    z[k] = boost::math::quantile(normal, probabilities[k]);
    qc[k] = fit2(rows, n_fit, [&](const row& r) { return r.q[k].value - 1 - z[k] * std::sqrt(var_q / r.n); },
                 [](double n) { return 1 / n; }, [](double n) { return std::pow(n, -1.5); });
    tc[k] = fit2(rows, n_fit, [&](const row& r) { return r.t[k].value - z[k] * std::sqrt(var_t / r.n); },
                 [](double n) { return 1 / n; }, [](double n) { return std::pow(n, -1.5); });
  }
  const auto bc = fit2(rows, n_fit, [](const row& r) { return r.b.value - 1; }, [](double n) { return 1 / n; },
                       [](double n) { return 1 / (n * n); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Worst deviation of the asymptotic formulas from the check rows, in units of the check's SE.
  double worst_dev = 0;
  for (const auto& c : checks)
    for (std::size_t k = 0; k < 8; ++k) {
      const double n = c.n;
      const double fq = 1 + z[k] * std::sqrt(var_q / n) + qc[k][0] / n + qc[k][1] * std::pow(n, -1.5);
      const double ft = z[k] * std::sqrt(var_t / n) + tc[k][0] / n + tc[k][1] * std::pow(n, -1.5);
      worst_dev = std::max({worst_dev, std::abs(fq - c.q[k].value) / std::abs(c.q[k].value),
                            std::abs(ft - c.t[k].value) / std::abs(c.t[k].value)});
    }

  std::ostringstream cmd;
  cmd << "weibull_tables --seed " << seed << " --n-max " << n_max << " --dense-to " << dense_to << " --step " << step << " --batch " << batch_size << " --max-rounds "
      << max_rounds << " --target " << target;

  {
    std::ofstream csv(csv_path);
    csv << "# Weibull MLE pivotal quantities by Monte Carlo: " << cmd.str() << "\n";
    csv << "# kind: table (used for n <= " << n_max << ") or check (beyond, validates the asymptotic formulas)\n";
    csv << "# se_*: standard errors by batch means; b is NaN where E[m_hat] is infinite or too heavy-tailed (n < 5)\n";
    csv << "kind,n,samples,b,se_b";
    for (double p : probabilities) csv << ",q_" << p << ",se_q_" << p;
    for (double p : probabilities) csv << ",t_" << p << ",se_t_" << p;
    csv << "\n";
    auto put = [&](const char* kind, const row& r) {
      csv << kind << ',' << r.n << ',' << r.samples << ',' << (r.n >= b_n_min ? num(r.b.value) : "nan") << ','
          << (r.n >= b_n_min ? num(r.b.se) : "nan");
      for (std::size_t k = 0; k < 8; ++k) csv << ',' << num(r.q[k].value) << ',' << num(r.q[k].se);
      for (std::size_t k = 0; k < 8; ++k) csv << ',' << num(r.t[k].value) << ',' << num(r.t[k].se);
      csv << "\n";
    };
    for (const auto& r : rows) put("table", r);
    for (const auto& r : checks) put("check", r);
  }
  {
    std::ofstream h(header_path);
    h << "// crush/stats/detail/weibull_tables.hpp: Monte Carlo tables of the Weibull MLE pivotal quantities\n"
         "// (ASTM C1239 / ISO 20501 method; Thoman, Bain & Antle 1969). Generated, do not edit: see docs/weibull.md.\n"
         "#pragma once\n\n"
         "// Made by: "
      << cmd.str() << "\n// Wall time " << std::fixed << std::setprecision(0) << wall << " s on " << threads
      << " threads. Largest relative standard error of any tabulated factor: " << std::setprecision(4)
      << 100 * worst << " %;\n// largest relative deviation of the asymptotic formulas from the check rows: "
      << 100 * worst_dev << " %.\n"
      << std::defaultfloat
      << "// Row n: b = 1/E[m_hat/m] (0: not tabulated, n < 5), q[k], t[k] = quantiles of m_hat/m and\n"
         "// m_hat ln(sigma0_hat/sigma0) at probabilities[k].\n\n"
         "namespace crush::stats::detail::weibull_tables {\n\n"
         "struct row {\n  int n;\n  double b;\n  double q[8];\n  double t[8];\n};\n\n"
      << "inline constexpr int n_min = 2;\ninline constexpr int n_max = " << n_max << ";\n"
      << "inline constexpr int b_n_min = " << b_n_min << ";\n"
      << "inline constexpr double probabilities[8] = {";
    for (std::size_t k = 0; k < 8; ++k) h << (k ? ", " : "") << probabilities[k];
    h << "};\ninline constexpr double levels[4] = {";
    for (std::size_t k = 0; k < 4; ++k) h << (k ? ", " : "") << levels[k];
    h << "};\n// Standard normal quantiles z_p at probabilities[k].\ninline constexpr double z[8] = {";
    for (std::size_t k = 0; k < 8; ++k) h << (k ? ", " : "") << num(z[k]);
    h << "};\n// n Var(m_hat/m) and n Var(m ln(sigma0_hat/sigma0)) as n -> infinity (Fisher information).\n"
      << "inline constexpr double var_q = " << num(var_q) << ";\ninline constexpr double var_t = " << num(var_t)
      << ";\n// Beyond n_max: q_p(n) = 1 + z_p sqrt(var_q/n) + q_coef[k][0]/n + q_coef[k][1]/n^1.5,\n"
      << "// t_p(n) = z_p sqrt(var_t/n) + t_coef[k][0]/n + t_coef[k][1]/n^1.5, b(n) = 1 + b_coef[0]/n + b_coef[1]/n^2,\n"
      << "// coefficients fitted by least squares on the rows with n >= " << n_fit << ".\n";
    h << "inline constexpr double q_coef[8][2] = {";
    for (std::size_t k = 0; k < 8; ++k) h << (k ? ", " : "") << "{" << num(qc[k][0]) << ", " << num(qc[k][1]) << "}";
    h << "};\ninline constexpr double t_coef[8][2] = {";
    for (std::size_t k = 0; k < 8; ++k) h << (k ? ", " : "") << "{" << num(tc[k][0]) << ", " << num(tc[k][1]) << "}";
    h << "};\ninline constexpr double b_coef[2] = {" << num(bc[0]) << ", " << num(bc[1]) << "};\n\n";
    auto put = [&](const row& r) {
      h << "    {" << r.n << ", " << (r.n >= b_n_min ? num(r.b.value) : "0") << ", {";
      for (std::size_t k = 0; k < 8; ++k) h << (k ? ", " : "") << num(r.q[k].value);
      h << "}, {";
      for (std::size_t k = 0; k < 8; ++k) h << (k ? ", " : "") << num(r.t[k].value);
      h << "}},\n";
    };
    h << "inline constexpr row rows[] = {\n";
    for (const auto& r : rows) put(r);
    h << "};\n\n// Simulated beyond n_max to validate the asymptotic formulas (tests compare them).\n"
         "inline constexpr row check_rows[] = {\n";
    for (const auto& r : checks) put(r);
    h << "};\n\n}  // namespace crush::stats::detail::weibull_tables\n";
  }
  std::printf("%s\nwall time %.0f s, %d threads; worst relative SE %.4f %%; asymptotic formula vs checks %.4f %%\n",
              cmd.str().c_str(), wall, threads, 100 * worst, 100 * worst_dev);
  std::printf("wrote %s and %s\n", header_path.c_str(), csv_path.c_str());
  return 0;
}
