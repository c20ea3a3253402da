// crush/campaign/progress.hpp: what a campaign tells its observers as tests finish, and the
// progress line (tests done, rate, ETA, running Weibull m and sigma_0) for a terminal or a log.
#pragma once

#include <crush/campaign/result_store.hpp>
#include <crush/fixture/observers.hpp>
#include <crush/stats/mle.hpp>

#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <limits>
#include <ostream>
#include <span>
#include <string>
#include <tuple>
#include <vector>

namespace crush {

/// Where a campaign stands.
struct campaign_progress {
  std::size_t total = 0;     ///< tests of the campaign (indices 0 .. total-1)
  std::size_t done = 0;      ///< of them, finished (resumed ones included)
  std::size_t resumed = 0;   ///< finished before this run (read back from results.csv)
  std::size_t new_done = 0;  ///< finished in this run
  std::size_t pending = 0;   ///< to run in this run when it started
  double elapsed = 0;        ///< s since this run started
  unsigned threads = 1;      ///< worker threads (per rank)
  unsigned ranks = 1;        ///< MPI ranks

  /// Tests per second in this run (0 before the first).
  double rate() const noexcept { return elapsed > 0 && new_done > 0 ? static_cast<double>(new_done) / elapsed : 0.0; }
  /// Seconds until the tests of this run are done, from the rate so far (NaN before the first).
  double eta() const noexcept {
    const double r = rate();
    const std::size_t left = pending > new_done ? pending - new_done : 0;
    return r > 0 ? static_cast<double>(left) / r : std::numeric_limits<double>::quiet_NaN();
  }
};

namespace detail {

template <class O, class T>
void campaign_call_start(O& o, const campaign_progress& p, std::span<const campaign_row<T>> done) {
  if constexpr (requires { o.on_start(p, done); }) o.on_start(p, done);
  else if constexpr (requires { o.on_start(p); }) o.on_start(p);
}
template <class O, class T>
control campaign_call_result(O& o, const campaign_row<T>& r, const campaign_progress& p) {
  if constexpr (requires { { o.on_result(r, p) } -> std::same_as<control>; })
    return o.on_result(r, p);
  else if constexpr (requires { o.on_result(r, p); }) {
    o.on_result(r, p);
    return control::proceed;
  } else if constexpr (requires { { o.on_result(r) } -> std::same_as<control>; })
    return o.on_result(r);
  else if constexpr (requires { o.on_result(r); }) {
    o.on_result(r);
    return control::proceed;
  } else
    return control::proceed;
}
template <class O>
void campaign_call_poll(O& o, const campaign_progress& p) {
  if constexpr (requires { o.on_poll(p); }) o.on_poll(p);
}
template <class O, class R>
void campaign_call_end(O& o, const R& result) {
  if constexpr (requires { o.on_end(result); }) o.on_end(result);
}

}  // namespace detail

/// An observer of a campaign that observes nothing.
struct null_campaign_observer {};

/// Several campaign observers as one, held by reference. Every observer sees every event; the
/// campaign starts no further test if any on_result returns control::stop.
template <class... Os>
struct campaign_observer_list {
  std::tuple<Os&...> list;  ///< the observers, in call order

  /// Calls on_start(p, done), or else on_start(p), of every observer that has one.
  template <class T>
  void on_start(const campaign_progress& p, std::span<const campaign_row<T>> done) {
    std::apply([&](auto&... o) { (detail::campaign_call_start(o, p, done), ...); }, list);
  }
  /// Calls every observer's on_result (all of them, even after one asked to stop); control::stop
  /// if any returned it.
  template <class T>
  control on_result(const campaign_row<T>& r, const campaign_progress& p) {
    bool stop = false;
    std::apply([&](auto&... o) { ((stop = (detail::campaign_call_result(o, r, p) == control::stop) || stop), ...); },
               list);
    return stop ? control::stop : control::proceed;
  }
  /// Calls on_poll(p) of every observer that has it.
  void on_poll(const campaign_progress& p) {
    std::apply([&](auto&... o) { (detail::campaign_call_poll(o, p), ...); }, list);
  }
  /// Calls on_end(result) of every observer that has it.
  template <class R>
  void on_end(const R& result) {
    std::apply([&](auto&... o) { (detail::campaign_call_end(o, result), ...); }, list);
  }
};

/// Bundles campaign observers by reference: run_campaign(..., campaign_observers(progress, mine)).
template <class... Os>
campaign_observer_list<Os...> campaign_observers(Os&... os) {
  return campaign_observer_list<Os...>{std::tuple<Os&...>(os...)};
}

/// "45s", "2m29s", "1h02m", "3d04h"; "--" when unknown.
inline std::string format_duration(double s) {
  if (!(s >= 0) || !std::isfinite(s)) return "--";
  char buf[32];
  const auto t = static_cast<unsigned long long>(s + 0.5);
  if (t < 60) std::snprintf(buf, sizeof buf, "%llus", t);
  else if (t < 3600) std::snprintf(buf, sizeof buf, "%llum%02llus", t / 60, t % 60);
  else if (t < 86400) std::snprintf(buf, sizeof buf, "%lluh%02llum", t / 3600, (t % 3600) / 60);
  else std::snprintf(buf, sizeof buf, "%llud%02lluh", t / 86400, (t % 86400) / 3600);
  return buf;
}

/// The progress line of a campaign on `os` (stderr, usually). On a terminal one line is
/// rewritten in place (carriage return) at most every `interval` seconds; otherwise a plain line
/// is written every `interval` seconds while results arrive, and at the start and the end:
///   campaign 123/600 (20.5 %)  3.21 tests/s  ETA 2m29s  m 2.31  sigma_0 1.23e+05 Pa
/// The running m and sigma_0 are the maximum-likelihood fit of the strengths done so far.
template <std::floating_point T>
class progress_line {
 public:
  /// Writes to `os` (which must outlive it), rewriting one line in place if `terminal`; `interval`
  /// in s, negative for the default: 0.25 s on a terminal, 30 s otherwise.
  progress_line(std::ostream& os, bool terminal, double interval = -1)
      : os_(os), terminal_(terminal), interval_(interval >= 0 ? interval : (terminal ? 0.25 : 30.0)) {}

  /// Takes the strengths of the resumed rows `done` and writes the opening line.
  void on_start(const campaign_progress& p, std::span<const campaign_row<T>> done) {
    for (const auto& r : done)
      if (r.index < p.total && r.sigma > T(0)) sigma_.push_back(r.sigma);
    char buf[160];
    std::snprintf(buf, sizeof buf, "campaign: %zu tests, %zu done before, %zu to run on %u thread%s%s", p.total,
                  p.resumed, p.pending, p.threads, p.threads == 1 ? "" : "s",
                  p.ranks > 1 ? (" x " + std::to_string(p.ranks) + " ranks").c_str() : "");
    os_ << buf << '\n' << std::flush;
    last_ = clock::now();
  }
  /// Adds the strength of `r` to the running fit; prints the line if `interval` has passed.
  void on_result(const campaign_row<T>& r, const campaign_progress& p) {
    if (r.index < p.total && r.sigma > T(0)) sigma_.push_back(r.sigma);
    maybe_print(p);
  }
  /// On a terminal, refreshes the line if `interval` has passed (time and ETA move on).
  void on_poll(const campaign_progress& p) {
    if (terminal_) maybe_print(p);  // the elapsed time and ETA move on between results
  }
  /// Prints the final line (with a newline), unless no result came or a log already shows it.
  template <class R>
  void on_end(const R&) {
    if (last_progress_ && (terminal_ || printed_done_ != last_progress_->new_done)) print(*last_progress_, true);
  }

  /// The text of the line for `p`.
  std::string text(const campaign_progress& p) {
    refit();
    char buf[256];
    const double pct = p.total > 0 ? 100.0 * static_cast<double>(p.done) / static_cast<double>(p.total) : 100.0;
    int n = std::snprintf(buf, sizeof buf, "campaign %zu/%zu (%.1f %%)  %.3g tests/s  ETA %s", p.done, p.total, pct,
                          p.rate(), format_duration(p.eta()).c_str());
    if (std::isfinite(m_) && n > 0 && static_cast<std::size_t>(n) < sizeof buf)
      std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "  m %.3g  sigma_0 %.3g Pa", m_, s0_);
    return buf;
  }

 private:
  using clock = std::chrono::steady_clock;

  void maybe_print(const campaign_progress& p) {
    last_progress_ = p;
    const double since = std::chrono::duration<double>(clock::now() - last_).count();
    if (since >= interval_) print(p, false);
  }
  void print(const campaign_progress& p, bool final_line) {
    last_ = clock::now();
    if (terminal_) {
      os_ << '\r' << text(p) << "\x1b[K";
      if (final_line) os_ << '\n';
    } else if (final_line || p.new_done != printed_done_) {
      os_ << text(p) << '\n';
    }
    printed_done_ = p.new_done;
    os_ << std::flush;
  }
  void refit() {
    if (fitted_n_ == sigma_.size()) return;
    fitted_n_ = sigma_.size();
    m_ = s0_ = std::numeric_limits<double>::quiet_NaN();
    if (sigma_.size() < 2) return;
    try {
      const auto f = stats::fit_weibull_mle(std::span<const T>(sigma_));
      m_ = static_cast<double>(f.m);
      s0_ = static_cast<double>(f.sigma0);
    } catch (const invalid_argument&) {  // no scatter yet: no estimate to show
    }
  }

  std::ostream& os_;
  bool terminal_;
  double interval_;
  clock::time_point last_ = clock::now();
  std::optional<campaign_progress> last_progress_;
  std::size_t printed_done_ = static_cast<std::size_t>(-1);
  std::vector<T> sigma_;
  std::size_t fitted_n_ = 0;
  double m_ = std::numeric_limits<double>::quiet_NaN(), s0_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace crush
