// crush/campaign/executor.hpp: the thread pool of a campaign: worker threads take the next test
// index from a shared counter; results reach the calling thread in completion order. No formulas.
#pragma once

#include <crush/core/error.hpp>
#include <crush/fixture/observers.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace crush {

/// A test of a campaign failed (it threw); the message names the test and the cause.
class campaign_error : public error {
 public:
  /// `what` is the whole message; `index` the failed test, or nullopt for a failure outside a test.
  campaign_error(const std::string& what, std::optional<std::uint64_t> index) : error(what), index_(index) {}
  /// The test that failed, if the failure belongs to one.
  std::optional<std::uint64_t> index() const noexcept { return index_; }

 private:
  std::optional<std::uint64_t> index_;
};

/// Flags shared by a campaign's calling thread and its workers.
struct campaign_control {
  std::atomic<bool> stop{false};     ///< start no new test; the tests in flight finish and are delivered
  std::atomic<bool> abandon{false};  ///< stop now: the tests in flight are abandoned, their results discarded
};

/// The number of worker threads for a request of `threads` (0: every core).
inline unsigned resolve_threads(unsigned threads) noexcept {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? hw : 1u;
}

/// Runs the tests `indices` on `threads` worker threads (at most one per index).
///  - make_worker(thread) is called once on each worker thread and returns the job, a callable
///    std::optional<R>(std::uint64_t index) (nullopt: the test was abandoned); a job keeps the
///    per-thread state (a prepared test, buffers);
///  - deliver(R&&) runs on the calling thread, in completion order; returning control::stop
///    starts no further test;
///  - poll() runs on the calling thread at least every `period` (progress, interruption, MPI).
/// Indices are handed out in the order given. When a test throws, no further test starts, the
/// tests in flight finish and are delivered, and a campaign_error naming the first failed test is
/// thrown. An exception from deliver or poll abandons the tests in flight and is rethrown.
template <class R, class MakeWorker, class Deliver, class Poll>
void run_indices(std::span<const std::uint64_t> indices, unsigned threads, MakeWorker&& make_worker,
                 Deliver&& deliver, Poll&& poll, campaign_control& flags,
                 std::chrono::milliseconds period = std::chrono::milliseconds(100)) {
  const std::size_t n = indices.size();
  if (n == 0) return;
  const unsigned nt = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), n));

  struct shared_state {
    std::mutex m;
    std::condition_variable cv;
    std::deque<R> ready;
    unsigned finished = 0;
    std::optional<std::uint64_t> failed_index;
    std::string failure;
    bool failed = false;
    std::atomic<std::size_t> next{0};
  } st;

  auto fail = [&](std::optional<std::uint64_t> index, std::string what) {
    std::lock_guard lk(st.m);
    if (!st.failed) {
      st.failed = true;
      st.failed_index = index;
      st.failure = std::move(what);
    }
    flags.stop.store(true);
  };
  auto work = [&](unsigned id) {
    try {
      auto job = make_worker(id);
      while (!flags.stop.load() && !flags.abandon.load()) {
        const std::size_t k = st.next.fetch_add(1);
        if (k >= n) break;
        const std::uint64_t index = indices[k];
        try {
          std::optional<R> r = job(index);
          if (r) {
            std::lock_guard lk(st.m);
            st.ready.push_back(std::move(*r));
            st.cv.notify_one();
          }
        } catch (const std::exception& e) {
          fail(index, e.what());
          break;
        } catch (...) {
          fail(index, "unknown exception");
          break;
        }
      }
    } catch (const std::exception& e) {
      fail(std::nullopt, e.what());
    } catch (...) {
      fail(std::nullopt, "unknown exception");
    }
    std::lock_guard lk(st.m);
    ++st.finished;
    st.cv.notify_one();
  };

  std::exception_ptr caller_error;
  {
    std::vector<std::jthread> pool;  // joined when this scope ends, whatever happens
    try {
      pool.reserve(nt);
      for (unsigned t = 0; t < nt; ++t) pool.emplace_back(work, t);
      for (;;) {
        std::deque<R> batch;
        bool done = false;
        {
          std::unique_lock lk(st.m);
          st.cv.wait_for(lk, period, [&] { return !st.ready.empty() || st.finished == pool.size(); });
          batch.swap(st.ready);
          done = st.finished == pool.size();  // every push happened before its worker finished
        }
        for (R& r : batch) {
          if constexpr (std::is_same_v<decltype(deliver(std::move(r))), control>) {
            if (deliver(std::move(r)) == control::stop) flags.stop.store(true);
          } else {
            deliver(std::move(r));
          }
        }
        poll();
        if (done) break;
      }
    } catch (...) {
      flags.abandon.store(true);
      flags.stop.store(true);
      caller_error = std::current_exception();
    }
  }
  if (caller_error) std::rethrow_exception(caller_error);
  if (st.failed) {
    if (st.failed_index)
      throw campaign_error(detail::cat("test ", *st.failed_index, " failed: ", st.failure), st.failed_index);
    throw campaign_error(detail::cat("a campaign worker failed: ", st.failure), std::nullopt);
  }
}

}  // namespace crush
