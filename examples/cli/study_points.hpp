// examples/cli/study_points.hpp: the studies of `crush study NAME` (the paper's parameter studies,
// issue 8; the speed-accuracy trade-off, issue 6; the failure laws, issue 10): each study is a list
// of campaign points, one campaign directory per point. See docs/reproducing-the-paper.md and
// docs/speed-accuracy.md.
#pragma once

#include "campaign_command.hpp"
#include "cli.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace crush::cli {

/// One campaign of a study: the study's command with some parameters changed.
struct study_point {
  std::string dir;        // sub-directory of the study directory
  std::string parameter;  // the varied parameter's name (a column of study.csv)
  std::string value;      // its value as text
  double x = 0;           // its value as a number (for the plots)
  campaign_command cmd;   // the campaign (its --out is set by the study)
  // A packed sphere other than the command's particle (count, size): all three set.
  std::optional<std::size_t> count;
  std::optional<double> radius, diameter;
  // Flaws by omission instead of random strengths: this fraction of sub-spheres is removed from
  // the packing in every test (its own random choice) and every bond gets the strength --mean.
  std::optional<double> omitted_fraction;
};

/// The names of the studies, in the order of `crush study --help`.
inline const std::vector<std::string>& study_names() {
  static const std::vector<std::string> names = {"tests", "count", "velocity", "size", "sd-ratio",
                                                 "mean",  "flaws", "laws",     "tradeoff"};
  return names;
}

inline std::string study_list() {
  std::string s;
  for (const auto& n : study_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

inline bool explicit_solver(const std::string& s) { return s == "leapfrog" || s == "verlet" || s == "euler"; }

/// A number as a short directory-safe text: 0.0001 -> "0.0001", 2.5e-05 -> "2.5e-05".
inline std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// The points of study `name` from the study's command `base`. Throws usage_error for a study
/// that cannot run with the given options.
inline std::vector<study_point> make_study_points(const std::string& name, const campaign_command& base) {
  std::vector<study_point> pts;
  auto point = [&](std::string dir, std::string parameter, std::string value, double x) -> study_point& {
    study_point p{std::move(dir), std::move(parameter), std::move(value), x, base, {}, {}, {}, {}};
    pts.push_back(std::move(p));
    return pts.back();
  };
  auto needs_packing = [&] {
    if (base.from_files())
      throw usage_error("crush study " + name + " packs its own particles: --spheres/--bonds cannot be used");
  };

  if (name == "tests") {
    point("campaign", "tests", std::to_string(base.tests), static_cast<double>(base.tests));
  } else if (name == "count") {
    // The paper's Section 4.1: 500 to 3000 sub-spheres in the 0.6 mm grain.
    needs_packing();
    const std::size_t counts[] = {500, 1000, 2000, 3000};
    const double radii[] = {0.030e-3, 0.025e-3, 0.020e-3, 0.017e-3};
    for (int i = 0; i < 4; ++i) {
      study_point& p = point("count-" + std::to_string(counts[i]), "count", std::to_string(counts[i]),
                             static_cast<double>(counts[i]));
      p.count = counts[i];
      p.radius = radii[i];
      p.diameter = 0.6e-3;
      // The large particles cost 2 to 4 times more per test: half the tests (at least 10).
      if (counts[i] > 1000) p.cmd.tests = std::max<std::size_t>(std::min<std::size_t>(base.tests, 10), base.tests / 2);
    }
  } else if (name == "velocity") {
    if (!explicit_solver(base.engine.solver))
      throw usage_error("crush study velocity: --solver " + base.engine.solver +
                        " is rate-free (quasi-static): the platen speed only matters for an explicit solver "
                        "(--solver leapfrog, verlet or euler)");
    for (double v : {1e-5, 1e-4, 1e-3}) {  // 0.01, 0.1, 1 mm/s (the paper's Section 4.2)
      study_point& p = point("velocity-" + short_number(v), "velocity_m_per_s", short_number(v), v);
      p.cmd.engine.velocity = v;
    }
  } else if (name == "size") {
    // The paper's Section 4.3: 0.48, 0.60, 0.72 mm with sub-spheres of 0.025 mm.
    needs_packing();
    const double ds[] = {0.48e-3, 0.60e-3, 0.72e-3};
    const std::size_t counts[] = {500, 1000, 1700};
    for (int i = 0; i < 3; ++i) {
      study_point& p = point("size-" + short_number(ds[i] * 1e3) + "mm", "diameter_m", short_number(ds[i]), ds[i]);
      p.count = counts[i];
      p.radius = 0.025e-3;
      p.diameter = ds[i];
    }
  } else if (name == "sd-ratio") {
    for (double r : {0.25, 0.5, 1.0, 1.4, 2.0}) {
      study_point& p = point("sd-ratio-" + short_number(r), "sd_over_mean", short_number(r), r);
      p.cmd.strength.sd = r * base.strength.mean;
    }
  } else if (name == "mean") {
    for (double av : {250e3, 500e3, 1000e3, 2000e3}) {
      study_point& p = point("mean-" + short_number(av / 1e3) + "kPa", "mean_Pa", short_number(av), av);
      p.cmd.strength.mean = av;
      p.cmd.strength.sd = 1.4 * av;
    }
  } else if (name == "flaws") {
    needs_packing();
    point("random-strengths", "omitted_fraction", "0", 0.0);
    for (double f : {0.1, 0.2, 0.3}) {
      study_point& p = point("omission-" + short_number(f), "omitted_fraction", short_number(f), f);
      p.omitted_fraction = f;
      p.cmd.strength.distribution = "constant";
      p.cmd.strength.sd = 0;
    }
  } else if (name == "laws") {
    for (const char* failure : {"tension-or-shear", "tension-and-shear", "linear-sum"})
      for (bool moments : {true, false}) {
        const std::string v = std::string(failure) + (moments ? "+moments" : "+no-moments");
        study_point& p = point("law-" + v, "law", v, 0.0);
        p.cmd.engine.failure = failure;
        p.cmd.engine.moments = moments;
      }
    if (base.engine.solver == "event") {  // the event solver's broken-bond law: removed or a contact
      study_point& p = point("law-tension-or-shear+moments+contact", "law", "tension-or-shear+moments+contact", 0.0);
      p.cmd.engine.failure = "tension-or-shear";
      p.cmd.engine.moments = true;
      p.cmd.engine.event_broken = "contact";
    }
  } else if (name == "tradeoff") {
    // Explicit leapfrog (speeds, damping, time step, float), FIRE (increments, tolerances) and the
    // event solver, all with moments and a seated grain (unseated, the explicit run stops when the
    // grain drifts off its single top contact: docs/event-driven.md), against the slowest explicit
    // run (the reference, first).
    auto eng = [&](std::string dir, std::string value) -> campaign_command& {
      study_point& p = point(std::move(dir), "setting", std::move(value), 0.0);
      p.cmd.engine = base.engine;
      p.cmd.engine.moments = true;
      p.cmd.engine.seat = true;
      return p.cmd;
    };
    auto leapfrog = [&](double v, double damping, double dt_factor, const char* precision) {
      std::string dir = "leapfrog-v" + short_number(v), value = "leapfrog v=" + short_number(v);
      if (damping != engine_options{}.damping) {
        dir += "-damping" + short_number(damping);
        value += " damping=" + short_number(damping);
      }
      if (dt_factor != engine_options{}.dt_factor) {
        dir += "-dt" + short_number(dt_factor);
        value += " dt-factor=" + short_number(dt_factor);
      }
      if (std::string(precision) == "float") {
        dir += "-float";
        value += " float";
      }
      campaign_command& c = eng(dir, value);
      c.engine.solver = "leapfrog";
      c.engine.velocity = v;
      c.engine.damping = damping;
      c.engine.dt_factor = dt_factor;
      c.engine.precision = precision;
    };
    const double d0 = engine_options{}.damping, f0 = engine_options{}.dt_factor;
    leapfrog(2.5e-4, d0, f0, "double");  // the reference
    pts.back().dir = "reference-" + pts.back().dir;
    pts.back().value = "reference: " + pts.back().value;
    leapfrog(5e-4, d0, f0, "double");
    leapfrog(1e-3, d0, f0, "double");
    leapfrog(2e-3, d0, f0, "double");
    leapfrog(1e-3, 0.1, f0, "double");
    leapfrog(1e-3, 0.4, f0, "double");
    leapfrog(1e-3, d0, 0.3, "double");
    leapfrog(1e-3, d0, f0, "float");
    const double inc0 = engine_options{}.fire_increment, tol0 = engine_options{}.fire_tolerance;
    for (double k : {1.0, 4.0}) {
      campaign_command& c = eng("fire-inc" + short_number(k * inc0), "fire increment=" + short_number(k * inc0));
      c.engine.solver = "fire";
      c.engine.fire_increment = k * inc0;
    }
    {
      campaign_command& c = eng("fire-tol" + short_number(10 * tol0), "fire tolerance=" + short_number(10 * tol0));
      c.engine.solver = "fire";
      c.engine.fire_tolerance = 10 * tol0;
    }
    {
      campaign_command& c = eng("fire-quasi-static", "fire quasi-static avalanche");
      c.engine.solver = "fire";
      c.engine.fire_avalanche = "quasi-static";
    }
    {
      campaign_command& c = eng("event", "event most-overloaded");
      c.engine.solver = "event";
    }
    {
      campaign_command& c = eng("event-all-overloaded", "event all-overloaded");
      c.engine.solver = "event";
      c.engine.event_avalanche = "all-overloaded";
    }
    for (auto& p : pts) p.x = static_cast<double>(&p - pts.data());
  } else {
    throw usage_error("crush study: unknown study '" + name + "' (choose from " + study_list() + ")");
  }
  return pts;
}

}  // namespace crush::cli
