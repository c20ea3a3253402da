// examples/cli/engine_options.hpp: the options shared by the commands that run diametral tests
// (test, campaign, calibrate, study): physics, solver, stop rules, and bond strengths.
#pragma once

#include "cli.hpp"

#include <crush/fixture/configured_test.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <variant>

namespace crush::cli {

/// Physics, solver and stop rules of a diametral test.
struct engine_options {
  double velocity = 1e-4;       // m/s
  double damping = 0.2;
  double dt_factor = 0.5;
  double dt = 0;                // s; 0: dt_factor x P-wave
  double young = 100e6;         // Pa
  double poisson = 0.25;        // YADE ks/kn
  double friction_deg = 28.6479;  // 0.5 rad
  double density = 2650;        // kg/m^3
  double platen_young = 1e12;   // Pa
  double diameter = 0;          // m; 0: the grain's (or the platen gap)
  double stop_drop = 0.2;
  double max_strain = 0.1;
  std::uint64_t max_steps = 0;
  std::string solver = "leapfrog";
  std::string failure = "tension-or-shear";
  std::string reference = "force-free";
  std::string precision = "double";
  bool moments = false;
  bool seat = false;
  double fire_increment = fire_options{}.increment_strain;
  double fire_tolerance = fire_options{}.force_tolerance;
  std::string fire_avalanche = "dynamic";
  std::string fire_history = "committed";
  std::size_t fire_quiet_steps = fire_options{}.avalanche_quiet_steps;
  std::string event_avalanche = "most-overloaded";
  std::string event_broken = "removed";
  std::string event_loose = "eject";

  /// The defaults of the commands that run many tests (campaign, calibrate, study): the
  /// event-driven solver with bond moments, the only engine fast enough for the paper's 600-test
  /// samples on two cores (1.9 CPU s per test in the 600-test main job; FIRE 13-32 s, explicit
  /// with moments about 250 s: docs/campaign.md)
  /// and one whose accuracy docs/speed-accuracy.md measures. Without moments the bonded network
  /// left after the flaws break is a mechanism (docs/engine.md). `crush test` keeps the paper's
  /// YADE test (explicit leapfrog, no moments).
  static engine_options for_campaigns() {
    engine_options e;
    e.solver = "event";
    e.moments = true;
    return e;
  }

  void add_to(CLI::App* app) {
    app->add_option("--velocity", velocity, "Top platen speed (m/s)")->capture_default_str();
    app->add_option("--damping", damping, "Cundall local damping coefficient")->capture_default_str();
    app->add_option("--dt-factor", dt_factor, "Time step as a fraction of YADE's P-wave step")->capture_default_str();
    app->add_option("--dt", dt, "Time step (s); overrides --dt-factor");
    app->add_option("--young", young, "Sub-sphere Young's modulus, YADE's contact modulus (Pa)")->capture_default_str();
    app->add_option("--poisson", poisson, "YADE's 'poisson': the ratio ks/kn")->capture_default_str();
    app->add_option("--friction-deg", friction_deg, "Interparticle friction angle (degrees)")->capture_default_str();
    app->add_option("--density", density, "Sub-sphere density (kg/m^3)")->capture_default_str();
    app->add_option("--platen-young", platen_young, "Platen Young's modulus (Pa)")->capture_default_str();
    app->add_option("--diameter", diameter, "Grain diameter d of sigma = F/d^2 (m); default: the platen gap");
    app->add_option("--stop-drop", stop_drop,
                    "Stop once the force is below this fraction of the peak and the grain has lost its "
                    "load path; 0 runs to the displacement cap")->capture_default_str();
    app->add_option("--max-strain", max_strain, "Displacement cap as a fraction of d")->capture_default_str();
    app->add_option("--max-steps", max_steps, "Step limit (0: none)")->check(non_negative_integer);
    app->add_option("--solver", solver,
                    "Solver: leapfrog (YADE), verlet, euler (explicit), fire (quasi-static), event "
                    "(event-driven sequentially linear)")
        ->check(CLI::IsMember({"leapfrog", "verlet", "euler", "fire", "event"}))->capture_default_str();
    app->add_option("--event-avalanche", event_avalanche,
                    "Event solver: break the most overloaded bond and re-solve, or all overloaded at once")
        ->check(CLI::IsMember({"most-overloaded", "all-overloaded"}))->capture_default_str();
    app->add_option("--event-broken", event_broken,
                    "Event solver: a broken bond is removed, or leaves a frictionless compression contact")
        ->check(CLI::IsMember({"removed", "contact"}))->capture_default_str();
    app->add_option("--event-loose", event_loose,
                    "Event solver: a piece cut off from the main body that does not rest on the bottom platen is "
                    "taken out of the test (eject) when it is cut off (broken bonds removed) or when the re-solve "
                    "after a break would squeeze it out beyond the free travel (broken bonds as contacts); or kept, "
                    "where such a piece ends the test as a mechanism (keep)")
        ->check(CLI::IsMember({"eject", "keep"}))->capture_default_str();
    app->add_option("--fire-increment", fire_increment, "FIRE platen increment per load step, as a fraction of d")
        ->capture_default_str();
    app->add_option("--fire-tolerance", fire_tolerance, "FIRE equilibrium tolerance (relative residual force)")
        ->capture_default_str();
    app->add_option("--fire-avalanche", fire_avalanche,
                    "FIRE: the bonds that break at an equilibrium release their load by relaxation "
                    "(quasi-static) or by the explicit damped dynamics at fixed platen (dynamic)")
        ->check(CLI::IsMember({"quasi-static", "dynamic"}))->capture_default_str();
    app->add_option("--fire-history", fire_history,
                    "FIRE: every force evaluation starts from the spring history of the last "
                    "equilibrium (committed), or every iteration updates it (iterative)")
        ->check(CLI::IsMember({"committed", "iterative"}))->capture_default_str();
    app->add_option("--fire-quiet-steps", fire_quiet_steps,
                    "FIRE dynamic avalanche: it ends after this many explicit steps without a break")
        ->check(CLI::Range(std::size_t{1}, std::size_t{100000000}))->capture_default_str();
    app->add_option("--failure", failure, "Failure criterion")
        ->check(CLI::IsMember({"tension-or-shear", "tension-and-shear", "linear-sum"}))->capture_default_str();
    app->add_option("--bond-reference", reference,
                    "force-free: bonds start unloaded; yade: stock YADE (a bond across a gap starts in tension)")
        ->check(CLI::IsMember({"force-free", "yade"}))->capture_default_str();
    app->add_option("--precision", precision, "Scalar type of the simulation")
        ->check(CLI::IsMember({"double", "float"}))->capture_default_str();
    app->add_flag("--moments,!--no-moments", moments,
                  std::string("Bending and twisting springs in the bonds (YADE momentRotationLaw); default: ") +
                      (moments ? "on (--no-moments: none)" : "off"));
    app->add_flag("--seat", seat, "Rotate the grain first to a stable seat (a local minimum of its height)");
  }

  template <std::floating_point T>
  test_setup<T> setup() const {
    test_setup<T> s;
    s.spheres.young = static_cast<T>(young);
    s.spheres.poisson = static_cast<T>(poisson);
    s.spheres.density = static_cast<T>(density);
    require_in_range("--friction-deg", friction_deg, 0.0, 90.0, "degrees");
    s.spheres.friction_angle = static_cast<T>(friction_deg * std::numbers::pi / 180);
    s.platen_young = static_cast<T>(platen_young);
    s.failure = failure == "tension-and-shear" ? failure_rule::tension_and_shear
              : failure == "linear-sum"        ? failure_rule::linear_interaction_sum
                                               : failure_rule::tension_or_shear;
    s.moments = moments;
    s.seat = seat;
    s.reference = reference == "yade" ? bond_reference::yade_stock : bond_reference::force_free;
    s.integrator = solver == "verlet" ? integrator_kind::verlet
                 : solver == "euler"  ? integrator_kind::euler
                 : solver == "fire"   ? integrator_kind::fire
                 : solver == "event"  ? integrator_kind::event
                                      : integrator_kind::leapfrog;
    s.event.avalanche = event_avalanche == "all-overloaded" ? avalanche_rule::all_overloaded
                                                            : avalanche_rule::most_overloaded;
    s.event.broken = event_broken == "contact" ? broken_bond_rule::contact : broken_bond_rule::removed;
    s.event.loose = event_loose == "keep" ? loose_piece_rule::keep : loose_piece_rule::eject;
    s.fire.increment_strain = fire_increment;
    s.fire.force_tolerance = fire_tolerance;
    s.fire.dynamic_avalanche = fire_avalanche == "dynamic";
    s.fire.committed_history = fire_history == "committed";
    s.fire.avalanche_quiet_steps = fire_quiet_steps;
    s.damping = static_cast<T>(damping);
    s.test.velocity = static_cast<T>(velocity);
    s.test.dt = static_cast<T>(dt);
    s.test.dt_factor = static_cast<T>(dt_factor);
    s.test.stop_drop = static_cast<T>(stop_drop);
    s.test.max_strain = static_cast<T>(max_strain);
    s.test.diameter = static_cast<T>(diameter);
    s.test.max_steps = max_steps;
    s.validate();
    return s;
  }
};

/// A bond-strength distribution chosen at run time, parameterised by --mean and --sd (Pa).
template <std::floating_point T>
using any_distribution = std::variant<rectified_normal<T>, truncated_normal<T>, weibull<T>, uniform<T>,
                                      constant<T>, lognormal<T>>;

/// Bond-strength options.
struct strength_options {
  std::string distribution = "rectified-normal";
  double mean = 500e3;  // Pa
  double sd = 700e3;    // Pa
  std::uint64_t seed = 1;
  bool one_draw = false;

  void add_to(CLI::App* app, bool with_seed = true) {
    app->add_option("--distribution", distribution,
                    "Bond cohesion law: rectified-normal (the paper), truncated-normal, weibull, uniform, "
                    "constant, lognormal")
        ->check(CLI::IsMember({"rectified-normal", "truncated-normal", "weibull", "uniform", "constant", "lognormal"}))
        ->capture_default_str();
    app->add_option("--mean", mean,
                    "Cohesion mean (Pa): of the parent normal for the normal laws, of the law otherwise")
        ->capture_default_str();
    app->add_option("--sd", sd, "Cohesion standard deviation (Pa), same convention as --mean")->capture_default_str();
    if (with_seed) app->add_option("--seed", seed, "Seed of the bond-strength sample")->capture_default_str();
    app->add_flag("--one-draw", one_draw, "Normal and shear strengths of a bond from one draw (default: independent)");
  }

  template <std::floating_point T>
  any_distribution<T> make() const {
    const T m = static_cast<T>(mean), s = static_cast<T>(sd);
    if (distribution == "truncated-normal") return truncated_normal<T>(m, s, T(0));
    if (distribution == "weibull") return weibull_from_moments(m, s);
    if (distribution == "uniform") {
      require_non_negative("--sd", s, "Pa");
      const T h = std::sqrt(T(3)) * s;  // U(a, b): sd = (b - a) / sqrt(12)
      if (m - h < T(0))
        throw invalid_argument(detail::cat("uniform cohesions need mean >= sqrt(3) sd so that none is negative, got mean ",
                                           m, " Pa and sd ", s, " Pa"));
      return uniform<T>(m - h, m + h);
    }
    if (distribution == "constant") {
      require_non_negative("--mean", m, "Pa");  // else refused later as "bond 0 normal strength"
      return constant<T>(m);
    }
    if (distribution == "lognormal") return lognormal<T>::from_mean_sd(m, s);
    return rectified_normal<T>(m, s);
  }

  template <std::floating_point T>
  void sample(const agglomerate<T>& a, random_engine& g, bond_strengths<T>& out) const {
    const any_distribution<T> d = make<T>();
    std::visit([&](const auto& dist) {
      sample_bond_strengths(a, dist, dist, g, out, one_draw ? strength_draw::one_draw : strength_draw::independent);
    }, d);
  }

 private:
  // Weibull shape k from the coefficient of variation: cv^2 = G(1+2/k)/G(1+1/k)^2 - 1, which falls
  // monotonically in k; bisection on log k. Scale = mean / G(1+1/k).
  template <std::floating_point T>
  static weibull<T> weibull_from_moments(T m, T s) {
    require_positive("--mean", m, "Pa");
    require_positive("--sd", s, "Pa");
    const double cv = static_cast<double>(s / m);
    auto cv_of = [](double k) {
      const double g1 = std::tgamma(1 + 1 / k);
      return std::sqrt(std::tgamma(1 + 2 / k) / (g1 * g1) - 1);
    };
    double lo = 0.05, hi = 500;
    if (cv > cv_of(lo) || cv < cv_of(hi))
      throw invalid_argument(detail::cat("no Weibull law with shape in [0.05, 500] has sd/mean = ", cv));
    for (int it = 0; it < 200; ++it) {
      const double mid = std::sqrt(lo * hi);
      (cv_of(mid) > cv ? lo : hi) = mid;
    }
    const double k = std::sqrt(lo * hi);
    return weibull<T>(static_cast<T>(k), static_cast<T>(static_cast<double>(m) / std::tgamma(1 + 1 / k)));
  }
};

}  // namespace crush::cli
