// examples/cli/cli.hpp: shared pieces of the crush command-line program.
// Exit codes: 0 success, 1 failure while running, 2 usage error, 3 invalid input data.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <crush/stats/goodness_of_fit.hpp>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace crush::cli {

enum exit_status : int { success = 0, failure = 1, usage = 2, bad_data = 3 };

/// A usage error found after parsing (an option value out of its domain): exit status 2.
struct usage_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Every subcommand registers itself with add_<name>(root, status): it adds the subcommand with
/// its options to `root` and arranges for `status` to receive its exit status when it runs.
CLI::App* add_fit(CLI::App& root, int& status);
CLI::App* add_pack(CLI::App& root, int& status);
CLI::App* add_test(CLI::App& root, int& status);
CLI::App* add_campaign(CLI::App& root, int& status);
CLI::App* add_calibrate(CLI::App& root, int& status);
CLI::App* add_study(CLI::App& root, int& status);

/// For unsigned options (counts, step numbers): CLI11 reads "-1" into an unsigned integer as
/// 2^64 - 1, so a sign is refused before the conversion.
inline const CLI::Validator non_negative_integer(
    [](std::string& s) {
      const auto k = s.find_first_not_of(" \t");
      return k != std::string::npos && s[k] == '-' ? "must be a non-negative integer, got '" + s + "'" : std::string();
    },
    "UINT");

/// A JSON number, or null for a value that is not finite (JSON has no NaN or infinity).
inline nlohmann::json number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

/// [low, high] as a JSON array.
inline nlohmann::json pair(double lo, double hi) { return nlohmann::json::array({number(lo), number(hi)}); }

/// The Weibull law tested at 5 % on a maximum-likelihood fit (stats::weibull_anderson_darling_test).
using weibull_verdict = stats::weibull_anderson_darling_verdict;
inline weibull_verdict weibull_test_5pct(double a2, std::size_t n) { return stats::weibull_anderson_darling_test(a2, n); }
/// "A^2 (1 + 0.2/sqrt n) 4.4 against the 5 % point 0.757: the Weibull law is rejected" (the same
/// words in crush fit, campaign and calibrate).
inline std::string weibull_verdict_text(const weibull_verdict& v) {
  if (!v.valid) return "A^2 (1 + 0.2/sqrt n) not computed (A^2 not finite): the Weibull law is not tested";
  char b[160];
  std::snprintf(b, sizeof b, "A^2 (1 + 0.2/sqrt n) %.6g against the 5 %% point %.6g: the Weibull law is %s", v.a_star,
                v.point, v.rejected ? "rejected" : "not rejected");
  return b;
}
/// Adds `anderson_darling_modified` and `weibull_rejected_5pct` (null without a verdict) to j.
inline void add_weibull_verdict(nlohmann::json& j, const weibull_verdict& v) {
  j["anderson_darling_modified"] = number(v.a_star);
  j["weibull_rejected_5pct"] = v.valid ? nlohmann::json(v.rejected) : nlohmann::json(nullptr);
}

}  // namespace crush::cli
