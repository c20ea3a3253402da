// examples/cli/calibrate_command.hpp: the options of `crush calibrate` (the particle and engine
// options of `crush campaign`, the targets, the search) and its runner for one scalar type
// (calibrate_run_double.cpp, _float.cpp). See docs/calibration.md.
#pragma once

#include "campaign_command.hpp"
#include "cli.hpp"

#include <crush/calibrate/calibrate.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace crush::cli {

struct calibrate_command {
  campaign_command particle;  // particle, engine, --tests, --seed, --threads, --out, --json, --one-draw
  double target_m = std::numeric_limits<double>::quiet_NaN();
  double target_sigma0 = std::numeric_limits<double>::quiet_NaN();
  std::string strengths_file, column;
  calibration_options search;
  std::uint64_t verify_seed = 0;
  bool no_verify = false;
  CLI::Option* target_m_opt = nullptr;
  CLI::Option* target_s_opt = nullptr;
  CLI::Option* strengths_opt = nullptr;
  CLI::Option* verify_seed_opt = nullptr;

  void add_to(CLI::App* sub) {
    particle.tests = 300;
    particle.add_to(sub);
    // The strength law is what is calibrated; every evaluation is resumed.
    for (const char* name : {"--distribution", "--mean", "--sd", "--resume", "--every", "--no-plots"})
      if (CLI::Option* o = sub->get_option_no_throw(name)) sub->remove_option(o);
    sub->get_option("--out")->description(
        "Calibration directory: calibration.csv, calibration.json, evaluations/<one campaign per evaluation>");
    sub->get_option("--tests")->description("Tests per evaluation (one campaign)");
    sub->get_option("--seed")->description(
        "Master seed of every search evaluation (common random numbers); the verification uses --verify-seed");
    sub->get_option("--json")->description("Print calibration.json on stdout");
    target_m_opt = sub->add_option("--target-m", target_m, "Target Weibull modulus m");
    target_s_opt = sub->add_option("--target-sigma0", target_sigma0, "Target characteristic strength sigma_0 (Pa)");
    strengths_opt = sub->add_option("--strengths", strengths_file,
                                    "CSV of measured strengths (as crush fit reads them): the targets are their fit")
                        ->check(CLI::ExistingFile);
    CLI::Option* col = sub->add_option("--column", column, "The column of strengths in --strengths");
    col->needs(strengths_opt);
    strengths_opt->excludes(target_m_opt);
    strengths_opt->excludes(target_s_opt);
    sub->add_option("--ratio-min", search.ratio_min, "Smallest SD/Av searched")->capture_default_str();
    sub->add_option("--ratio-max", search.ratio_max, "Largest SD/Av searched")->capture_default_str();
    sub->add_option("--scan-points", search.scan_points, "SD/Av values log-spaced over the range, evaluated first")
        ->capture_default_str()
        ->check(non_negative_integer);
    sub->add_option("--initial-mean", search.initial_mean, "Av of the search of SD/Av (Pa)")->capture_default_str();
    sub->add_option("--m-tolerance", search.m_tolerance,
                    "Accepted |m/m* - 1| (default: a quarter of the standard error of m at --tests)");
    sub->add_option("--sigma0-tolerance", search.sigma0_tolerance,
                    "Accepted |sigma_0/sigma_0* - 1| (default: a quarter of the standard error of sigma_0)");
    sub->add_option("--ratio-tolerance", search.ratio_tolerance,
                    "Resolution of the search in ln(SD/Av) (default: the m tolerance)");
    sub->add_option("--max-evaluations", search.max_evaluations, "Evaluations of the search in all")
        ->capture_default_str()
        ->check(non_negative_integer);
    sub->add_option("--max-joint-steps", search.max_joint_steps,
                    "Newton steps in (SD/Av, Av) together after passes that end off target (0: none)")
        ->capture_default_str()
        ->check(non_negative_integer);
    verify_seed_opt = sub->add_option("--verify-seed", verify_seed, "Master seed of the verification (default: --seed + 1)");
    sub->add_option("--verify-tests", search.verify_tests, "Tests of the verification (default: --tests)")
        ->check(non_negative_integer);
    sub->add_flag("--no-verify", no_verify, "Skip the verification campaign on fresh seeds");
  }

  /// The options of the search, from the command line (after parsing).
  calibration_options options() const {
    calibration_options o = search;
    o.tests = particle.tests;
    o.seed = particle.seed;
    if (verify_seed_opt->count() > 0) o.verify_seed = verify_seed;
    o.verify = !no_verify;
    return o;
  }
};

/// Runs `crush calibrate` for scalar T (calibrate_run_double.cpp, _float.cpp).
template <std::floating_point T>
int run_calibrate_command(const calibrate_command& c);

extern template int run_calibrate_command<double>(const calibrate_command&);
extern template int run_calibrate_command<float>(const calibrate_command&);

}  // namespace crush::cli
