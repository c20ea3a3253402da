// examples/cli/cmd_study.cpp: `crush study NAME`, a set of resumable campaigns that varies one
// parameter (the paper's studies, issue 8; the speed-accuracy trade-off, issue 6; the failure
// laws, issue 10), with DIR/study.csv and DIR/study.png. See docs/reproducing-the-paper.md.
#include "campaign_command.hpp"
#include "cli.hpp"
#include "study_points.hpp"
#include "study_run.hpp"

#include <crush/stats/size_effect.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

namespace crush::cli {

namespace {

namespace fs = std::filesystem;

/// Shortest round-trip text of a number; empty for NaN (an empty CSV field: not available).
std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

/// The q-quantile (0 <= q <= 1) of v by linear interpolation between order statistics
/// (Hyndman & Fan 1996, type 7, the default of R and NumPy).
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return point_outcome::nan;
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

/// The extra columns of the tradeoff study: the error of a setting against the reference.
struct tradeoff_error {
  std::size_t n_common = 0;  // seeds finished by both with a reference force > 0
  double peak_median = point_outcome::nan, peak_p90 = point_outcome::nan;
  double m = point_outcome::nan, sigma0 = point_outcome::nan;
};

tradeoff_error compare(const point_outcome& p, const point_outcome& ref) {
  tradeoff_error e;
  std::map<std::uint64_t, double> rf;
  for (const auto& r : ref.rows) rf[r.index] = r.peak_force;
  std::vector<double> err;
  for (const auto& r : p.rows) {
    const auto it = rf.find(r.index);
    if (it != rf.end() && it->second > 0) err.push_back(std::abs(r.peak_force - it->second) / it->second);
  }
  e.n_common = err.size();
  e.peak_median = quantile(err, 0.5);
  e.peak_p90 = quantile(err, 0.9);
  e.m = p.m / ref.m - 1;
  e.sigma0 = p.sigma0 / ref.sigma0 - 1;
  return e;
}

const char* const study_header =
    "study,point,parameter,value,x,n_tests,n_done,n_fitted,n_zero,m,m_low,m_high,sigma0_Pa,sigma0_low_Pa,"
    "sigma0_high_Pa,anderson_darling,ks_statistic,seconds_per_test,test_seconds,n_compared,peak_error_median,"
    "peak_error_p90,m_error,sigma0_error";

struct study_command {
  std::string name;
  campaign_command cmd;
};

int run_study(study_command& sc) {
  campaign_command& base = sc.cmd;
  const std::vector<study_point> points = make_study_points(sc.name, base);
  const fs::path dir = base.out;
  fs::create_directories(dir);
  campaign_command::install_signal_handlers();

  std::vector<point_outcome> outcomes;
  std::size_t failed_points = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const study_point& p = points[i];
    std::cerr << "crush study " << sc.name << ": point " << i + 1 << "/" << points.size() << " (" << p.parameter
              << " = " << p.value << ", " << p.cmd.tests << " tests) in " << (dir / p.dir).string() << "\n";
    try {
      outcomes.push_back(p.cmd.engine.precision == "float" ? run_study_point<float>(p, dir / p.dir)
                                                           : run_study_point<double>(p, dir / p.dir));
    } catch (const campaign_error& e) {  // a test of this point failed: the others still run
      std::cerr << "crush study " << sc.name << ": point " << p.dir << " failed: " << e.what() << "\n";
      point_outcome o;
      o.n_tests = p.cmd.tests;
      o.fit_error = std::string("failed: ") + e.what();
      outcomes.push_back(std::move(o));
      ++failed_points;
    }
    if (campaign_interrupted.load()) break;
  }

  // study.csv: one row per point (the tests study: one per checkpoint of the convergence table).
  std::vector<tradeoff_error> errors(outcomes.size());
  if (sc.name == "tradeoff" && !outcomes.empty())
    for (std::size_t i = 0; i < outcomes.size(); ++i) errors[i] = compare(outcomes[i], outcomes[0]);
  const fs::path csv = dir / "study.csv", tmp = dir / "study.csv.tmp";
  {
    std::ofstream out(tmp);
    out << study_header << '\n';
    auto line = [&](const study_point& p, const std::string& value, double x, std::size_t n_done, std::size_t n_fitted,
                    std::size_t n_zero, double m, double ml, double mh, double s, double sl, double sh, double ad,
                    double ks, const point_outcome& o, const tradeoff_error* e) {
      out << sc.name << ',' << csv_text(p.dir) << ',' << p.parameter << ',' << csv_text(value) << ',' << csv_number(x)
          << ',' << p.cmd.tests << ',' << n_done << ',' << n_fitted << ',' << n_zero << ',' << csv_number(m) << ','
          << csv_number(ml) << ',' << csv_number(mh) << ',' << csv_number(s) << ',' << csv_number(sl) << ','
          << csv_number(sh) << ',' << csv_number(ad) << ',' << csv_number(ks) << ',' << csv_number(o.seconds_per_test)
          << ',' << csv_number(o.test_seconds) << ',';
      if (e)
        out << e->n_common << ',' << csv_number(e->peak_median) << ',' << csv_number(e->peak_p90) << ','
            << csv_number(e->m) << ',' << csv_number(e->sigma0);
      else
        out << ",,,,";
      out << '\n';
    };
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      const study_point& p = points[i];
      const point_outcome& o = outcomes[i];
      if (sc.name == "tests") {
        for (const auto& c : o.convergence)
          line(p, std::to_string(c.n), static_cast<double>(c.n), c.n, 0, 0, c.m, c.m_low, c.m_high, c.sigma0,
               c.sigma0_low, c.sigma0_high, point_outcome::nan, point_outcome::nan, o, nullptr);
      }
      if (sc.name != "tests" || o.convergence.empty() || o.convergence.back().n != o.n_done)
        line(p, sc.name == "tests" ? std::to_string(o.n_done) : p.value,
             sc.name == "tests" ? static_cast<double>(o.n_done) : p.x, o.n_done, o.n_fitted, o.n_zero, o.m, o.m_low,
             o.m_high, o.sigma0, o.sigma0_low, o.sigma0_high, o.anderson_darling, o.ks, o, sc.name == "tradeoff" ? &errors[i] : nullptr);
    }
  }
  fs::rename(tmp, csv);

  // Text table on stdout.
  std::printf("crush study %s: %zu of %zu points in %s\n", sc.name.c_str(), outcomes.size(), points.size(),
              dir.string().c_str());
  std::printf("  %-40s %7s %8s %-17s %12s %-25s %9s\n", "point", "tests", "m", "m bounds", "sigma_0 (Pa)",
              "sigma_0 bounds", "s/test");
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const point_outcome& o = outcomes[i];
    std::printf("  %-40s %3zu/%-3zu %8.4g %7.4g .. %-7.4g %12.5g %11.5g .. %-11.5g %9.3g\n",
                (points[i].parameter + " = " + points[i].value).c_str(), o.n_done, o.n_tests, o.m, o.m_low, o.m_high,
                o.sigma0, o.sigma0_low, o.sigma0_high, o.seconds_per_test);
    if (sc.name == "tradeoff" && i > 0)
      std::printf("  %-40s peak-force error median %.3g, 90th percentile %.3g (%zu seeds); m %+.3g, sigma_0 %+.3g\n",
                  "", errors[i].peak_median, errors[i].peak_p90, errors[i].n_common, errors[i].m, errors[i].sigma0);
  }

  // The size effect: sigma_0* against d, its slope and -3/m (the paper's Eq. 2).
  if (sc.name == "size" && outcomes.size() == points.size()) {
    std::vector<double> d, s;
    for (const auto& o : outcomes)
      for (const auto& r : o.rows)
        if (r.sigma > 0) {
          d.push_back(r.diameter);
          s.push_back(r.sigma);
        }
    const auto f = stats::fit_size_effect<double>(d, s, {}, 0.6e-3, 0.9);
    std::ofstream out(dir / "size_effect.csv");
    out << "slope,slope_low,slope_high,expected_slope,expected_slope_low,expected_slope_high,joint_m,joint_m_low,"
           "joint_m_high,joint_sigma0_Pa,d0_m,line_chi_squared,line_p_value\n"
        << csv_number(f.slope) << ',' << csv_number(f.slope_low) << ',' << csv_number(f.slope_high) << ','
        << csv_number(f.expected_slope) << ',' << csv_number(f.expected_slope_low) << ','
        << csv_number(f.expected_slope_high) << ',' << csv_number(f.joint.m) << ','
        << csv_number(f.joint_bounds.m_low) << ',' << csv_number(f.joint_bounds.m_high) << ','
        << csv_number(f.joint.sigma0) << ',' << csv_number(f.d0) << ',' << csv_number(f.line_chi_squared) << ','
        << csv_number(f.line_p_value) << '\n';
    std::printf("  size effect: slope of ln sigma_0* on ln d %.3f (90 %% %.3f .. %.3f); -3/m of the joint fit %.3f "
                "(%.3f .. %.3f), joint m %.3g\n",
                f.slope, f.slope_low, f.slope_high, f.expected_slope, f.expected_slope_low, f.expected_slope_high,
                f.joint.m);
  }
  if (sc.name == "velocity" || sc.name == "tradeoff")
    std::printf("  (the event-driven and FIRE solvers are quasi-static: the platen speed does not enter them)\n");
  std::printf("wrote %s\n", csv.string().c_str());
  std::fflush(stdout);

  if (!base.no_plots) {
    const std::string script = std::string(CRUSH_SOURCE_DIR) + "/scripts/plot_study.py";
    const std::string python = detail::find_python();
    if (python.empty() || ::access(script.c_str(), R_OK) != 0) {
      std::cerr << "crush study: plot skipped (no python3 or no " << script << ")\n";
    } else {
      const int rc = detail::run_program({python, script, dir.string()});
      if (rc == 0) std::cerr << "crush study: plot " << (dir / "study.png").string() << "\n";
      else std::cerr << "crush study: plot failed (" << python << " exited " << rc << "); run: " << python << " "
                     << script << " " << dir.string() << "\n";
    }
  }
  if (campaign_interrupted.load() || outcomes.size() < points.size() ||
      std::any_of(outcomes.begin(), outcomes.end(), [](const point_outcome& o) { return !o.complete; })) {
    if (campaign_interrupted.load()) {
      std::cerr << "crush study: interrupted; continue with the same command and --resume\n";
      return interrupted_status;
    }
  }
  if (failed_points > 0) {
    std::cerr << "crush study: " << failed_points << " point" << (failed_points == 1 ? "" : "s")
              << " failed (their rows in study.csv are empty; the finished tests are kept)\n";
    return failure;
  }
  return success;
}

}  // namespace

CLI::App* add_study(CLI::App& root, int& status) {
  auto sc = std::make_shared<study_command>();
  sc->cmd.tests = 100;
  sc->cmd.every = 10;
  CLI::App* sub = root.add_subcommand(
      "study",
      "A set of campaigns varying one parameter, each in its own sub-directory of --out (resumable), with "
      "study.csv and study.png: " + study_list());
  sub->add_option("name", sc->name, "The study: " + study_list())->required();
  sc->cmd.add_to(sub);
  if (CLI::Option* t = sub->get_option_no_throw("--tests")) t->description("Tests per campaign point (tradeoff: seeds)");
  sub->callback([sc, sub, &status] {
    const auto& names = study_names();
    if (std::find(names.begin(), names.end(), sc->name) == names.end())
      throw usage_error("crush study: unknown study '" + sc->name + "' (choose from " + study_list() + ")");
    sc->cmd.command_line = {"crush", "study", sc->name};
    for (const CLI::Option* o : sub->get_options())
      for (const std::string& v : o->results())
        if (o->get_name() != "--help" && o->get_name() != "name")
          sc->cmd.command_line.push_back(o->get_name() + (v.empty() ? "" : " " + v));
    status = run_study(*sc);
  });
  return sub;
}

}  // namespace crush::cli
