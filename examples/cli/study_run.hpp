// examples/cli/study_run.hpp: what one campaign point of `crush study` gives (study_run_impl.hpp).
#pragma once

#include "study_points.hpp"

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace crush::cli {

/// The outcome of one campaign point, in double whatever the point's precision.
struct point_outcome {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::size_t n_tests = 0, n_done = 0, n_fitted = 0, n_zero = 0;
  bool complete = false;
  double m = nan, m_low = nan, m_high = nan, sigma0 = nan, sigma0_low = nan, sigma0_high = nan;
  double anderson_darling = nan, ks = nan;
  std::string fit_error;
  double seconds_per_test = nan, test_seconds = 0;  // from timings.csv: every finished test, all runs
  struct running {
    std::size_t n;
    double m, m_low, m_high, sigma0, sigma0_low, sigma0_high;
  };
  std::vector<running> convergence;
  struct row {
    std::uint64_t index;
    double peak_force, sigma, diameter;
  };
  std::vector<row> rows;  // sorted by index
};

/// Runs the campaign of a point in `dir` (resuming it with the point's --resume).
template <std::floating_point T>
point_outcome run_study_point(const study_point& pt, const std::filesystem::path& dir);

extern template point_outcome run_study_point<double>(const study_point&, const std::filesystem::path&);
extern template point_outcome run_study_point<float>(const study_point&, const std::filesystem::path&);

}  // namespace crush::cli
