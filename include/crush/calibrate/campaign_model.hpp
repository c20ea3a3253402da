// crush/calibrate/campaign_model.hpp: the DEM forward model of a calibration: each evaluation
// (Av, SD, seed, tests) is a Monte Carlo campaign (crush::run_campaign) of a particle design under
// a test setup with rectified N(Av, SD) bond strengths, in its own resumable campaign directory,
// so that an interrupted calibration loses nothing and the same call continues it.
#pragma once

#include <crush/calibrate/calibrate.hpp>
#include <crush/campaign/campaign.hpp>
#include <crush/core/error.hpp>
#include <crush/strength/distributions.hpp>

#include <charconv>
#include <chrono>
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace crush {

/// Thrown when a campaign of the calibration was interrupted (campaign_options::interrupt): what
/// is done is kept in its directory; the same calibration continues it.
class calibration_interrupted : public error {
 public:
  using error::error;
};

/// A null observer factory: no progress.
struct no_campaign_progress {
  /// The observer of an evaluation: one that observes nothing.
  null_campaign_observer operator()(std::size_t /*evaluation*/) const { return {}; }
};

namespace detail {
/// The shortest text that reads back as the same value (std::to_chars).
template <std::floating_point T>
std::string shortest_text(T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace detail

/// A ForwardModel running DEM campaigns. `base` gives the threads, the draw mode, the convergence
/// step, the interrupt flag, extra parameters and info; tests, seed, out and resume are set per
/// evaluation. Evaluation (Av, SD, S) goes to `dir/av<Av>_sd<SD>_seed<S>` (the values' shortest
/// text), always with resume: asking again reads it back (and a larger `tests` extends it).
/// `progress(k)` makes the campaign observer of the k-th model call (e.g. a progress_line).
template <std::floating_point T, class ProgressFactory = no_campaign_progress>
class campaign_model {
 public:
  /// Campaigns of `design` under `setup` with the options `base`, in subdirectories of `dir`
  /// (created when first needed). Throws invalid_argument on an invalid setup or an empty `dir`.
  campaign_model(particle_design<T> design, test_setup<T> setup, campaign_options base, std::filesystem::path dir,
                 ProgressFactory progress = {})
      : design_(std::move(design)), setup_(std::move(setup)), base_(std::move(base)), dir_(std::move(dir)),
        progress_(std::move(progress)) {
    setup_.validate();
    if (dir_.empty()) throw invalid_argument("calibration: the campaign model needs an output directory");
  }

  /// The directory of evaluation (Av, SD, seed).
  std::filesystem::path directory(T mean, T sd, std::uint64_t seed) const {
    return dir_ / ("av" + detail::shortest_text(mean) + "_sd" + detail::shortest_text(sd) + "_seed" +
                   std::to_string(seed));
  }

  /// Runs (or resumes, or reads back) the campaign of `tests` tests with master seed `seed` and
  /// bond strengths rectified N(mean, sd) (Pa); returns the strengths sigma (Pa) in test order,
  /// the tests that hit the displacement cap or step limit, and the directory. Throws
  /// calibration_interrupted if the campaign stopped before all its tests were done.
  forward_sample<T> operator()(T mean, T sd, std::uint64_t seed, std::size_t tests) {
    const auto t0 = std::chrono::steady_clock::now();
    campaign_options o = base_;
    o.tests = tests;
    o.seed = seed;
    o.out = directory(mean, sd, seed);
    o.resume = true;
    // The strength law is recorded by describe_campaign (strength.*); a caller's option names for
    // it (crush calibrate records --mean/--sd) are set to this evaluation's values.
    if (o.extra_parameters.find("--mean")) o.extra_parameters.set("--mean", static_cast<double>(mean));
    if (o.extra_parameters.find("--sd")) o.extra_parameters.set("--sd", static_cast<double>(sd));
    if (o.extra_parameters.find("--seed")) o.extra_parameters.set("--seed", seed);
    std::filesystem::create_directories(dir_);
    ++calls_;
    auto observer = progress_(calls_);
    const campaign_result<T> r = run_campaign(design_, rectified_normal<T>(mean, sd), setup_, o, observer);
    if (!r.complete)
      throw calibration_interrupted(detail::cat("calibration: the campaign in ", o.out.string(), " stopped after ",
                                                r.summary.n_done, " of ", tests,
                                                " tests; run the same calibration again to continue it"));
    forward_sample<T> s;
    s.strengths.reserve(r.rows.size());
    for (const auto& row : r.rows) {
      s.strengths.push_back(row.sigma);
      if (row.reason == stop_reason::displacement_cap || row.reason == stop_reason::step_limit) ++s.capped;
    }
    s.reused = r.new_tests == 0;
    s.location = o.out.string();
    s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
  }

  std::size_t calls() const noexcept { return calls_; }  ///< evaluations asked of the model so far

 private:
  particle_design<T> design_;
  test_setup<T> setup_;
  campaign_options base_;
  std::filesystem::path dir_;
  ProgressFactory progress_;
  std::size_t calls_ = 0;
};

}  // namespace crush
