// examples/cli/calibrate_run_impl.hpp: `crush calibrate` for one scalar type: the targets (given,
// or the fit of a strength file), the calibration with DEM campaigns as the forward model, the
// iteration table, calibration.csv (a row per evaluation, as it goes) and calibration.json.
#pragma once

#include "calibrate_command.hpp"

#include <crush/calibrate/campaign_model.hpp>
#include <crush/io/csv.hpp>
#include <crush/stats/bounds.hpp>
#include <crush/stats/mle.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

namespace crush::cli {

namespace calib_detail {

struct measured {
  std::string source, column;
  std::size_t n = 0, n_censored = 0;
  stats::weibull_fit<double> fit;
  std::optional<stats::weibull_bounds<double>> bounds;  // complete samples only (pivotal tables)
};

// The strengths of a file as `crush fit` reads them: the only column, or 'strength', or --column;
// a 'censored' column (0/1) marks run-outs.
inline measured read_targets(const std::string& file, const std::string& column) {
  const io::csv_table t = io::read_csv_file(file);
  measured m;
  m.source = t.source;
  if (t.rows.empty()) throw input_error(t.source, 0, 0, "no data rows");
  std::size_t col = 0;
  if (!column.empty()) {
    if (t.header.empty())
      throw input_error(t.source, 1, 0, crush::detail::cat("--column '", column, "': the file has no header row"));
    col = t.column_index(column);
  } else if (t.header.size() > 1 || (t.header.empty() && t.rows.front().size() > 1)) {
    if (!t.has_column("strength"))
      throw usage_error(crush::detail::cat("calibrate: ", t.source, " has ", t.rows.front().size(),
                                           " columns: choose one with --column"));
    col = t.column_index("strength");
  }
  m.column = t.header.empty() ? std::string() : t.header[col];
  std::vector<double> x;
  std::unique_ptr<bool[]> cens;
  const bool has_c = t.has_column("censored");
  const std::size_t cc = has_c ? t.column_index("censored") : 0;
  if (has_c) cens = std::make_unique<bool[]>(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& row = t.rows[i];
    const double v = t.number<double>(row, col);
    if (!(std::isfinite(v) && v > 0))
      throw input_error(t.source, row[col].line, row[col].column,
                        crush::detail::cat("a strength must be finite and > 0, got ", row[col].text));
    x.push_back(v);
    if (has_c) {
      if (cc >= row.size()) throw input_error(t.source, row.front().line, 0, "missing 'censored' field");
      const std::string& s = row[cc].text;
      if (s == "1" || s == "true") cens[i] = true;
      else if (s == "0" || s == "false" || s.empty()) cens[i] = false;
      else
        throw input_error(t.source, row[cc].line, row[cc].column,
                          crush::detail::cat("censored must be 0 or 1, got '", s, "'"));
      m.n_censored += cens[i];
    }
  }
  m.n = x.size();
  try {
    m.fit = has_c ? stats::fit_weibull_mle(std::span<const double>(x), std::span<const bool>(cens.get(), x.size()))
                  : stats::fit_weibull_mle(std::span<const double>(x));
  } catch (const invalid_argument& e) {
    throw input_error(t.source, 0, 0, crush::detail::cat("no Weibull fit of its strengths: ", e.what()));
  }
  if (m.n_censored == 0) m.bounds = stats::confidence_bounds(m.fit, 0.9);
  return m;
}

inline std::string fmt(double v, const char* f = "%.6g") {
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

template <std::floating_point T>
nlohmann::json evaluation_json(const calibration_evaluation<T>& e) {
  nlohmann::json j;
  j["number"] = e.number;
  j["phase"] = std::string(name(e.phase));
  j["pass"] = e.pass;
  j["mean"] = number(static_cast<double>(e.mean));
  j["sd"] = number(static_cast<double>(e.sd));
  j["sd_over_mean"] = number(static_cast<double>(e.ratio));
  j["seed"] = e.seed;
  j["tests"] = e.tests;
  j["n_fitted"] = e.n_fitted;
  j["n_zero_strength"] = e.n_zero;
  j["capped"] = e.capped;
  j["m"] = number(static_cast<double>(e.fit.m));
  j["m_bounds"] = pair(static_cast<double>(e.bounds.m_low), static_cast<double>(e.bounds.m_high));
  j["sigma0"] = number(static_cast<double>(e.fit.sigma0));
  j["sigma0_bounds"] = pair(static_cast<double>(e.bounds.sigma0_low), static_cast<double>(e.bounds.sigma0_high));
  // The fit's quality: Stephens' A* against its 5 % point (D'Agostino & Stephens 1986, Table 4.17).
  j["anderson_darling"] = number(static_cast<double>(e.anderson_darling));
  add_weibull_verdict(j, weibull_test_5pct(static_cast<double>(e.anderson_darling), e.n_fitted));
  j["reused"] = e.reused;
  j["cached"] = e.cached;
  j["dir"] = e.location;
  j["wall_seconds"] = e.wall_seconds;
  return j;
}

inline const char* csv_header =
    "evaluation,phase,pass,mean_Pa,sd_Pa,sd_over_mean,seed,tests,n_fitted,n_zero_strength,capped,m,m_low,m_high,"
    "sigma0_Pa,sigma0_low_Pa,sigma0_high_Pa,anderson_darling,reused,wall_seconds,dir\n";

template <std::floating_point T>
std::string csv_row(const calibration_evaluation<T>& e) {
  auto g = [](T v) { return crush::detail::shortest_text(v); };
  return crush::detail::cat(e.number, ',', name(e.phase), ',', e.pass, ',', g(e.mean), ',', g(e.sd), ',', g(e.ratio),
                            ',', e.seed, ',', e.tests, ',', e.n_fitted, ',', e.n_zero, ',', e.capped, ',', g(e.fit.m), ',',
                            g(e.bounds.m_low), ',', g(e.bounds.m_high), ',', g(e.fit.sigma0), ',',
                            g(e.bounds.sigma0_low), ',', g(e.bounds.sigma0_high), ',', g(e.anderson_darling), ',',
                            (e.reused || e.cached ? 1 : 0),
                            ',', fmt(e.wall_seconds, "%.3f"), ',',
                            std::filesystem::path(e.location).filename().string(), '\n');
}

template <std::floating_point T>
std::string table_row(const calibration_evaluation<T>& e) {
  char b[256];
  std::snprintf(b, sizeof b, "  %3zu %-6s %4zu %9.5g %12.6g %12.6g %9.5g %13.6g %6zu %9s%s", e.number,
                std::string(name(e.phase)).c_str(), e.pass, static_cast<double>(e.ratio),
                static_cast<double>(e.mean), static_cast<double>(e.sd), static_cast<double>(e.fit.m),
                static_cast<double>(e.fit.sigma0), e.tests, format_duration(e.wall_seconds).c_str(),
                e.cached ? "  (again)" : e.reused ? "  (resumed)" : "");
  std::string line = b;
  if (e.capped > 0) line += "  " + std::to_string(e.capped) + " capped";
  if (e.n_zero > 0) line += "  " + std::to_string(e.n_zero) + " carried no force";
  return line + "\n";
}

inline const char* table_header =
    "    # phase  pass     SD/Av      Av (Pa)      SD (Pa)         m  sigma_0 (Pa)  tests      time\n";

}  // namespace calib_detail

template <std::floating_point T>
int run_calibrate_command(const calibrate_command& c) {
  using namespace calib_detail;
  const auto t0 = std::chrono::steady_clock::now();
  // ---- the targets ----
  std::optional<measured> meas;
  double tm = c.target_m, ts = c.target_sigma0;
  if (c.strengths_opt->count() > 0) {
    meas = read_targets(c.strengths_file, c.column);
    tm = meas->fit.m;
    ts = meas->fit.sigma0;
  } else {
    if (c.target_m_opt->count() == 0 || c.target_s_opt->count() == 0)
      throw usage_error("calibrate: give --target-m and --target-sigma0, or --strengths FILE");
    require_positive("--target-m", tm);
    require_positive("--target-sigma0", ts, "Pa");
  }
  const calibration_options opt = c.options();
  opt.validate();
  const calibration_target<T> target{static_cast<T>(tm), static_cast<T>(ts)};
  target.validate();

  // ---- the forward model: one resumable campaign per evaluation ----
  const std::filesystem::path dir = c.particle.out;
  std::filesystem::create_directories(dir);
  const test_setup<T> setup = c.particle.engine.setup<T>();
  const particle_design<T> design = c.particle.design<T>();
  campaign_options base = c.particle.options();
  base.resume = true;
  base.write_outputs = true;
  const bool terminal = ::isatty(2) == 1;
  const double interval = c.particle.progress_interval;
  auto progress = [terminal, interval](std::size_t) { return progress_line<T>(std::cerr, terminal, interval); };
  campaign_model<T, decltype(progress)> model(design, setup, base, dir / "evaluations", progress);
  campaign_command::install_signal_handlers();

  std::ostream& table = c.particle.json ? std::cerr : std::cout;
  if (meas) {
    table << "crush calibrate: targets from " << meas->source << " (" << meas->n << " strengths"
          << (meas->n_censored ? ", " + std::to_string(meas->n_censored) + " censored" : std::string()) << "): m "
          << fmt(tm) << ", sigma_0 " << fmt(ts) << " Pa\n";
  } else {
    table << "crush calibrate: target m " << fmt(tm) << ", sigma_0 " << fmt(ts) << " Pa\n";
  }
  const calibration_tolerances tol = tolerances_for(opt, tm);
  table << "  search: SD/Av in [" << fmt(opt.ratio_min) << ", " << fmt(opt.ratio_max) << "], Av " << fmt(opt.initial_mean)
        << " Pa, " << opt.tests << " tests per evaluation, seed " << opt.seed << "; tolerances: m "
        << fmt(100 * tol.m, "%.3g") << " %, sigma_0 " << fmt(100 * tol.sigma0, "%.3g") << " %\n\n"
        << table_header << std::flush;

  std::ofstream csv(dir / "calibration.csv", std::ios::trunc);
  if (!csv) throw input_error((dir / "calibration.csv").string(), 0, 0, "cannot write");
  csv << csv_header << std::flush;
  auto on_eval = [&](const calibration_evaluation<T>& e) {
    csv << csv_row(e) << std::flush;
    table << table_row(e) << std::flush;
  };

  calibration_result<T> r;
  try {
    r = calibrate(target, opt, model, on_eval);
  } catch (const calibration_interrupted& e) {
    std::cerr << "crush calibrate: interrupted: " << e.what() << " (the finished evaluations are kept in " << dir.string()
              << "/evaluations)\n";
    return interrupted_status;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // ---- calibration.json ----
  nlohmann::json j;
  j["format"] = "crush-calibration/1";
  j["status"] = std::string(name(r.status));
  j["message"] = r.message;
  j["target"] = {{"m", tm}, {"sigma0", ts}};
  if (meas) {
    nlohmann::json f;
    f["file"] = std::filesystem::absolute(c.strengths_file).string();
    f["column"] = meas->column;
    f["n"] = meas->n;
    f["n_censored"] = meas->n_censored;
    f["m"] = number(meas->fit.m);
    f["sigma0"] = number(meas->fit.sigma0);
    if (meas->bounds) {
      f["m_bounds"] = pair(meas->bounds->m_low, meas->bounds->m_high);
      f["sigma0_bounds"] = pair(meas->bounds->sigma0_low, meas->bounds->sigma0_high);
    }
    j["target"]["from_strengths"] = f;
  }
  j["mean"] = number(static_cast<double>(r.mean));
  j["sd"] = number(static_cast<double>(r.sd));
  j["sd_over_mean"] = number(static_cast<double>(r.ratio));
  // achieved_*: the verification on fresh seeds (without it, the search seeds' fit at (Av, SD)).
  const calibration_evaluation<T>* ach = r.verification ? &*r.verification : nullptr;
  if (!ach)  // the evaluation on the search seeds at the result's (Av, SD): the last one asked there
    for (auto it = r.evaluations.rbegin(); it != r.evaluations.rend(); ++it)
      if (it->phase != calibration_phase::verify && it->mean == r.mean && it->sd == r.sd) {
        ach = &*it;
        break;
      }
  j["achieved_from"] = r.verification ? "verification" : ach ? "search" : "none";
  j["achieved_m"] = ach ? number(static_cast<double>(ach->fit.m)) : nlohmann::json(nullptr);
  j["achieved_sigma0"] = ach ? number(static_cast<double>(ach->fit.sigma0)) : nlohmann::json(nullptr);
  j["achieved_m_bounds"] = ach ? pair(static_cast<double>(ach->bounds.m_low), static_cast<double>(ach->bounds.m_high))
                               : nlohmann::json(nullptr);
  j["achieved_sigma0_bounds"] =
      ach ? pair(static_cast<double>(ach->bounds.sigma0_low), static_cast<double>(ach->bounds.sigma0_high))
          : nlohmann::json(nullptr);
  j["confidence"] = opt.confidence;
  j["target_m_in_bounds"] = r.verification ? nlohmann::json(r.m_in_bounds) : nlohmann::json(nullptr);
  j["target_sigma0_in_bounds"] = r.verification ? nlohmann::json(r.sigma0_in_bounds) : nlohmann::json(nullptr);
  j["search_m"] = number(static_cast<double>(r.search_m));
  j["search_sigma0"] = number(static_cast<double>(r.search_sigma0));
  j["tolerance"] = {{"m", r.tolerance.m}, {"sigma0", r.tolerance.sigma0}, {"ln_ratio", r.tolerance.ratio}};
  j["achievable_m"] = pair(static_cast<double>(r.achievable_m_low), static_cast<double>(r.achievable_m_high));
  j["ratio_range"] = pair(opt.ratio_min, opt.ratio_max);
  j["monotone"] = r.monotone;
  nlohmann::json cr = nlohmann::json::array();
  for (const auto& [a, b] : r.crossings) cr.push_back(pair(static_cast<double>(a), static_cast<double>(b)));
  j["crossings"] = cr;
  j["scaling"] = {{"holds", r.scaling_holds},
                  {"exponent", number(static_cast<double>(r.scale_exponent))},
                  {"first_error", number(static_cast<double>(r.first_scale_error))},
                  {"iterations", r.scale_iterations}};
  j["passes"] = r.passes;
  j["joint_steps"] = r.joint_steps;
  j["evaluations"] = r.evaluations.size();
  j["model_calls"] = r.model_calls;
  std::size_t reused = 0;
  for (const auto& e : r.evaluations) reused += (e.reused && !e.cached) ? 1 : 0;
  j["reused_evaluations"] = reused;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : r.evaluations) list.push_back(evaluation_json(e));
  j["evaluation_list"] = list;
  j["verification"] = r.verification ? evaluation_json(*r.verification) : nlohmann::json(nullptr);
  j["options"] = {{"tests", opt.tests},
                  {"seed", opt.seed},
                  {"verify_seed", opt.verification_seed()},
                  {"verify_tests", opt.verification_tests()},
                  {"verify", opt.verify},
                  {"scan_points", opt.scan_points},
                  {"initial_mean", opt.initial_mean},
                  {"max_evaluations", opt.max_evaluations},
                  {"max_joint_steps", opt.max_joint_steps},
                  {"solver", c.particle.engine.solver},
                  {"moments", c.particle.engine.moments},
                  {"precision", c.particle.engine.precision}};
  std::string line;
  for (const auto& a : c.particle.command_line) line += (line.empty() ? "" : " ") + a;
  j["command"] = line;
  j["wall_seconds"] = wall;
  {
    const std::filesystem::path p = dir / "calibration.json", tmp = dir / "calibration.json.tmp";
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(2) << '\n';
    out.close();
    if (!out) throw input_error(tmp.string(), 0, 0, "cannot write");
    std::filesystem::rename(tmp, p);
  }

  // ---- the result ----
  if (c.particle.json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::ostream& os = std::cout;
    os << "\n" << name(r.status) << ": " << r.message << "\n";
    if (r.status != calibration_status::unreachable) {
      os << "  Av = " << fmt(static_cast<double>(r.mean)) << " Pa, SD = " << fmt(static_cast<double>(r.sd))
         << " Pa (SD/Av = " << fmt(static_cast<double>(r.ratio)) << ")\n"
         << "  search seeds: m " << fmt(static_cast<double>(r.search_m)) << ", sigma_0 "
         << fmt(static_cast<double>(r.search_sigma0)) << " Pa\n"
         << "  scaling sigma_0 ~ Av: " << (r.scaling_holds ? "holds" : "does not hold") << " (first rescaled Av off by "
         << fmt(100 * static_cast<double>(r.first_scale_error), "%.3g") << " %, measured exponent "
         << fmt(static_cast<double>(r.scale_exponent), "%.4g") << ", " << r.scale_iterations << " evaluation"
         << (r.scale_iterations == 1 ? "" : "s") << " in pass 1)\n";
      if (!r.monotone) os << "  note: m(SD/Av) is not monotone over the scan; " << r.crossings.size() << " crossings\n";
      if (r.verification) {
        const auto& v = *r.verification;
        os << "  verification (seed " << v.seed << ", " << v.tests << " tests): m " << fmt(static_cast<double>(v.fit.m))
           << " [" << fmt(static_cast<double>(v.bounds.m_low)) << ", " << fmt(static_cast<double>(v.bounds.m_high))
           << "], sigma_0 " << fmt(static_cast<double>(v.fit.sigma0)) << " Pa ["
           << fmt(static_cast<double>(v.bounds.sigma0_low)) << ", " << fmt(static_cast<double>(v.bounds.sigma0_high))
           << "] (" << fmt(100 * opt.confidence, "%.0f") << " % bounds)\n"
           << "  target m " << (r.m_in_bounds ? "within" : "OUTSIDE") << " the bounds, target sigma_0 "
           << (r.sigma0_in_bounds ? "within" : "OUTSIDE") << " the bounds\n";
        const auto verdict = weibull_test_5pct(static_cast<double>(v.anderson_darling), v.n_fitted);
        os << "  verification's fit: Anderson-Darling A^2 " << fmt(static_cast<double>(v.anderson_darling)) << ", "
           << weibull_verdict_text(verdict)
           << (verdict.rejected ? " (m and sigma_0 match a sample that is not Weibull)" : "") << "\n";
      }
    }
    os << "  " << r.evaluations.size() << " evaluations (" << r.model_calls << " campaigns, " << reused
       << " read back) in " << format_duration(wall) << "\n"
       << "wrote " << dir.string() << "/calibration.csv, calibration.json, evaluations/\n";
  }
  return r.status == calibration_status::converged ? success : failure;
}

}  // namespace crush::cli
