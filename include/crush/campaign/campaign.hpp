// crush/campaign/campaign.hpp: Monte Carlo campaigns: N diametral tests of one particle design,
// each from its own seed stream (DESIGN.md section 5), in parallel, resumable, with the Weibull fit.
#pragma once

#include <crush/campaign/concepts.hpp>
#include <crush/campaign/design.hpp>
#include <crush/campaign/executor.hpp>
#include <crush/campaign/parameters.hpp>
#include <crush/campaign/progress.hpp>
#include <crush/campaign/result_store.hpp>
#include <crush/campaign/strengths.hpp>
#include <crush/campaign/summary.hpp>
#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/fixture/configured_test.hpp>
#include <crush/stats/bounds.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace crush {

/// How a campaign runs. Only `tests`, `threads`, `out`, `resume`, `max_new_tests`,
/// `interrupt` and the output settings may change between a campaign and its resumption; the
/// rest is recorded in campaign.json and compared.
struct campaign_options {
  std::size_t tests = 600;         ///< tests 0 .. tests-1 (the paper: hundreds)
  std::uint64_t seed = 1;          ///< master seed: test k draws from streams of stream_seed(seed, k)
  unsigned threads = 0;            ///< worker threads; 0: std::thread::hardware_concurrency()
  std::filesystem::path out;       ///< campaign directory; empty: nothing is written (no resume)
  bool resume = false;             ///< continue the campaign in `out` (same parameters), skipping finished tests
  strength_draw draw = strength_draw::independent;  ///< how the two strengths of a bond are drawn
  std::size_t convergence_every = 50;  ///< checkpoints of the convergence table (the paper's Figs. 5, 10)
  double confidence = 0.90;            ///< of the bounds: 0.80, 0.90, 0.95 or 0.98 (pivotal tables)
  std::string distribution_label;      ///< identifies a strength law crush cannot describe itself
  campaign_parameters extra_parameters;  ///< more parameters to record and compare (compared first)
  campaign_parameters info;              ///< recorded in campaign.json and summary.json, never compared
  std::size_t max_new_tests = 0;       ///< start at most this many tests in this run (0: all)
  const std::atomic<bool>* interrupt = nullptr;  ///< set it to stop now: tests in flight are abandoned
  std::chrono::milliseconds poll_period{100};    ///< how often the interrupt and the progress are looked at
  bool write_outputs = true;           ///< summary.json, convergence.csv, survival.csv into `out`

  /// Throws invalid_argument on 0 tests, convergence_every < 2, an unsupported confidence level
  /// or resume without `out`.
  void validate() const {
    if (tests == 0) throw invalid_argument("campaign: the number of tests must be >= 1, got 0");
    if (convergence_every < 2)
      throw invalid_argument(detail::cat("campaign: the convergence step must be >= 2 tests, got ", convergence_every));
    bool level = false;
    for (double l : stats::supported_levels) level = level || std::abs(l - confidence) < 1e-9;
    if (!level)
      throw invalid_argument(detail::cat("campaign: confidence must be 0.8, 0.9, 0.95 or 0.98 (pivotal tables), got ",
                                         confidence));
    if (resume && out.empty()) throw invalid_argument("campaign: resume needs an output directory");
  }
};

/// The result of run_campaign.
template <std::floating_point T>
struct campaign_result {
  std::vector<campaign_row<T>> rows;  ///< every finished test of index < tests, sorted by index
  campaign_summary<T> summary;        ///< Weibull fit, bounds, convergence table and sample statistics
  resume_report resume;               ///< what opening `out` found (all zero without `out`)
  std::size_t new_tests = 0;          ///< tests finished in this run
  bool complete = false;              ///< all tests done
  bool interrupted = false;           ///< stopped by the interrupt flag, an observer or max_new_tests
};

/// The parameters that define a campaign's results: the options' extra parameters, the scalar
/// type, the master seed, the design, the strength law and the test setup.
template <std::floating_point T, StrengthModel M>
campaign_parameters describe_campaign(const particle_design<T>& design, const M& strengths,
                                      const test_setup<T>& setup, const campaign_options& opt) {
  campaign_parameters p = opt.extra_parameters;
  p.set("scalar", scalar_name<T>());
  p.set("seed", opt.seed);
  const campaign_parameters d = design.parameters();
  for (const auto& [k, v] : d.items()) p.set_value(k, v);
  p.set("strength.draw", opt.draw == strength_draw::one_draw ? "one_draw" : "independent");
  p.set("strength.area", "yade_min_radius_squared");
  detail::describe_strengths(strengths, p, opt.distribution_label);
  describe_setup(setup, p);
  return p;
}

/// The row of results.csv for test `index` of seed `seed` (s_k), from its result on a grain of
/// `n_spheres` sub-spheres; wall time, thread and rank are the caller's to fill.
template <std::floating_point T>
campaign_row<T> make_campaign_row(std::uint64_t index, std::uint64_t seed, const test_result<T>& res,
                                  std::size_t n_spheres) {
  campaign_row<T> row;
  row.index = index;
  row.seed = seed;
  row.peak_force = res.peak_force;
  row.sigma = res.sigma;
  row.displacement_at_peak = res.displacement_at_peak;
  row.bonds_broken = res.bonds_broken;
  row.bonds_broken_tension = res.bonds_broken_tension;
  row.bonds_broken_shear = res.bonds_broken_shear;
  row.bonds_initial = res.bonds_initial;
  row.fragments = res.fragments;
  row.largest_fragment_fraction = res.largest_fragment_fraction;
  row.steps = res.steps;
  row.reason = res.reason;
  row.n_spheres = n_spheres;
  row.diameter = res.diameter;
  return row;
}

/// Runs the tests of a campaign: test k of master seed S has seed s_k = stream_seed(S, k) and
///   bond strengths  from make_stream(s_k, 0),
///   its packing     from packing seed stream_seed(s_k, 1) (new_packing_per_test),
///   its orientation from make_stream(s_k, 2)                (random_orientation),
/// so that its result depends on (S, k) only: not on threads, ranks or the order of completion.
/// The constructor prepares what the tests share (the packed grain, the prepared test).
template <std::floating_point T, StrengthModel M>
class campaign_runner {
 public:
  /// Validates `setup` and, when every test uses the same grain, packs it and prepares its test
  /// once; throws invalid_argument on invalid inputs.
  campaign_runner(particle_design<T> design, M strengths, test_setup<T> setup, std::uint64_t master_seed,
                  strength_draw draw = strength_draw::independent)
      : design_(std::move(design)), strengths_(std::move(strengths)), setup_(std::move(setup)), seed_(master_seed),
        draw_(draw) {
    setup_.validate();
    base_ = design_.base_grain();
    if (design_.same_grain_for_every_test()) prototype_ = std::make_shared<const configured_test<T>>(*base_, setup_);
  }

  /// The grain every test starts from (nullptr with a new packing per test).
  const agglomerate<T>* shared_grain() const noexcept { return base_.get(); }
  /// The prepared test shared by all tests (nullptr when the grain changes from test to test).
  const configured_test<T>* shared_test() const noexcept { return prototype_.get(); }
  std::uint64_t master_seed() const noexcept { return seed_; }  ///< S, the seed of the whole campaign

  /// The per-thread job: runs test k and returns its row, or nothing if `abandon` was set
  /// while it ran.
  class worker {
   public:
    /// Runs test `index` (packing, orientation, strengths, test) and returns its row, wall time,
    /// thread and rank filled in; nullopt if abandoned.
    std::optional<campaign_row<T>> operator()(std::uint64_t index) {
      const auto t0 = std::chrono::steady_clock::now();
      const campaign_runner& r = *runner_;
      const std::uint64_t s = stream_seed(r.seed_, index);
      std::optional<agglomerate<T>> own;
      const agglomerate<T>* grain = r.base_.get();
      if (!r.design_.same_grain_for_every_test()) {
        own.emplace(r.design_.grain_for_test(grain, s));
        grain = &*own;
        test_.emplace(*grain, r.setup_);
      } else if (!test_) {
        if constexpr (std::is_copy_constructible_v<configured_test<T>>) test_.emplace(*r.prototype_);
        else test_.emplace(*grain, r.setup_);
      }
      random_engine e = make_stream(s, 0);
      sample_strengths(r.strengths_, *grain, e, strengths_, r.draw_);
      abandon_watch watch{abandon_};
      const test_result<T> res = test_->run(strengths_, watch);
      if (res.reason == stop_reason::observer) return std::nullopt;  // abandoned: not a result
      campaign_row<T> row = make_campaign_row(index, s, res, grain->size());
      row.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      row.rank = rank_;
      row.thread = thread_;
      if (!same_grain_) test_.reset();
      return row;
    }

   private:
    friend class campaign_runner;
    // Ends a test early when the campaign is abandoned (looked at every 64 steps).
    struct abandon_watch {
      const std::atomic<bool>* flag;
      control on_step(const step_info<T>& s) const {
        return flag && (s.step & 63u) == 0 && flag->load(std::memory_order_relaxed) ? control::stop : control::proceed;
      }
    };
    worker(const campaign_runner& r, const std::atomic<bool>* abandon, unsigned thread, unsigned rank)
        : runner_(&r), abandon_(abandon), thread_(thread), rank_(rank), same_grain_(r.design_.same_grain_for_every_test()) {}

    const campaign_runner* runner_;
    const std::atomic<bool>* abandon_;
    unsigned thread_, rank_;
    bool same_grain_;
    std::optional<configured_test<T>> test_;
    bond_strengths<T> strengths_;
  };

  /// A job for one worker thread. `abandon` (may be null) ends a test in flight.
  worker make_worker(unsigned thread = 0, const std::atomic<bool>* abandon = nullptr, unsigned rank = 0) const {
    return worker(*this, abandon, thread, rank);
  }
  /// Test k on the calling thread.
  campaign_row<T> run_one(std::uint64_t index) const { return *make_worker()(index); }

 private:
  particle_design<T> design_;
  M strengths_;
  test_setup<T> setup_;
  std::uint64_t seed_;
  strength_draw draw_;
  std::shared_ptr<const agglomerate<T>> base_;
  std::shared_ptr<const configured_test<T>> prototype_;
};

/// The bookkeeping of one run of a campaign: the result store (if any), the rows, the progress,
/// and the outputs at the end. run_campaign uses it; so does the MPI driver on rank 0.
template <std::floating_point T>
class campaign_session {
 public:
  /// Validates `opt`; with `opt.out`, opens the result store (creating, or resuming with the same
  /// `params`, else throwing campaign_mismatch) and lists the tests still to do, at most
  /// opt.max_new_tests of them when it is set.
  campaign_session(campaign_parameters params, const campaign_options& opt)
      : opt_(opt), params_(std::move(params)), t0_(std::chrono::steady_clock::now()) {
    opt_.validate();
    if (!opt_.out.empty()) {
      store_.emplace(opt_.out, params_, opt_.info, opt_.resume, opt_.seed);
      rows_ = store_->loaded();
      resume_ = store_->report();
    }
    std::vector<bool> have(opt_.tests, false);
    for (const auto& r : rows_)
      if (r.index < opt_.tests && !have[r.index]) {
        have[r.index] = true;
        ++done_;
      }
    resumed_ = done_;
    for (std::uint64_t k = 0; k < opt_.tests; ++k)
      if (!have[k]) pending_.push_back(k);
    if (opt_.max_new_tests > 0 && pending_.size() > opt_.max_new_tests) pending_.resize(opt_.max_new_tests);
  }

  const campaign_options& options() const noexcept { return opt_; }         ///< the options, as given
  const campaign_parameters& parameters() const noexcept { return params_; }  ///< what defines the results
  /// The tests this run has to do, ascending.
  const std::vector<std::uint64_t>& pending() const noexcept { return pending_; }
  /// Every row so far (read back first, then in completion order).
  const std::vector<campaign_row<T>>& rows() const noexcept { return rows_; }
  /// What opening the directory found (all zero without an output directory).
  const resume_report& resume() const noexcept { return resume_; }

  /// Where the run stands now, for observers, with `threads` threads on each of `ranks` ranks.
  campaign_progress progress(unsigned threads, unsigned ranks = 1) const {
    campaign_progress p;
    p.total = opt_.tests;
    p.done = done_;
    p.resumed = resumed_;
    p.new_done = new_;
    p.pending = pending_.size();
    p.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    p.threads = threads;
    p.ranks = ranks;
    return p;
  }

  /// Records a finished test: results.csv and timings.csv first, then memory.
  void record(const campaign_row<T>& r) {
    if (store_) store_->append(r);
    rows_.push_back(r);
    if (r.index < opt_.tests) ++done_;
    ++new_;
    test_seconds_ += r.wall_seconds;
  }

  /// Ends the run: results.csv rewritten sorted by index, the summary and its files.
  campaign_result<T> finish(unsigned threads, unsigned ranks, bool interrupted) {
    campaign_result<T> out;
    out.resume = resume_;
    out.new_tests = new_;
    if (store_) store_->rewrite_sorted(rows_);
    out.summary = summarize_campaign(rows_, opt_.tests, static_cast<T>(opt_.confidence), opt_.convergence_every);
    out.summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    out.summary.test_seconds = test_seconds_;
    out.summary.threads = threads;
    out.summary.ranks = ranks;
    out.summary.new_tests = new_;
    out.summary.resumed_tests = resumed_;
    out.summary.parameters = params_;
    out.summary.info = opt_.info;
    out.complete = out.summary.complete;
    out.interrupted = interrupted && !out.complete;
    out.summary.interrupted = out.interrupted;
    if (store_ && opt_.write_outputs) write_campaign_outputs(store_->dir(), out.summary, rows_);
    out.rows = rows_;
    std::erase_if(out.rows, [&](const campaign_row<T>& r) { return r.index >= opt_.tests; });
    std::sort(out.rows.begin(), out.rows.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
    return out;
  }

 private:
  campaign_options opt_;
  campaign_parameters params_;
  std::optional<result_store<T>> store_;
  std::vector<campaign_row<T>> rows_;
  resume_report resume_;
  std::vector<std::uint64_t> pending_;
  std::size_t done_ = 0, resumed_ = 0, new_ = 0;
  double test_seconds_ = 0;
  std::chrono::steady_clock::time_point t0_;
};

/// Runs a campaign of `opt.tests` diametral tests of `design` under `setup`, with bond
/// strengths from `strengths`, on `opt.threads` threads; writes `opt.out` (results.csv as tests
/// finish, then summary.json, convergence.csv, survival.csv) and returns the rows and the
/// Weibull summary. The observer sees on_start(progress, done_rows), on_result(row, progress)
/// (on the calling thread, in completion order; control::stop starts no further test),
/// on_poll(progress) and on_end(result). Throws campaign_mismatch when resuming with other
/// parameters and campaign_error when a test fails (the finished tests are kept).
template <std::floating_point T, StrengthModel M, class Observer = null_campaign_observer>
campaign_result<T> run_campaign(const particle_design<T>& design, const M& strengths, const test_setup<T>& setup,
                                const campaign_options& opt, Observer&& observer = {}) {
  opt.validate();
  setup.validate();
  campaign_session<T> session(describe_campaign(design, strengths, setup, opt), opt);
  const unsigned threads = resolve_threads(opt.threads);
  campaign_control flags;
  std::size_t stopped_by_observer = 0;

  if (!session.pending().empty()) {
    const campaign_runner<T, M> runner(design, strengths, setup, opt.seed, opt.draw);
    detail::campaign_call_start(observer, session.progress(threads), std::span<const campaign_row<T>>(session.rows()));
    try {
    run_indices<campaign_row<T>>(
        session.pending(), threads,
        [&](unsigned t) { return runner.make_worker(t, &flags.abandon); },
        [&](campaign_row<T>&& r) {
          session.record(r);
          const control c = detail::campaign_call_result(observer, r, session.progress(threads));
          if (c == control::stop) ++stopped_by_observer;
          return c;
        },
        [&] {
          if (opt.interrupt && opt.interrupt->load()) {
            flags.abandon.store(true);
            flags.stop.store(true);
          }
          detail::campaign_call_poll(observer, session.progress(threads));
        },
        flags, opt.poll_period);
    } catch (const campaign_error&) {
      (void)session.finish(threads, 1, true);  // the finished tests: results.csv sorted, the summary so far
      throw;
    }
  } else {
    detail::campaign_call_start(observer, session.progress(threads), std::span<const campaign_row<T>>(session.rows()));
  }
  const bool interrupted = flags.stop.load() || flags.abandon.load() || stopped_by_observer > 0 ||
                           (opt.max_new_tests > 0);
  campaign_result<T> result = session.finish(threads, 1, interrupted);
  detail::campaign_call_end(observer, result);
  return result;
}

}  // namespace crush
