// examples/cli/cmd_fit.cpp: the `crush fit` subcommand: Weibull fit of a strength sample (CSV),
// with bounds, fit quality, size effect and running estimates. Formulas: docs/weibull.md.
#include "cli.hpp"

#include <crush/core/error.hpp>
#include <crush/io/csv.hpp>
#include <crush/stats.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace crush::cli {

namespace {

namespace cs = crush::stats;

struct fit_options {
  std::string file;
  std::string column;
  std::string method = "mle";
  std::string positions = "hazen";
  std::string regression = "y-on-x";
  double confidence = 0.90;
  std::size_t bootstrap = 0;
  std::uint64_t seed = 1;
  bool sizes = false;
  double d0 = 0;
  std::size_t running = 0;
  std::string table;
  bool json = false;
};

// The data of the command: strengths, optional diameters and censoring flags.
struct sample {
  std::string source, column;
  std::vector<double> x, d;
  std::unique_ptr<bool[]> censored;  // null when the file has no 'censored' column
  std::size_t n_censored = 0;
  std::span<const bool> flags() const {
    return censored ? std::span<const bool>(censored.get(), x.size()) : std::span<const bool>{};
  }
};

io::csv_table read_table(const std::string& file) {
  if (file == "-") return io::read_csv(std::cin, "<stdin>");
  return io::read_csv_file(file);
}

// A strength or diameter: a number, finite and > 0, else an input_error at its line and column.
double positive_field(const io::csv_table& t, const std::vector<io::csv_table::field>& row, std::size_t c,
                      const char* what) {
  const double v = t.number<double>(row, c);
  if (!(std::isfinite(v) && v > 0))
    throw input_error(t.source, row[c].line, row[c].column,
                      crush::detail::cat(what, " must be finite and > 0, got ", row[c].text));
  return v;
}

sample read_sample(const fit_options& o) {
  const io::csv_table t = read_table(o.file);
  sample s;
  s.source = t.source;
  if (t.rows.empty()) throw input_error(t.source, 0, 0, "no data rows");
  std::size_t col = 0;
  if (o.sizes) {
    if (t.header.empty())
      throw input_error(t.source, 1, 0, "--sizes needs a header row with columns 'diameter' and 'strength'");
    col = t.column_index(o.column.empty() ? "strength" : o.column);
    const std::size_t dc = t.column_index("diameter");
    for (const auto& row : t.rows) s.d.push_back(positive_field(t, row, dc, "diameter"));
  } else if (!o.column.empty()) {
    if (t.header.empty())
      throw input_error(t.source, 1, 0, crush::detail::cat("--column '", o.column, "': the file has no header row"));
    col = t.column_index(o.column);
  } else if (t.header.size() > 1 || (t.header.empty() && t.rows.front().size() > 1)) {
    if (t.has_column("strength")) {
      col = t.column_index("strength");
    } else {
      std::string have;
      for (const auto& h : t.header) have += (have.empty() ? "" : ", ") + h;
      throw usage_error(crush::detail::cat("fit: ", t.source, " has ", t.rows.front().size(), " columns",
                                           have.empty() ? std::string() : " (" + have + ")",
                                           ": choose one with --column"));
    }
  }
  s.column = t.header.empty() ? std::string() : t.header[col];
  for (const auto& row : t.rows) s.x.push_back(positive_field(t, row, col, "a strength"));
  if (t.has_column("censored")) {
    const std::size_t cc = t.column_index("censored");
    s.censored = std::make_unique<bool[]>(t.rows.size());
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const auto& row = t.rows[i];
      if (cc >= row.size()) throw input_error(t.source, row.front().line, 0, "missing 'censored' field");
      std::string v = row[cc].text;
      while (!v.empty() && v.front() == ' ') v.erase(v.begin());
      while (!v.empty() && v.back() == ' ') v.pop_back();
      if (v == "1" || v == "true")
        s.censored[i] = true;
      else if (v == "0" || v == "false" || v.empty())
        s.censored[i] = false;
      else
        throw input_error(t.source, row[cc].line, row[cc].column,
                          crush::detail::cat("censored must be 0 or 1, got '", row[cc].text, "'"));
      s.n_censored += s.censored[i];
    }
  }
  return s;
}

cs::plotting_position parse_positions(const std::string& p) {
  return p == "mean-rank" ? cs::plotting_position::mean_rank
         : p == "median-rank" ? cs::plotting_position::median_rank
                              : cs::plotting_position::hazen;
}

nlohmann::json bounds_json(const cs::weibull_bounds<double>& b) {
  return {{"m_bounds", pair(b.m_low, b.m_high)},
          {"sigma0_bounds", pair(b.sigma0_low, b.sigma0_high)},
          {"method", std::string(cs::name(b.method))}};
}

bool tabulated_level(double level) {
  for (double l : cs::supported_levels)
    if (std::abs(l - level) < 1e-9) return true;
  return false;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string range(double a, double b) { return fmt(a) + " .. " + fmt(b); }

void write_table(const std::string& path, const sample& s, const cs::weibull_fit<double>& f,
                 cs::plotting_position pos) {
  std::ofstream out(path);
  if (!out) throw input_error(path, 0, 0, "cannot open file for writing");
  out << "strength,rank,censored,empirical_survival,fitted_survival,ln_strength,weibull_y\n";
  out.precision(10);
  for (const auto& p : cs::survival_table<double>(s.x, s.flags(), f, pos)) {
    out << p.strength << ',' << p.rank << ',' << (p.censored ? 1 : 0) << ',';
    if (p.censored)
      out << ",";
    else
      out << p.empirical_survival << ',';
    out << p.fitted_survival << ',' << p.weibull_x << ',';
    if (!p.censored) out << p.weibull_y;
    out << '\n';
  }
}

// The joint fit of the paper's Eq. 2 over the sizes in the file.
void run_sizes(const fit_options& o, const sample& s) {
  const auto e = cs::fit_size_effect<double>(s.d, s.x, s.flags(), o.d0, o.confidence);
  if (o.json) {
    nlohmann::json j;
    j["n"] = s.x.size();
    j["censored"] = s.n_censored;
    j["confidence"] = o.confidence;
    j["d0"] = number(e.d0);
    j["m"] = number(e.joint.m);
    j["sigma0"] = number(e.joint.sigma0);
    j["m_bounds"] = pair(e.joint_bounds.m_low, e.joint_bounds.m_high);
    j["sigma0_bounds"] = pair(e.joint_bounds.sigma0_low, e.joint_bounds.sigma0_high);
    j["bounds_method"] = "wald";
    j["log_likelihood"] = number(e.joint.log_likelihood);
    j["per_size"] = nlohmann::json::array();
    for (const auto& g : e.per_size)
      j["per_size"].push_back({{"diameter", number(g.diameter)},
                               {"n", g.n},
                               {"m", number(g.fit.m)},
                               {"sigma0", number(g.fit.sigma0)},
                               {"m_bounds", pair(g.bounds.m_low, g.bounds.m_high)},
                               {"sigma0_bounds", pair(g.bounds.sigma0_low, g.bounds.sigma0_high)},
                               {"bounds_method", std::string(cs::name(g.bounds.method))}});
    j["slope"] = number(e.slope);
    j["slope_bounds"] = pair(e.slope_low, e.slope_high);
    j["expected_slope"] = number(e.expected_slope);
    j["expected_slope_bounds"] = pair(e.expected_slope_low, e.expected_slope_high);
    j["line_chi_squared"] = number(e.line_chi_squared);
    j["line_p_value"] = number(e.line_p_value);
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::cout << "crush fit --sizes: " << s.source << " (" << s.x.size() << " values, " << e.per_size.size()
            << " diameters)\n\n"
            << "joint fit of P_s = exp(-(d/d0)^3 (sigma/sigma0)^m), d0 = " << fmt(e.d0) << "\n"
            << "  m         " << fmt(e.joint.m) << "   (" << fmt(100 * o.confidence) << " % Wald: "
            << range(e.joint_bounds.m_low, e.joint_bounds.m_high) << ")\n"
            << "  sigma0    " << fmt(e.joint.sigma0) << "   ("
            << range(e.joint_bounds.sigma0_low, e.joint_bounds.sigma0_high) << ")\n\n"
            << "  diameter        n          m     sigma0*\n";
  for (const auto& g : e.per_size) {
    char line[128];
    std::snprintf(line, sizeof line, "  %-10s %6zu %10s %11s\n", fmt(g.diameter).c_str(), g.n, fmt(g.fit.m).c_str(),
                  fmt(g.fit.sigma0).c_str());
    std::cout << line;
  }
  std::cout << "\nslope of ln sigma0* on ln d   " << fmt(e.slope) << "   (" << range(e.slope_low, e.slope_high)
            << ")\n"
            << "Weibull prediction -3/m        " << fmt(e.expected_slope) << "   ("
            << range(e.expected_slope_low, e.expected_slope_high) << ")\n";
}

void run_fit(const fit_options& o) {
  if (!(o.confidence > 0 && o.confidence < 1))
    throw usage_error(crush::detail::cat("fit: --confidence must be in (0, 1), got ", o.confidence));
  if (o.bootstrap != 0 && o.bootstrap < 100)
    throw usage_error(crush::detail::cat("fit: --bootstrap needs at least 100 resamples, got ", o.bootstrap));
  if (o.running == 1) throw usage_error("fit: --running needs a step of at least 2 tests");
  if (o.d0 < 0 || !std::isfinite(o.d0)) throw usage_error(crush::detail::cat("fit: --d0 must be > 0, got ", o.d0));
  const bool ls = o.method == "ls";
  if (o.sizes && ls) throw usage_error("fit: --sizes fits the joint likelihood of Eq. 2: use it without --method ls");
  if (o.d0 != 0 && !o.sizes) throw usage_error("fit: --d0 needs --sizes");
  if (!tabulated_level(o.confidence) && o.bootstrap == 0 && !o.sizes)
    throw usage_error(crush::detail::cat("fit: --confidence ", o.confidence,
                                         " has no pivotal table (0.8, 0.9, 0.95, 0.98); add --bootstrap N for other levels"));
  if (o.running != 0 && (ls || !tabulated_level(o.confidence)))
    throw usage_error("fit: --running needs --method mle and a tabulated --confidence (0.8, 0.9, 0.95, 0.98)");

  const sample s = read_sample(o);
  try {
    if (o.sizes) return run_sizes(o, s);
    const auto pos = parse_positions(o.positions);
    const auto dir = o.regression == "x-on-y" ? cs::regression_direction::x_on_y : cs::regression_direction::y_on_x;
    const auto flags = s.flags();
    const bool complete = s.n_censored == 0;
    const cs::weibull_fit<double> f =
        ls ? cs::fit_weibull_ls<double>(s.x, flags, pos, dir) : cs::fit_weibull_mle<double>(s.x, flags);

    // Bounds: pivotal for a complete MLE at a tabulated level (ASTM C1239); otherwise the
    // parametric bootstrap (least squares, untabulated levels) or Wald (censored data).
    std::optional<cs::weibull_bounds<double>> main_bounds;
    std::optional<cs::bootstrap_bounds_result<double>> boot;
    std::optional<cs::bootstrap_p_values_result<double>> boot_p;
    double m_unbiased = std::numeric_limits<double>::quiet_NaN();
    const cs::weibull_bounds<double> wald = cs::wald_bounds<double>(
        s.x, flags, ls ? cs::fit_weibull_mle<double>(s.x, flags) : f, o.confidence);
    if (complete) {
      const std::size_t resamples = o.bootstrap != 0 ? o.bootstrap : (ls ? 2000 : 0);
      if (resamples != 0) {
        boot = ls ? cs::bootstrap_bounds<double>(s.x, o.confidence, resamples, o.seed, cs::ls_estimator{pos, dir})
                  : cs::bootstrap_bounds<double>(s.x, o.confidence, resamples, o.seed);
        boot_p = ls ? cs::bootstrap_p_values<double>(s.x, f, resamples, o.seed, cs::ls_estimator{pos, dir})
                    : cs::bootstrap_p_values<double>(s.x, f, resamples, o.seed);
      }
      if (!ls && tabulated_level(o.confidence)) {
        main_bounds = cs::confidence_bounds(f, o.confidence);
        if (f.n >= 5) m_unbiased = cs::unbiased_modulus(f);
      } else {
        main_bounds = *boot;
        m_unbiased = boot->bias_factor * f.m;
      }
    } else if (!ls) {
      main_bounds = wald;
    }
    double ad = std::numeric_limits<double>::quiet_NaN();
    cs::ks_result<double> ks{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    if (complete) {
      ad = cs::anderson_darling<double>(s.x, f);
      ks = cs::kolmogorov_smirnov<double>(s.x, f);
    }
    std::optional<cs::running_fit_result<double>> run;
    if (o.running != 0) {
      if (!complete) throw usage_error("fit: --running needs a complete sample (no censored values)");
      run = cs::running_fit<double>(s.x, o.running, o.confidence);
    }
    if (!o.table.empty()) write_table(o.table, s, f, pos);

    if (o.json) {
      nlohmann::json j;
      j["source"] = s.source;
      j["column"] = s.column;
      j["n"] = f.n;
      j["failures"] = f.failures;
      j["censored"] = f.censored();
      j["method"] = std::string(cs::name(f.method));
      j["m"] = number(f.m);
      j["sigma0"] = number(f.sigma0);
      j["m_unbiased"] = number(m_unbiased);
      j["confidence"] = o.confidence;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      j["m_bounds"] = main_bounds ? pair(main_bounds->m_low, main_bounds->m_high) : pair(nan, nan);
      j["sigma0_bounds"] = main_bounds ? pair(main_bounds->sigma0_low, main_bounds->sigma0_high) : pair(nan, nan);
      j["bounds_method"] = main_bounds ? nlohmann::json(std::string(cs::name(main_bounds->method))) : nlohmann::json();
      j["wald"] = bounds_json(wald);
      j["wald"]["estimator"] = "mle";  // Wald bounds come from the likelihood, also for --method ls
      j["log_likelihood"] = number(f.log_likelihood);
      j["anderson_darling"] = number(ad);
      add_weibull_verdict(j, ls ? weibull_verdict{} : weibull_test_5pct(ad, s.x.size()));  // MLE only (Table 4.17)
      j["ks_statistic"] = number(ks.statistic);
      j["ks_p_value"] = number(ks.p_value);
      j["ks_p_value_note"] =
          "Kolmogorov distribution of D for a fully specified law: conservative for fitted parameters; "
          "see bootstrap.ks_p_value";
      if (ls) {
        j["r_squared"] = number(f.r_squared);
        j["positions"] = std::string(cs::name(f.positions));
        j["regression"] = std::string(cs::name(f.direction));
      }
      if (boot) {
        j["bootstrap"] = bounds_json(*boot);
        j["bootstrap"]["resamples"] = boot->resamples;
        j["bootstrap"]["seed"] = boot->seed;
        j["bootstrap"]["m_unbiased"] = number(boot->bias_factor * f.m);
        j["bootstrap"]["anderson_darling_p_value"] = number(boot_p->anderson_darling_p);
        j["bootstrap"]["ks_p_value"] = number(boot_p->ks_p);
      }
      if (run) {
        j["running"] = nlohmann::json::array();
        for (const auto& p : run->points)
          j["running"].push_back({{"n", p.n},
                                  {"m", number(p.fit.m)},
                                  {"m_bounds", pair(p.bounds.m_low, p.bounds.m_high)},
                                  {"m_unbiased", number(p.m_unbiased)},
                                  {"sigma0", number(p.fit.sigma0)},
                                  {"sigma0_bounds", pair(p.bounds.sigma0_low, p.bounds.sigma0_high)}});
        j["stabilised_at"] = run->stabilised_at;
        j["stabilised"] = run->stabilised;
      }
      std::cout << j.dump(2) << '\n';
      return;
    }

    std::cout << "crush fit: " << s.source << (s.column.empty() ? "" : ", column '" + s.column + "'") << " ("
              << f.n << " values";
    if (!complete) std::cout << ", " << f.censored() << " censored";
    std::cout << ")\n\n";
    std::cout << "method           " << (ls ? "least squares (" + std::string(cs::name(f.positions)) + ", " +
                                                  std::string(cs::name(f.direction)) + ")"
                                            : std::string("maximum likelihood"))
              << "\n";
    std::cout << "m                " << fmt(f.m);
    if (std::isfinite(m_unbiased)) std::cout << "   (unbiased " << fmt(m_unbiased) << ")";
    std::cout << "\nsigma0           " << fmt(f.sigma0) << "\n";
    if (ls) std::cout << "R^2              " << fmt(f.r_squared) << "\n";
    std::cout << "log-likelihood   " << fmt(f.log_likelihood) << "\n\n";
    if (main_bounds) {
      std::cout << fmt(100 * o.confidence) << " % bounds (" << cs::name(main_bounds->method) << ")\n"
                << "  m              " << range(main_bounds->m_low, main_bounds->m_high) << "\n"
                << "  sigma0         " << range(main_bounds->sigma0_low, main_bounds->sigma0_high) << "\n";
    }
    if (!main_bounds || main_bounds->method != cs::bounds_method::wald)
      std::cout << fmt(100 * o.confidence) << " % bounds (wald" << (ls ? ", of the MLE" : "") << ")\n"
                << "  m              " << range(wald.m_low, wald.m_high) << "\n"
                << "  sigma0         " << range(wald.sigma0_low, wald.sigma0_high) << "\n";
    if (boot && main_bounds && main_bounds->method != cs::bounds_method::bootstrap)
      std::cout << fmt(100 * o.confidence) << " % bounds (bootstrap, " << boot->resamples << " resamples)\n"
                << "  m              " << range(boot->m_low, boot->m_high) << "\n"
                << "  sigma0         " << range(boot->sigma0_low, boot->sigma0_high) << "\n";
    if (complete) {
      std::cout << "\nfit quality\n"
                << "  Anderson-Darling A^2   " << fmt(ad);
      if (boot_p) std::cout << "   (bootstrap p = " << fmt(boot_p->anderson_darling_p) << ")";
      if (!ls) std::cout << "\n  " << weibull_verdict_text(weibull_test_5pct(ad, s.x.size()));  // MLE only (Table 4.17)
      std::cout << "\n  Kolmogorov-Smirnov D   " << fmt(ks.statistic) << "   (p = " << fmt(ks.p_value)
                << " for a fixed law: conservative";
      if (boot_p) std::cout << "; bootstrap p = " << fmt(boot_p->ks_p);
      std::cout << ")\n";
    }
    if (run) {
      std::cout << "\nrunning fit (every " << o.running << " tests)\n      n          m   m bounds               sigma0\n";
      for (const auto& p : run->points) {
        char line[160];
        std::snprintf(line, sizeof line, "  %5zu %10s   %-22s %s\n", p.n, fmt(p.fit.m).c_str(),
                      range(p.bounds.m_low, p.bounds.m_high).c_str(), fmt(p.fit.sigma0).c_str());
        std::cout << line;
      }
      std::cout << "stabilised at n = " << run->stabilised_at
                << (run->stabilised ? "" : " (not before the last test)") << "\n";
    }
  } catch (const crush::invalid_argument& e) {
    // The library validated the data (too few values, no scatter, all censored): bad data, 3.
    throw input_error(s.source, 0, 0, e.what());
  }
}

}  // namespace

CLI::App* add_fit(CLI::App& root, int& status) {
  CLI::App* sub = root.add_subcommand("fit", "Weibull fit of a strength sample (CSV)");
  auto o = std::make_shared<fit_options>();
  sub->add_option("file", o->file, "CSV file with a header (or plain numbers one per line); - reads stdin")
      ->required();
  sub->add_option("--column", o->column, "the column of strengths (default: the only one, or 'strength')");
  sub->add_option("--method", o->method, "mle (maximum likelihood) or ls (least squares on the Weibull plot)")
      ->check(CLI::IsMember({"mle", "ls"}));
  sub->add_option("--positions", o->positions, "plotting positions for ls and --table")
      ->check(CLI::IsMember({"hazen", "mean-rank", "median-rank"}));
  sub->add_option("--regression", o->regression, "ls direction: y-on-x or x-on-y")
      ->check(CLI::IsMember({"y-on-x", "x-on-y"}));
  sub->add_option("--confidence", o->confidence, "two-sided confidence level (pivotal: 0.8, 0.9, 0.95, 0.98)");
  auto* boot = sub->add_option("--bootstrap", o->bootstrap, "parametric-bootstrap resamples (bounds and p-values)")
                   ->check(non_negative_integer);
  sub->add_option("--seed", o->seed, "seed of the bootstrap")->needs(boot);
  sub->add_flag("--sizes", o->sizes, "size effect: columns 'diameter' and 'strength', joint fit of Eq. 2");
  sub->add_option("--d0", o->d0, "reference diameter of --sizes (default: the tested size nearest the geometric mean)");
  sub->add_option("--running", o->running, "running fits every N tests and the stabilisation point")
      ->check(non_negative_integer);
  sub->add_option("--table", o->table, "write the survival table (CSV) for plotting");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([o, &status] {
    run_fit(*o);
    status = success;
  });
  return sub;
}

}  // namespace crush::cli
