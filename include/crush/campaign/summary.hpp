// crush/campaign/summary.hpp: the end of a campaign: Weibull fit of the strengths with pivotal
// bounds (ASTM C1239) and fit quality, the convergence table, summary.json, convergence.csv and survival.csv.
#pragma once

#include <crush/campaign/detail/json.hpp>
#include <crush/campaign/parameters.hpp>
#include <crush/campaign/result_store.hpp>
#include <crush/stats/bounds.hpp>
#include <crush/stats/convergence.hpp>
#include <crush/stats/goodness_of_fit.hpp>
#include <crush/stats/mle.hpp>
#include <crush/stats/survival.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace crush {

/// The statistics of a campaign's strengths (sigma = F/d^2 of the tests 0 .. n_tests-1).
template <std::floating_point T>
struct campaign_summary {
  static constexpr T nan = std::numeric_limits<T>::quiet_NaN();  ///< the "no value" of the fields below

  std::size_t n_tests = 0;     ///< tests of the campaign
  std::size_t n_done = 0;      ///< of them, finished
  bool complete = false;       ///< every test 0 .. n_tests-1 finished
  std::size_t n_fitted = 0;    ///< strengths in the fit (those > 0)
  std::size_t n_zero = 0;      ///< tests whose grain carried no force (sigma = 0: not a Weibull strength)
  T confidence = T(0.9);       ///< level of the bounds (two-sided)

  std::optional<stats::weibull_fit<T>> fit;  ///< maximum likelihood; empty when it cannot be made
  std::string fit_error;                     ///< why there is no fit
  stats::weibull_bounds<T> bounds{};         ///< pivotal, at `confidence`
  T m_unbiased = nan;                        ///< b(n) m_hat (n >= 5)
  T anderson_darling = nan;                  ///< A^2 of the fitted strengths against the fit
  stats::ks_result<T> ks{nan, nan};          ///< p-value for a fixed law: conservative for a fitted one

  std::size_t convergence_every = 50;  ///< checkpoint spacing of the convergence table, in tests
  std::vector<stats::running_point<T>> convergence;  ///< running fits of the first 50, 100, ... tests
  std::size_t stabilised_at = 0;  ///< n* of the rule of stats::running_fit_result; 0 without a fit
  bool stabilised = false;        ///< whether a checkpoint before the last one met the rule

  // The sample (tests 0 .. n_tests-1 that finished, zero strengths included); NaN or 0 when empty.
  /// @var sigma_mean
  /// Pa, mean strength.
  /// @var sigma_sd
  /// Pa, sample standard deviation of the strength (n - 1 divisor; 0 for one test).
  /// @var sigma_min
  /// Pa, smallest strength.
  T sigma_mean = nan, sigma_sd = nan, sigma_min = nan, sigma_max = nan;  ///< Pa, largest strength
  T peak_force_mean = nan;                                               ///< N, mean peak force
  /// @var bonds_initial_mean
  /// Mean number of bonds of the grains.
  /// @var bonds_broken_mean
  /// Mean number of broken bonds per test.
  /// @var bonds_broken_tension_mean
  /// Mean number of bonds broken in tension per test.
  /// @var bonds_broken_shear_mean
  /// Mean number of bonds broken in shear per test.
  /// @var fragments_mean
  /// Mean number of fragments at the end of a test.
  /// @var largest_fragment_fraction_mean
  /// Mean mass fraction of the largest fragment.
  /// @var steps_mean
  /// Mean number of loading steps per test.
  /// @var n_spheres_mean
  /// Mean number of sub-spheres of the grains.
  double bonds_initial_mean = 0, bonds_broken_mean = 0, bonds_broken_tension_mean = 0, bonds_broken_shear_mean = 0;
  double fragments_mean = 0, largest_fragment_fraction_mean = 0, steps_mean = 0, n_spheres_mean = 0;
  std::vector<std::pair<std::string, std::size_t>> stop_reasons;  ///< (to_string(reason), count) pairs

  // This run.
  double wall_seconds = 0;    ///< s, this run
  double test_seconds = 0;    ///< s, sum of the wall times of the tests run now
  unsigned threads = 1;       ///< worker threads per rank
  unsigned ranks = 1;         ///< MPI ranks
  std::size_t new_tests = 0;  ///< tests run now
  std::size_t resumed_tests = 0;  ///< tests read back from results.csv
  bool interrupted = false;       ///< this run stopped before every test was done

  campaign_parameters parameters;  ///< what defines the results (campaign.json)
  campaign_parameters info;        ///< recorded, not compared
};

/// The summary of `rows` (any order; rows of index >= n_tests are ignored).
template <std::floating_point T>
campaign_summary<T> summarize_campaign(std::vector<campaign_row<T>> rows, std::size_t n_tests, T confidence = T(0.9),
                                       std::size_t every = 50) {
  campaign_summary<T> s;
  s.n_tests = n_tests;
  s.confidence = confidence;
  s.convergence_every = every;
  std::erase_if(rows, [&](const campaign_row<T>& r) { return r.index >= n_tests; });
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  s.n_done = rows.size();
  s.complete = s.n_done == n_tests;

  std::vector<T> x;  // strengths > 0, in index order (the order of the convergence table)
  x.reserve(rows.size());
  double sum = 0, sum2 = 0, force = 0;
  for (const auto& r : rows) {
    if (r.sigma > T(0)) x.push_back(r.sigma);
    else ++s.n_zero;
    sum += static_cast<double>(r.sigma);
    sum2 += static_cast<double>(r.sigma) * static_cast<double>(r.sigma);
    force += static_cast<double>(r.peak_force);
    s.bonds_initial_mean += static_cast<double>(r.bonds_initial);
    s.bonds_broken_mean += static_cast<double>(r.bonds_broken);
    s.bonds_broken_tension_mean += static_cast<double>(r.bonds_broken_tension);
    s.bonds_broken_shear_mean += static_cast<double>(r.bonds_broken_shear);
    s.fragments_mean += static_cast<double>(r.fragments);
    s.largest_fragment_fraction_mean += static_cast<double>(r.largest_fragment_fraction);
    s.steps_mean += static_cast<double>(r.steps);
    s.n_spheres_mean += static_cast<double>(r.n_spheres);
    const std::string reason = to_string(r.reason);
    auto it = std::find_if(s.stop_reasons.begin(), s.stop_reasons.end(), [&](const auto& p) { return p.first == reason; });
    if (it == s.stop_reasons.end()) s.stop_reasons.emplace_back(reason, 1);
    else ++it->second;
  }
  s.n_fitted = x.size();
  if (!rows.empty()) {
    const double n = static_cast<double>(rows.size());
    s.sigma_mean = static_cast<T>(sum / n);
    s.sigma_sd = rows.size() > 1 ? static_cast<T>(std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1)))) : T(0);
    s.peak_force_mean = static_cast<T>(force / n);
    for (double* v : {&s.bonds_initial_mean, &s.bonds_broken_mean, &s.bonds_broken_tension_mean,
                      &s.bonds_broken_shear_mean, &s.fragments_mean, &s.largest_fragment_fraction_mean, &s.steps_mean,
                      &s.n_spheres_mean})
      *v /= n;
    const auto [lo, hi] = std::minmax_element(rows.begin(), rows.end(),
                                              [](const auto& a, const auto& b) { return a.sigma < b.sigma; });
    s.sigma_min = lo->sigma;
    s.sigma_max = hi->sigma;
  }
  try {
    const std::span<const T> xs(x);
    s.fit = stats::fit_weibull_mle(xs);
    s.bounds = stats::confidence_bounds(*s.fit, confidence);
    if (x.size() >= 5) s.m_unbiased = stats::unbiased_modulus(*s.fit);
    s.anderson_darling = stats::anderson_darling(xs, *s.fit);
    s.ks = stats::kolmogorov_smirnov(xs, *s.fit);
    const auto run = stats::running_fit(xs, every, confidence);
    s.convergence = run.points;
    s.stabilised_at = run.stabilised_at;
    s.stabilised = run.stabilised;
  } catch (const invalid_argument& e) {  // fewer than 2 strengths, or no scatter: no fit, said why
    s.fit.reset();
    s.fit_error = e.what();
  }
  return s;
}

namespace detail {
template <class T>
json_value json_pair(T a, T b) {
  json_value v = json_value::array();
  v.push(json_value::number(a));
  v.push(json_value::number(b));
  return v;
}
}  // namespace detail

/// summary.json of a campaign.
template <std::floating_point T>
detail::json_value summary_json(const campaign_summary<T>& s) {
  using detail::json_value;
  json_value j = json_value::object();
  j.set("n_tests", json_value::number(s.n_tests));
  j.set("n_done", json_value::number(s.n_done));
  j.set("complete", json_value::boolean(s.complete));
  j.set("n_fitted", json_value::number(s.n_fitted));
  j.set("n_zero_strength", json_value::number(s.n_zero));
  j.set("method", json_value::string("mle"));
  j.set("m", s.fit ? json_value::number(s.fit->m) : json_value());
  j.set("sigma0", s.fit ? json_value::number(s.fit->sigma0) : json_value());
  j.set("sigma0_unit", json_value::string("Pa"));
  j.set("m_unbiased", json_value::number(s.m_unbiased));
  j.set("confidence", json_value::number(s.confidence));
  j.set("m_bounds", s.fit ? detail::json_pair(s.bounds.m_low, s.bounds.m_high) : detail::json_pair(s.nan, s.nan));
  j.set("sigma0_bounds",
        s.fit ? detail::json_pair(s.bounds.sigma0_low, s.bounds.sigma0_high) : detail::json_pair(s.nan, s.nan));
  j.set("bounds_method", json_value::string(s.fit ? std::string(stats::name(s.bounds.method)) : std::string()));
  j.set("log_likelihood", s.fit ? json_value::number(s.fit->log_likelihood) : json_value());
  j.set("anderson_darling", json_value::number(s.anderson_darling));
  // Stephens' A* against its 5 % point (D'Agostino & Stephens 1986, Table 4.17); null without A^2.
  const auto verdict = s.fit ? stats::weibull_anderson_darling_test(s.anderson_darling, s.fit->n)
                             : stats::weibull_anderson_darling_verdict{};
  j.set("anderson_darling_modified", json_value::number(verdict.a_star));
  j.set("weibull_rejected_5pct", verdict.valid ? json_value::boolean(verdict.rejected) : json_value());
  j.set("ks_statistic", json_value::number(s.ks.statistic));
  j.set("ks_p_value", json_value::number(s.ks.p_value));
  j.set("ks_p_value_note", json_value::string("Kolmogorov distribution for a fully specified law: conservative for "
                                              "fitted parameters (crush fit --bootstrap gives the valid one)"));
  if (!s.fit) j.set("fit_error", json_value::string(s.fit_error));
  json_value conv = json_value::array();
  for (const auto& p : s.convergence) {
    json_value c = json_value::object();
    c.set("n", json_value::number(p.n));
    c.set("m", json_value::number(p.fit.m));
    c.set("m_bounds", detail::json_pair(p.bounds.m_low, p.bounds.m_high));
    c.set("m_unbiased", json_value::number(p.m_unbiased));
    c.set("sigma0", json_value::number(p.fit.sigma0));
    c.set("sigma0_bounds", detail::json_pair(p.bounds.sigma0_low, p.bounds.sigma0_high));
    conv.push(std::move(c));
  }
  j.set("convergence_every", json_value::number(s.convergence_every));
  j.set("convergence", std::move(conv));
  j.set("stabilised_at", json_value::number(s.stabilised_at));
  j.set("stabilised", json_value::boolean(s.stabilised));

  json_value sample = json_value::object();
  sample.set("sigma_mean_Pa", json_value::number(s.sigma_mean));
  sample.set("sigma_sd_Pa", json_value::number(s.sigma_sd));
  sample.set("sigma_min_Pa", json_value::number(s.sigma_min));
  sample.set("sigma_max_Pa", json_value::number(s.sigma_max));
  sample.set("peak_force_mean_N", json_value::number(s.peak_force_mean));
  sample.set("n_spheres_mean", json_value::number(s.n_spheres_mean));
  sample.set("bonds_initial_mean", json_value::number(s.bonds_initial_mean));
  sample.set("bonds_broken_mean", json_value::number(s.bonds_broken_mean));
  sample.set("bonds_broken_tension_mean", json_value::number(s.bonds_broken_tension_mean));
  sample.set("bonds_broken_shear_mean", json_value::number(s.bonds_broken_shear_mean));
  sample.set("fragments_mean", json_value::number(s.fragments_mean));
  sample.set("largest_fragment_fraction_mean", json_value::number(s.largest_fragment_fraction_mean));
  sample.set("steps_mean", json_value::number(s.steps_mean));
  json_value reasons = json_value::object();
  for (const auto& [k, n] : s.stop_reasons) reasons.set(k, json_value::number(n));
  sample.set("stop_reasons", std::move(reasons));
  j.set("sample", std::move(sample));

  j.set("parameters", s.parameters.to_json());
  j.set("info", s.info.to_json());
  j.set("wall_seconds", json_value::number(s.wall_seconds));
  j.set("test_seconds", json_value::number(s.test_seconds));
  j.set("threads", json_value::number(s.threads));
  j.set("ranks", json_value::number(s.ranks));
  j.set("new_tests", json_value::number(s.new_tests));
  j.set("resumed_tests", json_value::number(s.resumed_tests));
  j.set("interrupted", json_value::boolean(s.interrupted));
  return j;
}

/// Writes DIR/summary.json, DIR/convergence.csv and DIR/survival.csv (each atomically). The
/// CSV files have their header even when there is no fit.
template <std::floating_point T>
void write_campaign_outputs(const std::filesystem::path& dir, const campaign_summary<T>& s,
                            std::vector<campaign_row<T>> rows) {
  using detail::format_number;
  detail::write_file_atomic(dir / "summary.json", summary_json(s).dump(2) + "\n");

  std::string conv = "n,m,m_low,m_high,m_unbiased,sigma0_Pa,sigma0_low_Pa,sigma0_high_Pa\n";
  for (const auto& p : s.convergence)
    conv += format_number(p.n) + ',' + format_number(p.fit.m) + ',' + format_number(p.bounds.m_low) + ',' +
            format_number(p.bounds.m_high) + ',' + format_number(p.m_unbiased) + ',' + format_number(p.fit.sigma0) + ',' +
            format_number(p.bounds.sigma0_low) + ',' + format_number(p.bounds.sigma0_high) + '\n';
  detail::write_file_atomic(dir / "convergence.csv", conv);

  std::string surv = "index,sigma_Pa,rank,empirical_survival,fitted_survival,ln_sigma,weibull_y\n";
  if (s.fit) {
    std::erase_if(rows, [&](const campaign_row<T>& r) { return r.index >= s.n_tests || !(r.sigma > T(0)); });
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
    std::vector<T> x;
    x.reserve(rows.size());
    for (const auto& r : rows) x.push_back(r.sigma);
    for (const auto& p : stats::survival_table(std::span<const T>(x), *s.fit))
      surv += format_number(rows[p.index].index) + ',' + format_number(p.strength) + ',' + format_number(p.rank) + ',' +
              format_number(p.empirical_survival) + ',' + format_number(p.fitted_survival) + ',' +
              format_number(p.weibull_x) + ',' + format_number(p.weibull_y) + '\n';
  }
  detail::write_file_atomic(dir / "survival.csv", surv);
}

}  // namespace crush
