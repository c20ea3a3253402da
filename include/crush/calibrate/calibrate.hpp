// crush/calibrate/calibrate.hpp: the inverse problem (m, sigma_0) -> (Av, SD) of the paper's
// section 5 (DESIGN.md section 7): SD/Av from the target m by a bracketing root finder on a curve
// made smooth by common random numbers, Av from the sigma_0 ratio with the scaling checked
// numerically, and a verification campaign on fresh seeds. The forward model is any callable
// (a DEM campaign: calibrate/campaign_model.hpp; a synthetic law in the tests).
#pragma once

#include <crush/core/error.hpp>
#include <crush/stats/bounds.hpp>
#include <crush/stats/goodness_of_fit.hpp>
#include <crush/stats/mle.hpp>
#include <crush/stats/weibull_fit.hpp>

#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace crush {

/// What a forward model returns for one evaluation: the strengths of `tests` tests (sigma = F/d^2,
/// Pa; zeros, tests that carried no force, are left out of the fit), and where they came from.
template <std::floating_point T>
struct forward_sample {
  std::vector<T> strengths;  ///< Pa, sigma of each test (0: the test carried no force)
  bool reused = false;      ///< read back from an earlier run (a resumed campaign), not computed now
  std::string location;     ///< e.g. the campaign directory; empty for an in-memory model
  double wall_seconds = 0;  ///< of this call
  std::size_t capped = 0;   ///< tests that ended at a displacement cap or step limit, not by breaking
};

/// A forward model: (Av, SD, master seed, tests) -> the strengths of `tests` tests whose bond
/// strengths are rectified N(Av, SD). It must use common random numbers: the same master seed
/// gives the same standard normal draws z at every (Av, SD), bond strength Av max(0, 1 + (SD/Av) z)
/// (crush's rectified_normal sampled by the inverse CDF from a campaign's seed streams does).
/// It may return a std::vector<T> or a forward_sample<T>.
template <class F, class T>
concept ForwardModel = std::floating_point<T> && requires(F& f, T mean, T sd, std::uint64_t seed, std::size_t n) {
  requires std::convertible_to<std::invoke_result_t<F&, T, T, std::uint64_t, std::size_t>, std::vector<T>> ||
               std::convertible_to<std::invoke_result_t<F&, T, T, std::uint64_t, std::size_t>, forward_sample<T>>;
};

/// The target Weibull law (the experiments' m and sigma_0).
template <std::floating_point T>
struct calibration_target {
  T m = T(0);       ///< Weibull modulus
  T sigma0 = T(0);  ///< characteristic strength (Pa)

  /// Throws invalid_argument unless m and sigma0 are finite and > 0.
  void validate() const {
    require_positive("calibration: target m", m);
    require_positive("calibration: target sigma_0", sigma0, "Pa");
  }
};

/// How the calibration searches. Tolerances of 0 are derived from the sampling error of an
/// evaluation of `tests` strengths (a quarter of the standard error, see calibration_tolerances).
struct calibration_options {
  double ratio_min = 0.1;          ///< lower end of the searched range of r = SD/Av
  double ratio_max = 3.0;          ///< upper end of the searched range of r = SD/Av
  std::size_t scan_points = 4;     ///< r values log-spaced over the range, evaluated first (>= 2: the ends)
  double initial_mean = 500e3;     ///< Av of the search of r (Pa): the paper's tentative Av
  std::size_t tests = 300;         ///< tests per evaluation
  std::uint64_t seed = 1;          ///< master seed of every search evaluation (common random numbers)
  std::optional<std::uint64_t> verify_seed;  ///< master seed of the verification (default: seed + 1)
  std::size_t verify_tests = 0;    ///< tests of the verification (0: `tests`)
  bool verify = true;              ///< run the verification campaign
  double m_tolerance = 0;          ///< |m(r)/m* - 1| accepted in the search of r (0: derived)
  double sigma0_tolerance = 0;     ///< |sigma_0(Av)/sigma_0* - 1| accepted in the scaling check (0: derived)
  double ratio_tolerance = 0;      ///< the search stops when the bracket of ln r is this narrow (0: the m tolerance)
  std::size_t max_evaluations = 25;  ///< scan + search evaluations, all passes (not Av steps, joint steps or the check)
  std::size_t max_scale_iterations = 6;  ///< evaluations of the Av iteration per pass
  std::size_t max_passes = 3;      ///< r search + Av iteration, repeated while m drifts at the new Av
  std::size_t max_joint_steps = 6; ///< Newton steps in (ln r, ln Av) together after passes that end off target (0: none)
  double confidence = 0.90;        ///< of the reported bounds (pivotal tables: 0.8, 0.9, 0.95, 0.98)

  /// Throws invalid_argument naming the first option out of its domain.
  void validate() const {
    require_positive("calibration: minimum SD/Av", ratio_min);
    require_positive("calibration: maximum SD/Av", ratio_max);
    if (!(ratio_max > ratio_min))
      throw invalid_argument(detail::cat("calibration: the SD/Av range must have max > min, got [", ratio_min, ", ",
                                         ratio_max, "]"));
    if (scan_points < 2)
      throw invalid_argument(detail::cat("calibration: scan points must be >= 2 (the ends of the range), got ",
                                         scan_points));
    require_positive("calibration: initial Av", initial_mean, "Pa");
    if (tests < 5) throw invalid_argument(detail::cat("calibration: tests per evaluation must be >= 5, got ", tests));
    if (verify && verify_tests != 0 && verify_tests < 5)
      throw invalid_argument(detail::cat("calibration: verification tests must be >= 5, got ", verify_tests));
    require_non_negative("calibration: m tolerance", m_tolerance);
    require_non_negative("calibration: sigma_0 tolerance", sigma0_tolerance);
    require_non_negative("calibration: SD/Av tolerance", ratio_tolerance);
    if (max_evaluations < scan_points + 1)
      throw invalid_argument(detail::cat("calibration: max evaluations must exceed the scan points (", scan_points,
                                         "), got ", max_evaluations));
    if (max_scale_iterations < 1) throw invalid_argument("calibration: max scale iterations must be >= 1, got 0");
    if (max_passes < 1) throw invalid_argument("calibration: max passes must be >= 1, got 0");
    bool level = false;
    for (double l : stats::supported_levels) level = level || std::abs(l - confidence) < 1e-9;
    if (!level)
      throw invalid_argument(detail::cat("calibration: confidence must be 0.8, 0.9, 0.95 or 0.98, got ", confidence));
  }
  /// The master seed of the verification: verify_seed, or seed + 1 when unset.
  std::uint64_t verification_seed() const noexcept { return verify_seed ? *verify_seed : seed + 1; }
  /// The tests of the verification: verify_tests, or `tests` when 0.
  std::size_t verification_tests() const noexcept { return verify_tests ? verify_tests : tests; }
};

/// Asymptotic standard errors of a maximum-likelihood Weibull fit of n strengths (Thoman, Bain &
/// Antle 1969): n Var(m_hat/m) -> 6/pi^2 = 0.608, n m^2 Var(ln sigma0_hat) -> 1.109.
/// The relative standard error of m_hat, sqrt(6)/pi / sqrt(n).
inline double relative_se_m(std::size_t n) { return std::sqrt(6.0) / std::numbers::pi / std::sqrt(double(n)); }
/// The relative standard error of sigma0_hat at modulus m, sqrt(1.109) / (m sqrt(n)) (same source).
inline double relative_se_sigma0(double m, std::size_t n) { return std::sqrt(1.109) / (m * std::sqrt(double(n))); }

/// The tolerances used: the options' or, where 0, a quarter of the standard error of the estimate
/// at `tests` strengths: finer than the sampling noise of the evaluation (common random numbers
/// make the curve smooth enough to resolve it), coarse enough not to chase the jumps of the curve.
/// The bracket of ln r is resolved to the m tolerance: ln m falls with ln r at a slope of order
/// 1, so a finer r changes m by less than the tolerance (and by far less than its sampling error);
/// narrower brackets only find the jumps of the curve.
struct calibration_tolerances {
  double m = 0;       ///< relative
  double sigma0 = 0;  ///< relative
  double ratio = 0;   ///< of ln r
};
/// The tolerances a calibration with options `o` uses for the target modulus `target_m`.
inline calibration_tolerances tolerances_for(const calibration_options& o, double target_m) {
  calibration_tolerances t;
  t.m = o.m_tolerance > 0 ? o.m_tolerance : 0.25 * relative_se_m(o.tests);
  t.sigma0 = o.sigma0_tolerance > 0 ? o.sigma0_tolerance : 0.25 * relative_se_sigma0(target_m, o.tests);
  t.ratio = o.ratio_tolerance > 0 ? o.ratio_tolerance : t.m;
  return t;
}

/// The phase an evaluation belongs to.
enum class calibration_phase { scan, search, scale, joint, verify };
/// "scan", "search", "scale", "joint" or "verify".
inline constexpr std::string_view name(calibration_phase p) noexcept {
  return p == calibration_phase::scan     ? "scan"
       : p == calibration_phase::search   ? "search"
       : p == calibration_phase::scale    ? "scale"
       : p == calibration_phase::joint    ? "joint"
                                          : "verify";
}

/// One run of the forward model and its Weibull fit.
template <std::floating_point T>
struct calibration_evaluation {
  std::size_t number = 0;  ///< 1, 2, ... in the order they were asked for
  calibration_phase phase = calibration_phase::scan;  ///< the step of calibrate() that asked for it
  std::size_t pass = 1;      ///< 1-based pass of the r search and Av iteration it belongs to
  /// @var mean
  /// Pa, Av: the mean of the normal law N(Av, SD) whose rectification gives the bond strengths.
  T mean = T(0), sd = T(0);  ///< Pa, SD: the standard deviation of that normal law
  T ratio = T(0);            ///< SD/Av
  std::uint64_t seed = 0;    ///< master seed given to the model
  std::size_t tests = 0;     ///< tests asked of the model
  std::size_t n_fitted = 0;  ///< strengths > 0
  std::size_t n_zero = 0;    ///< tests that carried no force
  std::size_t capped = 0;    ///< tests the model says ended at a cap, not by breaking (their sigma is a lower bound)
  stats::weibull_fit<T> fit;        ///< maximum-likelihood Weibull fit of the n_fitted strengths
  stats::weibull_bounds<T> bounds;  ///< pivotal bounds of the fit at calibration_options::confidence
  /// Anderson–Darling A^2 of the n_fitted strengths against the fit: matching m and sigma_0 does not
  /// make the sample Weibull (stats::anderson_darling_modified and weibull_anderson_darling_point test it).
  T anderson_darling = std::numeric_limits<T>::quiet_NaN();
  bool reused = false;       ///< the model read it back (a resumed campaign)
  bool cached = false;       ///< asked for before in this calibration (no model call)
  std::string location;      ///< where the model says the sample is (forward_sample::location)
  double wall_seconds = 0;   ///< s, time of the model call (0 when cached)
};

/// How a calibration ended.
enum class calibration_status {
  converged,      ///< r and Av found within the tolerances
  not_converged,  ///< the budget ran out, the curve jumps over the target, or m moved with Av out of reach: best point kept
  unreachable,    ///< no r in the range gives the target m at the first Av (or no Av the target sigma_0)
};
/// "converged", "not_converged" or "unreachable".
inline constexpr std::string_view name(calibration_status s) noexcept {
  return s == calibration_status::converged ? "converged"
       : s == calibration_status::not_converged ? "not_converged"
                                                : "unreachable";
}

/// The result of calibrate().
template <std::floating_point T>
struct calibration_result {
  calibration_status status = calibration_status::not_converged;  ///< how it ended
  std::string message;               ///< the status explained, with the numbers
  calibration_target<T> target;      ///< the target, as given
  calibration_tolerances tolerance;  ///< the tolerances used (tolerances_for)
  T mean = std::numeric_limits<T>::quiet_NaN();   ///< Av (Pa)
  T sd = std::numeric_limits<T>::quiet_NaN();     ///< SD (Pa)
  T ratio = std::numeric_limits<T>::quiet_NaN();  ///< SD/Av
  // The search seeds' fit at (Av, SD): the last evaluation of the Av iteration.
  T search_m = std::numeric_limits<T>::quiet_NaN();       ///< m of the search seeds' fit at (Av, SD)
  T search_sigma0 = std::numeric_limits<T>::quiet_NaN();  ///< sigma_0 (Pa) of that fit
  // The achievable range of m over the evaluated r (the scan and the search), on the search seeds.
  T achievable_m_low = std::numeric_limits<T>::quiet_NaN();   ///< least m over the evaluated r (last pass)
  T achievable_m_high = std::numeric_limits<T>::quiet_NaN();  ///< largest m over the evaluated r (last pass)
  /// @var ratio_min
  /// Lower end of the searched range of SD/Av (calibration_options::ratio_min).
  T ratio_min = T(0), ratio_max = T(0);  ///< upper end of the searched range of SD/Av
  bool monotone = true;  ///< m falls with r at every evaluated r
  std::vector<std::pair<T, T>> crossings;  ///< r brackets in which m(r) crosses the target (first pass)
  // The scaling check: sigma_0 proportional to Av at fixed r?
  bool scaling_holds = false;       ///< the first rescaled Av gave sigma_0* within the tolerance
  T scale_exponent = std::numeric_limits<T>::quiet_NaN();  ///< d ln sigma_0 / d ln Av measured in pass 1 (1: proportional)
  T first_scale_error = std::numeric_limits<T>::quiet_NaN();  ///< sigma_0(Av_1)/sigma_0* - 1 at pass 1's first rescaled Av
  std::size_t scale_iterations = 0; ///< evaluations of the Av iteration in pass 1 (the scaling check)
  std::size_t passes = 0;           ///< passes made (at most calibration_options::max_passes)
  std::size_t joint_steps = 0;      ///< joint Newton steps in (ln r, ln Av) made after the passes
  // The verification campaign on fresh seeds.
  /// The verification on fresh seeds; empty without calibration_options::verify or without an Av.
  std::optional<calibration_evaluation<T>> verification;
  /// @var m_in_bounds
  /// The target m lies within the verification's bounds of m.
  bool m_in_bounds = false, sigma0_in_bounds = false;  ///< target sigma_0 within the verification's
  std::vector<calibration_evaluation<T>> evaluations;  ///< every evaluation, in order (the verification last)
  std::size_t model_calls = 0;  ///< evaluations that called the model (not cached)
  double wall_seconds = 0;      ///< s, the whole calibration
};

namespace detail {

struct calibration_stop {};  // thrown through toms748 when a point meets the tolerance or the budget ends

inline double log_ratio(double a, double b) { return std::log(a / b); }

/// A local linear model of (ln m, ln sigma_0) in (x, y) = (ln r, ln Av), fitted by least squares
/// to points (x_i, y_i, ln m_i, ln sigma0_i): u = u0 + J (x - x0, y - y0) near (x0, y0).
struct joint_model {
  double j[2][2] = {{0, 0}, {0, 0}};  ///< d(ln m, ln sigma_0) / d(ln r, ln Av)
  double spread = 0;  ///< rms spread of the points along their least-spread direction (ln units)
  bool ok = false;    ///< at least 3 points spanning both directions
};

/// Fits u_k = a_k + b_k x + c_k y (k: ln m, ln sigma_0) by ordinary least squares, centred: the
/// slopes solve the 2x2 normal equations S (b, c) = (S_xu, S_yu) with S the scatter of (x, y).
/// `spread` is sqrt of S/n's smaller eigenvalue; ok when it is >= min_spread (else the slopes
/// along that direction are the sampling noise of m and sigma_0 over a too short baseline).
inline joint_model fit_joint_model(const std::vector<std::array<double, 4>>& pts, double min_spread) {
  joint_model jm;
  const double n = static_cast<double>(pts.size());
  if (pts.size() < 3) return jm;
  double mx = 0, my = 0, mu[2] = {0, 0};
  for (const auto& p : pts) {
    mx += p[0] / n;
    my += p[1] / n;
    mu[0] += p[2] / n;
    mu[1] += p[3] / n;
  }
  double sxx = 0, syy = 0, sxy = 0, sxu[2] = {0, 0}, syu[2] = {0, 0};
  for (const auto& p : pts) {
    const double dx = p[0] - mx, dy = p[1] - my;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
    for (int k = 0; k < 2; ++k) {
      sxu[k] += dx * (p[2 + k] - mu[k]);
      syu[k] += dy * (p[2 + k] - mu[k]);
    }
  }
  // Smaller eigenvalue of [[sxx, sxy], [sxy, syy]] / n, in a form that does not cancel.
  const double half_tr = (sxx + syy) / (2 * n), det_n = (sxx * syy - sxy * sxy) / (n * n);
  const double lmax = half_tr + std::hypot((sxx - syy) / (2 * n), sxy / n);
  const double lmin = lmax > 0 ? det_n / lmax : 0;
  jm.spread = std::sqrt(std::max(lmin, 0.0));
  if (!(jm.spread >= min_spread)) return jm;
  const double det = sxx * syy - sxy * sxy;
  for (int k = 0; k < 2; ++k) {
    jm.j[k][0] = (syy * sxu[k] - sxy * syu[k]) / det;
    jm.j[k][1] = (sxx * syu[k] - sxy * sxu[k]) / det;
  }
  jm.ok = std::isfinite(jm.j[0][0]) && std::isfinite(jm.j[0][1]) && std::isfinite(jm.j[1][0]) &&
          std::isfinite(jm.j[1][1]);
  return jm;
}

}  // namespace detail

/// Calibrates (Av, SD) of rectified normal bond strengths so that `model`'s strengths follow the
/// target Weibull law. `observer(evaluation)` (optional) sees every evaluation as it is made.
///  1. Search of r = SD/Av at Av = initial_mean with the master seed `seed` at every r (common
///     random numbers: m_hat(r) is a smooth, nearly monotone curve, not a noisy one): a log-spaced
///     scan of the range, then TOMS 748 (Alefeld, Potra & Shi 1995) on f(ln r) = ln m_hat(r) - ln m*
///     in the scan's bracket, stopped at the first point with |m_hat/m* - 1| <= tolerance.
///  2. Av: sigma_0 is proportional to Av at fixed r for a rate-independent law (every bond strength,
///     hence every peak force, scales with Av), so Av_1 = Av sigma_0*/sigma_0_hat. Checked: one
///     evaluation at Av_1 (same seeds); if sigma_0_hat(Av_1) misses sigma_0* by more than the
///     tolerance, secant steps on ln sigma_0(ln Av) until it does.
///  3. If m_hat at the final Av (same seeds) misses m* by more than the tolerance, the search of r
///     is repeated at that Av (at most max_passes passes), from the point just evaluated: steps
///     of ln r towards the target (0.25, doubled) until m crosses it, the full scan only if a
///     bound of the range comes first. Also after a search that ended at a jump of m(r), if m
///     moved with Av by more than the tolerance (else the new search would meet the same jump).
///     Converged: both targets met by one evaluation on the search seeds. A later pass that finds
///     no r across the target (or runs out of budget, or sees sigma_0 stop responding to Av)
///     ends not converged, keeping the evaluation closest to both targets.
///  3b. Joint steps: passes that end off target (m moves with Av, so each Av step undoes the search
///     of r) are followed by at most max_joint_steps Newton steps in (ln r, ln Av) together, from
///     the evaluation closest to both targets, with the Jacobian of (ln m, ln sigma_0) fitted by
///     least squares to the evaluations nearest it (detail::joint_model). Converged if a step
///     meets both tolerances; a step that would leave the range of r, or a local model that does
///     not span both directions or cannot tell m from sigma_0, ends them (said in the message).
///     Not after a jump of m(r) that does not move with Av: no r near it gives m*.
///  4. Verification: one campaign at (Av, SD) with a fresh master seed; its m, sigma_0 and bounds.
/// A target outside the m range of the searched r at the first Av is reported as unreachable
/// (status, message, achievable range), never clamped.
template <std::floating_point T, class Model, class Observer>
  requires ForwardModel<Model, T>
calibration_result<T> calibrate(const calibration_target<T>& target, const calibration_options& opt, Model&& model,
                                Observer&& observer) {
  target.validate();
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  calibration_result<T> res;
  res.target = target;
  res.tolerance = tolerances_for(opt, static_cast<double>(target.m));
  res.ratio_min = static_cast<T>(opt.ratio_min);
  res.ratio_max = static_cast<T>(opt.ratio_max);
  const double tol_m = res.tolerance.m, tol_s = res.tolerance.sigma0;
  const double m_star = static_cast<double>(target.m), s_star = static_cast<double>(target.sigma0);

  std::map<std::tuple<T, T, std::uint64_t, std::size_t>, calibration_evaluation<T>> cache;
  std::size_t counted = 0;  // evaluations against the budget: scan and search (the Av iteration has max_scale_iterations)

  // One evaluation: the model's strengths and their fit (cached by (Av, SD, seed, tests)).
  auto evaluate = [&](T mean, T sd, std::uint64_t seed, std::size_t tests, calibration_phase phase,
                      std::size_t pass) -> calibration_evaluation<T> {
    const auto key = std::make_tuple(mean, sd, seed, tests);
    calibration_evaluation<T> e;
    if (auto it = cache.find(key); it != cache.end()) {
      e = it->second;
      e.cached = true;
      e.wall_seconds = 0;
    } else {
      const auto c0 = std::chrono::steady_clock::now();
      forward_sample<T> s;
      if constexpr (std::convertible_to<std::invoke_result_t<Model&, T, T, std::uint64_t, std::size_t>,
                                        forward_sample<T>>)
        s = model(mean, sd, seed, tests);
      else
        s.strengths = model(mean, sd, seed, tests);
      ++res.model_calls;
      e.mean = mean;
      e.sd = sd;
      e.ratio = sd / mean;
      e.seed = seed;
      e.tests = tests;
      std::vector<T> x;
      for (T v : s.strengths) {
        if (!std::isfinite(v) || v < T(0))
          throw numerical_error(detail::cat("calibration: the model returned the strength ", v, " at Av ", mean,
                                            " Pa, SD ", sd, " Pa"));
        if (v > T(0)) x.push_back(v);
        else ++e.n_zero;
      }
      e.n_fitted = x.size();
      try {
        e.fit = stats::fit_weibull_mle(std::span<const T>(x));
        e.bounds = stats::confidence_bounds(e.fit, static_cast<T>(opt.confidence));
        e.anderson_darling = stats::anderson_darling(std::span<const T>(x), e.fit);
      } catch (const invalid_argument& err) {
        throw numerical_error(detail::cat("calibration: no Weibull fit of the ", x.size(), " strengths at Av ", mean,
                                          " Pa, SD ", sd, " Pa (seed ", seed, "): ", err.what()));
      }
      e.reused = s.reused;
      e.capped = s.capped;
      e.location = s.location;
      e.wall_seconds = s.wall_seconds > 0 ? s.wall_seconds
                                          : std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
      cache.emplace(key, e);
    }
    e.phase = phase;
    e.pass = pass;
    e.number = res.evaluations.size() + 1;
    res.evaluations.push_back(e);
    if constexpr (std::is_invocable_v<Observer&, const calibration_evaluation<T>&>) observer(res.evaluations.back());
    return e;
  };
  auto m_error = [&](const calibration_evaluation<T>& e) {
    return detail::log_ratio(static_cast<double>(e.fit.m), m_star);
  };
  auto finish = [&] {
    res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };

  T mean = static_cast<T>(opt.initial_mean);
  T ratio = std::numeric_limits<T>::quiet_NaN();
  bool searched_ok = false;
  bool budget_out = false;
  bool jump_stop = false;  // a jump of m(r) that m's drift with Av does not move: no joint steps
  std::string search_note;
  std::optional<calibration_evaluation<T>> last_scale;  // the last Av evaluation of the previous pass
  // Not converged after a later pass (whichever way it ended): the evaluation on the search seeds
  // closest to both targets (the larger of its two misses, each in units of its tolerance) becomes
  // the result, not necessarily the last pass's point.
  auto miss = [&](const calibration_evaluation<T>& e) {
    return std::max(std::abs(m_error(e)) / tol_m, std::abs(static_cast<double>(e.fit.sigma0) / s_star - 1) / tol_s);
  };
  auto closest = [&] {
    const calibration_evaluation<T>* best = nullptr;
    for (const auto& e : res.evaluations)
      if (e.phase != calibration_phase::verify && (!best || miss(e) < miss(*best))) best = &e;
    return best;
  };
  // Evaluation e on the search seeds becomes the result's (Av, SD) and search fit.
  auto take = [&](const calibration_evaluation<T>& e) {
    res.mean = e.mean;
    res.sd = e.sd;
    res.ratio = e.ratio;
    res.search_m = e.fit.m;
    res.search_sigma0 = e.fit.sigma0;
  };
  auto keep_best = [&] {
    const calibration_evaluation<T>* best = closest();
    take(*best);
    return detail::cat("the evaluation closest to both targets is kept (number ", best->number, ", pass ", best->pass,
                       ": SD/Av ", static_cast<double>(best->ratio), ", Av ", static_cast<double>(best->mean),
                       " Pa, m ", static_cast<double>(best->fit.m), ", sigma_0 ", static_cast<double>(best->fit.sigma0),
                       " Pa)");
  };
  for (std::size_t pass = 1; pass <= opt.max_passes; ++pass) {
    res.passes = pass;
    // ---- 1. the scan ----
    std::vector<std::pair<double, calibration_evaluation<T>>> pts;  // (ln r, evaluation), ascending r
    const double la = std::log(opt.ratio_min), lb = std::log(opt.ratio_max);
    auto has_crossing = [&] {
      for (std::size_t i = 0; i + 1 < pts.size(); ++i)
        if ((m_error(pts[i].second) >= 0) != (m_error(pts[i + 1].second) >= 0)) return true;
      return false;
    };
    // Evaluates r = e^lr (the range's ends exactly as given) unless it is a point already.
    auto add_point = [&](double lr) {
      const T r = lr >= lb ? static_cast<T>(opt.ratio_max)
                : lr <= la ? static_cast<T>(opt.ratio_min)
                           : static_cast<T>(std::exp(lr));
      const double key = std::log(static_cast<double>(r));
      // (a ratio recomputed as SD/Av can differ from the range's end in its last bit)
      if (std::any_of(pts.begin(), pts.end(), [&](const auto& p) { return std::abs(p.first - key) <= 1e-9; }))
        return false;
      if (last_scale && counted >= opt.max_evaluations) {  // pass 1's scan is always made (options checked)
        budget_out = true;
        return false;
      }
      pts.emplace_back(key, evaluate(mean, mean * r, opt.seed, opt.tests, calibration_phase::scan, pass));
      ++counted;
      std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      return true;
    };
    if (last_scale) {
      // A later pass: the Av iteration's last evaluation is already a point of m(r) at this Av.
      // Step from it towards the target (m falls as r grows), doubling the step until m crosses
      // the target; the full scan only if that meets a bound of the range first.
      const double x0 = std::log(static_cast<double>(last_scale->ratio));
      pts.emplace_back(x0, *last_scale);
      const double dir = m_error(*last_scale) > 0 ? 1 : -1;
      for (double w = 0.25; !has_crossing(); w *= 2) {
        const double lr = std::clamp(x0 + dir * w, la, lb);
        if (!add_point(lr) || lr == la || lr == lb) break;
      }
    }
    if (!has_crossing())  // the scan of the range (in a later pass, beside the points it has)
      for (std::size_t i = 0; i < opt.scan_points; ++i)
        add_point(i + 1 == opt.scan_points ? lb : la + (lb - la) * double(i) / double(opt.scan_points - 1));
    auto achievable = [&] {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      if (last_scale) lo = hi = static_cast<double>(last_scale->fit.m);  // a point of this pass's curve
      for (const auto& e : res.evaluations)
        if (e.phase == calibration_phase::scan || e.phase == calibration_phase::search)
          if (e.pass == pass) {
            lo = std::min(lo, static_cast<double>(e.fit.m));
            hi = std::max(hi, static_cast<double>(e.fit.m));
          }
      res.achievable_m_low = static_cast<T>(lo);
      res.achievable_m_high = static_cast<T>(hi);
    };
    std::vector<std::pair<double, double>> brackets;  // in ln r
    bool monotone = true;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const double fa = m_error(pts[i].second), fb = m_error(pts[i + 1].second);
      if (!(pts[i + 1].second.fit.m < pts[i].second.fit.m)) monotone = false;
      if ((fa >= 0) != (fb >= 0)) brackets.emplace_back(pts[i].first, pts[i + 1].first);
    }
    if (pass == 1) {
      res.monotone = monotone;
      for (const auto& [a, b] : brackets)
        res.crossings.emplace_back(static_cast<T>(std::exp(a)), static_cast<T>(std::exp(b)));
    }
    achievable();
    if (brackets.empty() && last_scale) {
      // m moved with Av away from the target: none of the points evaluated at this Av lies on
      // the other side of it (or the budget ran out first). Not "unreachable": an earlier pass
      // reached it at another Av.
      res.message = detail::cat(res.message, "; in pass ", pass, " at Av ", static_cast<double>(mean), " Pa the ",
                                pts.size(), " points of SD/Av in [", std::exp(pts.front().first), ", ",
                                std::exp(pts.back().first), "] give m in [",
                                static_cast<double>(res.achievable_m_low), ", ",
                                static_cast<double>(res.achievable_m_high), "], none across the target",
                                budget_out ? detail::cat(" (the evaluation budget of ", opt.max_evaluations, " ran out)")
                                           : std::string());
      res.status = calibration_status::not_converged;
      break;
    }
    if (brackets.empty()) {
      res.status = calibration_status::unreachable;
      res.message = detail::cat("target m = ", m_star, " is unreachable: SD/Av in [", opt.ratio_min, ", ",
                                opt.ratio_max, "] gives m in [", static_cast<double>(res.achievable_m_low), ", ",
                                static_cast<double>(res.achievable_m_high), "] (at Av ", static_cast<double>(mean),
                                " Pa, ", opt.tests, " tests, seed ", opt.seed, ")",
                                monotone ? "" : "; m(SD/Av) is not monotone over the scan");
      return finish();
    }
    // The scan point nearest the target already within the tolerance?
    const calibration_evaluation<T>* best = nullptr;
    for (const auto& p : pts)
      if (!best || std::abs(m_error(p.second)) < std::abs(m_error(*best))) best = &p.second;
    calibration_evaluation<T> chosen = *best;
    if (std::abs(m_error(chosen)) > tol_m) {
      // ---- the search: TOMS 748 in the first bracket (smallest r) ----
      const auto [a0, b0] = brackets.front();
      double fa0 = 0, fb0 = 0;
      for (const auto& p : pts) {
        if (p.first == a0) fa0 = m_error(p.second);
        if (p.first == b0) fb0 = m_error(p.second);
      }
      std::vector<calibration_evaluation<T>> found;
      auto f = [&](double lr) {
        if (counted >= opt.max_evaluations) {
          budget_out = true;
          throw detail::calibration_stop{};
        }
        const T r = static_cast<T>(std::exp(lr));
        const calibration_evaluation<T> e = evaluate(mean, mean * r, opt.seed, opt.tests, calibration_phase::search, pass);
        ++counted;
        found.push_back(e);
        const double v = m_error(e);
        if (std::abs(v) <= tol_m) throw detail::calibration_stop{};
        return v;
      };
      auto tol = [&](double a, double b) { return std::abs(b - a) <= res.tolerance.ratio; };
      std::uintmax_t iters = opt.max_evaluations;
      double lo = a0, hi = b0;
      try {
        const auto br = boost::math::tools::toms748_solve(f, a0, b0, fa0, fb0, tol, iters);
        lo = br.first;
        hi = br.second;
      } catch (const detail::calibration_stop&) {
      }
      for (const auto& e : found)
        if (std::abs(m_error(e)) < std::abs(m_error(chosen))) chosen = e;
      if (std::abs(m_error(chosen)) > tol_m && !budget_out) {
        // A jump: the better of the two ends of the final bracket (not a distant point as close in m).
        const calibration_evaluation<T>* ends[2] = {nullptr, nullptr};
        auto consider = [&](const calibration_evaluation<T>& e) {
          const double x = std::log(static_cast<double>(e.ratio));
          for (int k = 0; k < 2; ++k)
            if (std::abs(x - (k == 0 ? lo : hi)) <= 1e-5) ends[k] = &e;  // float ratios: ~1e-7
        };
        for (const auto& p : pts) consider(p.second);
        for (const auto& e : found) consider(e);
        if (ends[0] && ends[1]) chosen = std::abs(m_error(*ends[0])) <= std::abs(m_error(*ends[1])) ? *ends[0] : *ends[1];
        else if (ends[0] || ends[1]) chosen = ends[0] ? *ends[0] : *ends[1];
      }
      achievable();
      if (std::abs(m_error(chosen)) > tol_m) {
        search_note = budget_out ? detail::cat("the evaluation budget (", opt.max_evaluations,
                                               ") ran out before m was within the tolerance")
                                 : detail::cat("m(SD/Av) jumps over the target between SD/Av = ", std::exp(lo), " and ",
                                               std::exp(hi), " (no r there gives m within the tolerance)");
      }
    }
    ratio = chosen.ratio;
    searched_ok = std::abs(m_error(chosen)) <= tol_m;

    // ---- 2. Av from the sigma_0 ratio, checked ----
    std::vector<std::pair<double, double>> av_pts;  // (ln Av, ln sigma_0)
    av_pts.emplace_back(std::log(static_cast<double>(mean)), std::log(static_cast<double>(chosen.fit.sigma0)));
    T av = static_cast<T>(static_cast<double>(mean) * s_star / static_cast<double>(chosen.fit.sigma0));
    calibration_evaluation<T> at = chosen;
    bool scale_ok = false, saturated = false;
    double slope = 1;
    constexpr double min_scale_slope = 0.1, max_scale_step = 10;
    for (std::size_t k = 0; k < opt.max_scale_iterations; ++k) {
      at = evaluate(av, av * ratio, opt.seed, opt.tests, calibration_phase::scale, pass);
      if (pass == 1) ++res.scale_iterations;
      av_pts.emplace_back(std::log(static_cast<double>(av)), std::log(static_cast<double>(at.fit.sigma0)));
      const auto& p1 = av_pts[av_pts.size() - 2];
      const auto& p2 = av_pts.back();
      if (p2.first != p1.first) slope = (p2.second - p1.second) / (p2.first - p1.first);
      const double err = static_cast<double>(at.fit.sigma0) / s_star - 1;
      // The scaling check is pass 1's, where Av moves the most (a later pass's steps are short,
      // and their slope is mostly the sampling noise of two nearby evaluations).
      if (pass == 1) {
        if (k == 0) {
          res.first_scale_error = static_cast<T>(err);
          res.scaling_holds = std::abs(err) <= tol_s;
        }
        res.scale_exponent = static_cast<T>(slope);
      }
      if (std::abs(err) <= tol_s) {
        scale_ok = true;
        break;
      }
      // Secant on ln sigma_0(ln Av). A slope below min_scale_slope means sigma_0 hardly responds
      // to Av (e.g. tests that stop at the displacement cap before they break): the target
      // sigma_0 cannot be reached by Av at this r, and is reported so instead of being chased.
      if (!(std::isfinite(slope) && slope >= min_scale_slope)) {
        saturated = true;
        break;
      }
      // One step changes Av by at most a factor max_scale_step (the secant is a local model).
      const double step = std::clamp((std::log(s_star) - p2.second) / slope, -std::log(max_scale_step),
                                     std::log(max_scale_step));
      av = static_cast<T>(std::exp(p2.first + step));
    }
    mean = at.mean;  // the last evaluated Av (not a step the iteration had no budget left to try)
    res.mean = at.mean;
    res.ratio = ratio;
    res.sd = at.sd;
    res.search_m = at.fit.m;
    res.search_sigma0 = at.fit.sigma0;
    const bool m_holds = std::abs(m_error(at)) <= tol_m;
    if (saturated && pass > 1) {
      // A later pass's Av steps are short: a flat secant there is as likely the sampling noise of
      // two nearby evaluations as a sigma_0 that no longer grows; an earlier pass reached sigma_0*.
      res.message = detail::cat(res.message, "; in pass ", pass, " the secant of ln sigma_0 on ln Av was ", slope,
                                " (below ", min_scale_slope, ")");
      res.status = calibration_status::not_converged;
      break;
    }
    if (saturated) {
      const auto& first = av_pts.front();
      const auto& last = av_pts.back();
      std::size_t capped = 0, tests = 0;
      for (const auto& e : res.evaluations)
        if (e.phase == calibration_phase::scale && e.pass == pass) {
          capped += e.capped;
          tests += e.tests;
        }
      res.status = calibration_status::unreachable;
      res.message = detail::cat(
          "target sigma_0 = ", s_star, " Pa is unreachable: at SD/Av = ", static_cast<double>(ratio),
          " sigma_0 does not grow with Av (", std::exp(first.second), " Pa at Av ", std::exp(first.first), " Pa, ",
          std::exp(last.second), " Pa at Av ", std::exp(last.first), " Pa: d ln sigma_0 / d ln Av = ", slope, ")",
          capped > 0 ? detail::cat("; ", capped, " of the ", tests,
                                   " tests at the larger Av ended at the displacement cap or step limit")
                     : std::string());
      res.mean = res.sd = std::numeric_limits<T>::quiet_NaN();
      return finish();
    }
    if (!scale_ok) {
      res.status = calibration_status::not_converged;
      res.message = detail::cat("sigma_0 did not reach ", s_star, " Pa within the tolerance ", tol_s, " in ",
                                opt.max_scale_iterations, " evaluations of Av (last: ",
                                static_cast<double>(at.fit.sigma0), " Pa at Av ", static_cast<double>(at.mean), " Pa)");
      break;
    }
    if (m_holds) {
      // Both targets met at one (Av, SD) on the search seeds, whether or not the search of r at
      // the previous Av had ended at a jump.
      res.status = calibration_status::converged;
      res.message = detail::cat("converged in ", pass, pass == 1 ? " pass" : " passes");
      break;
    }
    res.status = calibration_status::not_converged;
    if (!searched_ok) {
      // How far m moved between the search's Av and the final one (same r, same seeds).
      const double drift = std::abs(detail::log_ratio(static_cast<double>(at.fit.m), static_cast<double>(chosen.fit.m)));
      res.message = search_note;
      // If m did not move with Av, a search at the new Av meets the same jump: stop here.
      // If it did (the law is not homogeneous in Av), the curve at the new Av is another one.
      if (drift <= tol_m) {
        jump_stop = true;
        break;
      }
      res.message += detail::cat("; at the final Av m is ", static_cast<double>(at.fit.m), " (", static_cast<double>(chosen.fit.m),
                                 " at the searched Av), after ", pass, pass == 1 ? " pass" : " passes");
    } else {
      res.message = detail::cat("m at the final Av is ", static_cast<double>(at.fit.m), ", not within ", tol_m,
                                " of the target, after ", pass, pass == 1 ? " pass" : " passes");
    }
    if (counted >= opt.max_evaluations) break;
    last_scale = at;
  }

  // ---- 3b. joint Newton steps in (ln r, ln Av) ----
  if (res.status == calibration_status::not_converged && !jump_stop && opt.max_joint_steps > 0) {
    // The local model: the joint_points evaluations on the search seeds nearest the closest one
    // in (ln r, ln Av) (2 slopes and an intercept per output need >= 3; 6 leave 3 for the noise),
    // and more, nearest first, until they span both directions.
    // Its least-spread direction must span >= min_joint_spread = 1 % in ln units. Trust region,
    // in units u = max(|d ln r| / joint_margin_r, |d ln Av| / joint_margin_av): a step goes at
    // most grow u beyond the box of those points (on the paper's particle the passes' Av steps
    // were 3-8 %, and m(r) is near linear in ln r over a quarter), and at most `limit` u in all;
    // after a step that came closer to the targets, grow and limit double if it was shortened;
    // after one that did not, grow halves and limit becomes half that step's length (inside the
    // box only this shortens the next step). Below min_joint_step u the steps stop.
    constexpr std::size_t joint_points = 6;
    constexpr double min_joint_spread = 0.01, joint_margin_r = 0.25, joint_margin_av = 0.2;
    constexpr double min_joint_step = 1e-3;  // u: 0.025 % in r, 0.02 % in Av
    double grow = 1, limit = std::numeric_limits<double>::infinity();
    auto length = [&](double dx, double dy) { return std::max(std::abs(dx) / joint_margin_r, std::abs(dy) / joint_margin_av); };
    const double la = std::log(opt.ratio_min), lb = std::log(opt.ratio_max);
    std::string note;
    bool met = false;
    auto accept = [&](const calibration_evaluation<T>& e) {
      res.status = calibration_status::converged;
      take(e);
    };
    for (std::size_t k = 0; k < opt.max_joint_steps && !met; ++k) {
      const calibration_evaluation<T> b = *closest();
      if (miss(b) <= 1) {  // an evaluation of the passes met both targets already (not the last one)
        accept(b);
        met = true;
        res.message = detail::cat("converged: evaluation ", b.number, " met both targets (before: ", res.message, ")");
        break;
      }
      const double x0 = std::log(static_cast<double>(b.ratio)), y0 = std::log(static_cast<double>(b.mean));
      std::vector<std::pair<double, std::array<double, 4>>> near;  // (distance, point)
      for (const auto& e : res.evaluations) {
        if (e.phase == calibration_phase::verify || e.seed != opt.seed || e.tests != opt.tests) continue;
        const double x = std::log(static_cast<double>(e.ratio)), y = std::log(static_cast<double>(e.mean));
        if (std::any_of(near.begin(), near.end(), [&](const auto& q) {
              return std::abs(q.second[0] - x) <= 1e-9 && std::abs(q.second[1] - y) <= 1e-9;
            }))
          continue;  // the same point asked for twice (cached)
        near.push_back({std::hypot(x - x0, y - y0),
                        {x, y, std::log(static_cast<double>(e.fit.m)), std::log(static_cast<double>(e.fit.sigma0))}});
      }
      std::sort(near.begin(), near.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
      // The nearest joint_points, and further ones (nearest first) while they do not span both
      // directions (an Av iteration's series lies on one line of constant r).
      std::vector<std::array<double, 4>> pts;
      detail::joint_model jm;
      for (const auto& q : near) {
        pts.push_back(q.second);
        if (pts.size() < joint_points && pts.size() < near.size()) continue;
        if ((jm = detail::fit_joint_model(pts, min_joint_spread)).ok) break;
      }
      if (!jm.ok) {
        note = detail::cat("the ", pts.size(), " evaluations on the search seeds span ", jm.spread,
                           " in their least-spread direction of (ln SD/Av, ln Av), below ", min_joint_spread);
        break;
      }
      // Newton: J (dx, dy) = (ln m* - ln m_b, ln s* - ln s_b).
      const double fm = std::log(m_star) - std::log(static_cast<double>(b.fit.m));
      const double fs = std::log(s_star) - std::log(static_cast<double>(b.fit.sigma0));
      const double det = jm.j[0][0] * jm.j[1][1] - jm.j[0][1] * jm.j[1][0];
      const double scale = std::hypot(jm.j[0][0], jm.j[0][1]) * std::hypot(jm.j[1][0], jm.j[1][1]);
      if (!(std::abs(det) > 1e-3 * scale)) {
        note = detail::cat("the local model cannot tell m from sigma_0 (d(ln m, ln sigma_0)/d(ln SD/Av, ln Av) = [[",
                           jm.j[0][0], ", ", jm.j[0][1], "], [", jm.j[1][0], ", ", jm.j[1][1], "]])");
        break;
      }
      const double nx = (jm.j[1][1] * fm - jm.j[0][1] * fs) / det, ny = (jm.j[0][0] * fs - jm.j[1][0] * fm) / det;
      // Trust region: the box of the model's points, widened by the margins (interpolation is
      // trusted, extrapolation only so far); the step is shortened to it, its direction kept.
      double box[2][2] = {{x0, x0}, {y0, y0}};
      for (const auto& q : pts)
        for (int c = 0; c < 2; ++c) {
          box[c][0] = std::min(box[c][0], q[c]);
          box[c][1] = std::max(box[c][1], q[c]);
        }
      auto room = [](double from, double d, const double (&lim)[2], double margin) {
        const double to = d > 0 ? lim[1] + margin : lim[0] - margin;
        return d == 0 ? 1.0 : std::min(1.0, (to - from) / d);
      };
      const double full = length(nx, ny);
      const double shrink = std::min({room(x0, nx, box[0], grow * joint_margin_r),
                                      room(y0, ny, box[1], grow * joint_margin_av), full > 0 ? limit / full : 1.0});
      if (!(shrink * full >= min_joint_step)) {
        note = detail::cat("the trust region shrank to a step of ", shrink * full, " (units of ", joint_margin_r,
                           " in ln SD/Av, ", joint_margin_av, " in ln Av) without a step that came closer");
        break;
      }
      const double x1 = x0 + shrink * nx, y1 = y0 + shrink * ny;
      if (x1 < la - 1e-12 || x1 > lb + 1e-12) {
        note = detail::cat("the Newton step asks SD/Av = ", std::exp(x0 + nx), " at Av ", std::exp(y0 + ny),
                           " Pa, outside the range [", opt.ratio_min, ", ", opt.ratio_max, "]");
        break;
      }
      if (std::any_of(pts.begin(), pts.end(),
                      [&](const auto& q) { return std::abs(q[0] - x1) <= 1e-9 && std::abs(q[1] - y1) <= 1e-9; })) {
        note = "the joint step returned to an evaluated point";
        break;
      }
      const T av = static_cast<T>(std::exp(y1));
      const T r = x1 >= lb ? static_cast<T>(opt.ratio_max) : x1 <= la ? static_cast<T>(opt.ratio_min)
                                                                      : static_cast<T>(std::exp(x1));
      const calibration_evaluation<T> e = evaluate(av, av * r, opt.seed, opt.tests, calibration_phase::joint, res.passes);
      ++res.joint_steps;
      if (miss(e) < miss(b)) {
        if (shrink < 1) grow *= 2, limit *= 2;
      } else {
        grow /= 2;
        limit = 0.5 * shrink * full;
      }
      met = std::abs(m_error(e)) <= tol_m && std::abs(static_cast<double>(e.fit.sigma0) / s_star - 1) <= tol_s;
      if (met) {
        accept(e);
        res.message = detail::cat("converged after ", res.passes, res.passes == 1 ? " pass" : " passes", " and ",
                                  res.joint_steps, res.joint_steps == 1 ? " joint step" : " joint steps",
                                  " in (SD/Av, Av) (before them: ", res.message, ")");
      }
    }
    if (!met && res.joint_steps == 0 && !note.empty())
      res.message += "; no joint step in (SD/Av, Av): " + note;
    else if (!met && res.joint_steps > 0)
      res.message += detail::cat("; ", res.joint_steps, res.joint_steps == 1 ? " joint step" : " joint steps",
                                 " in (SD/Av, Av)", note.empty() ? std::string(" did not meet both targets")
                                                                 : ", then " + note);
  }

  if (res.status == calibration_status::not_converged && (res.passes > 1 || res.joint_steps > 0))
    res.message += "; " + keep_best();

  // ---- 4. verification on fresh seeds ----
  if (opt.verify && std::isfinite(static_cast<double>(res.mean))) {
    const calibration_evaluation<T> v = evaluate(res.mean, res.sd, opt.verification_seed(), opt.verification_tests(),
                                                 calibration_phase::verify, res.passes);
    res.verification = v;
    res.m_in_bounds = v.bounds.m_low <= target.m && target.m <= v.bounds.m_high;
    res.sigma0_in_bounds = v.bounds.sigma0_low <= target.sigma0 && target.sigma0 <= v.bounds.sigma0_high;
  }
  return finish();
}

/// calibrate() without an observer.
template <std::floating_point T, class Model>
  requires ForwardModel<Model, T>
calibration_result<T> calibrate(const calibration_target<T>& target, const calibration_options& opt, Model&& model) {
  return calibrate(target, opt, std::forward<Model>(model), [](const calibration_evaluation<T>&) {});
}

}  // namespace crush
