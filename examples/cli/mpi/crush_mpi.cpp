// examples/cli/mpi/crush_mpi.cpp: crush-mpi, the distributed `crush campaign`: the same options,
// the pending tests shared by the MPI ranks (rank r runs every size-th of them on its threads),
// results sent to rank 0 as they finish, which writes the campaign directory. A test's result
// depends on (master seed, index) only, so the files equal those of the threaded run.
//   mpirun -np 4 build/bin/crush-mpi --tests 600 --out DIR [all crush campaign options]
// As root, OpenMPI also needs --allow-run-as-root (docs/campaign.md).
#include "../campaign_command.hpp"

#include <mpi.h>

#include <chrono>
#include <iostream>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace crush::cli {
namespace {

enum tag : int { tag_row = 1, tag_done = 2, tag_stop = 3, tag_final = 4 };

void send_text(const std::string& s, int to, int t) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, t, MPI_COMM_WORLD);
}

std::string receive_text(const MPI_Status& probed) {
  int len = 0;
  MPI_Get_count(&probed, MPI_CHAR, &len);
  std::string buf(static_cast<std::size_t>(len), '\0');
  MPI_Recv(buf.data(), len, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return buf;
}

// A row as sent to rank 0: its results.csv line, then its timings.csv line.
template <std::floating_point T>
campaign_row<T> decode_row(const std::string& text, int from) {
  const std::size_t nl = text.find('\n');
  if (nl == std::string::npos) throw error("crush-mpi: a malformed row from rank " + std::to_string(from));
  campaign_row<T> r = parse_result_row<T>(std::string_view(text).substr(0, nl), "message from rank " + std::to_string(from), 1);
  unsigned long long index = 0;
  if (std::sscanf(text.c_str() + nl + 1, "%llu,%lf,%u,%u", &index, &r.wall_seconds, &r.rank, &r.thread) != 4)
    throw error("crush-mpi: a malformed timing from rank " + std::to_string(from));
  return r;
}

// Worker threads per rank: --threads, or the cores of this node shared by its ranks.
unsigned threads_per_rank(unsigned requested) {
  if (requested > 0) return requested;
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int local = 1;
  MPI_Comm_size(node, &local);
  MPI_Comm_free(&node);
  return std::max(1u, resolve_threads(0) / static_cast<unsigned>(std::max(local, 1)));
}

int exit_status_of(const std::exception_ptr& e, std::string& message) {
  try {
    std::rethrow_exception(e);
  } catch (const usage_error& x) {
    message = x.what();
    return usage;
  } catch (const crush::invalid_argument& x) {
    message = x.what();
    return usage;
  } catch (const crush::input_error& x) {
    message = x.what();
    return bad_data;
  } catch (const std::exception& x) {
    message = std::string("error: ") + x.what();
    return failure;
  }
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n') c = ' ';
  return s;
}

template <std::floating_point T>
int run_distributed(const campaign_command& c, int rank, int size) {
  const unsigned threads = threads_per_rank(c.threads);
  // Every rank prepares the same design and test; rank 0 also opens the campaign directory
  // (parameter check, resume). Any failure ends every rank with its status.
  std::optional<campaign_session<T>> session;
  std::optional<campaign_runner<T, any_distribution<T>>> runner;
  std::string message;
  int status = success;
  try {
    const test_setup<T> setup = c.engine.setup<T>();
    const any_distribution<T> law = c.strength.make<T>();
    const particle_design<T> design = c.design<T>();
    campaign_options opt = c.options();
    opt.threads = threads;
    if (rank == 0) session.emplace(describe_campaign(design, law, setup, opt), opt);
    runner.emplace(design, law, setup, opt.seed, opt.draw);
  } catch (...) {
    status = exit_status_of(std::current_exception(), message);
  }
  int worst = 0;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (worst != success) {
    if (status != success && (rank == 0 || !message.empty()))
      std::cerr << "crush-mpi" << (rank == 0 ? "" : " (rank " + std::to_string(rank) + ")") << ": " << one_line(message)
                << '\n';
    return worst;
  }

  // The pending tests, from rank 0 to all; rank r takes every size-th.
  std::vector<std::uint64_t> pending;
  unsigned long long n_pending = 0;
  if (rank == 0) {
    pending = session->pending();
    n_pending = pending.size();
  }
  MPI_Bcast(&n_pending, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  pending.resize(static_cast<std::size_t>(n_pending));
  static_assert(sizeof(std::uint64_t) == sizeof(unsigned long long));
  MPI_Bcast(pending.data(), static_cast<int>(n_pending), MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  std::vector<std::uint64_t> mine;
  for (std::size_t j = static_cast<std::size_t>(rank); j < pending.size(); j += static_cast<std::size_t>(size))
    mine.push_back(pending[j]);

  campaign_command::install_signal_handlers();
  campaign_control flags;
  auto make_worker = [&](unsigned t) { return runner->make_worker(t, &flags.abandon, static_cast<unsigned>(rank)); };

  if (rank != 0) {
    auto deliver = [&](campaign_row<T>&& r) { send_text(format_result_row(r) + format_timing_row(r), 0, tag_row); };
    auto poll = [&] {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(0, tag_stop, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        const std::string how = receive_text(st);
        flags.stop.store(true);
        if (how == "abandon") flags.abandon.store(true);
      }
      if (campaign_interrupted.load()) {
        flags.stop.store(true);
        flags.abandon.store(true);
      }
    };
    std::string err;
    try {
      run_indices<campaign_row<T>>(mine, threads, make_worker, deliver, poll, flags);
    } catch (const std::exception& e) {
      err = e.what();
    }
    send_text(err, 0, tag_done);
    for (;;) {  // the last word is rank 0's: stop requests sent before it are discarded
      MPI_Status st;
      MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
      const int t = st.MPI_TAG;
      (void)receive_text(st);
      if (t == tag_final) break;
    }
    return success;
  }

  // Rank 0: records its own results and those of the others as they come.
  progress_line<T> progress(std::cerr, ::isatty(2) == 1, c.progress_interval);
  progress.on_start(session->progress(threads, static_cast<unsigned>(size)),
                    std::span<const campaign_row<T>>(session->rows()));
  int done_ranks = 0;
  bool stop_sent = false, interrupted = false;
  std::string first_error;
  auto record = [&](const campaign_row<T>& r) {
    session->record(r);
    progress.on_result(r, session->progress(threads, static_cast<unsigned>(size)));
  };
  auto send_stop = [&](const char* how) {
    if (stop_sent) return;
    stop_sent = true;
    for (int r = 1; r < size; ++r) send_text(how, r, tag_stop);
  };
  auto receive = [&] {
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) break;
      const std::string text = receive_text(st);
      if (st.MPI_TAG == tag_row) {
        record(decode_row<T>(text, st.MPI_SOURCE));
      } else if (st.MPI_TAG == tag_done) {
        ++done_ranks;
        if (!text.empty() && first_error.empty()) {
          first_error = "rank " + std::to_string(st.MPI_SOURCE) + ": " + text;
          send_stop("stop");
        }
      }
    }
  };
  auto poll = [&] {
    if (campaign_interrupted.load()) {
      interrupted = true;
      flags.stop.store(true);
      flags.abandon.store(true);
      send_stop("abandon");
    }
    receive();
    progress.on_poll(session->progress(threads, static_cast<unsigned>(size)));
  };
  try {
    run_indices<campaign_row<T>>(mine, threads, make_worker, record, poll, flags);
  } catch (const std::exception& e) {
    first_error = e.what();
    send_stop("stop");
  }
  while (done_ranks < size - 1) {
    poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (int r = 1; r < size; ++r) send_text("", r, tag_final);
  const campaign_result<T> result =
      session->finish(threads, static_cast<unsigned>(size), interrupted || stop_sent || !first_error.empty());
  progress.on_end(result);
  if (!first_error.empty()) {
    std::cerr << "crush-mpi: error: " << one_line(first_error) << " (the finished tests are kept in " << c.out
              << "/results.csv)\n";
    return failure;
  }
  return finish_campaign_command(c, result);
}

}  // namespace
}  // namespace crush::cli

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);  // only the main thread calls MPI
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);

  namespace cli = crush::cli;
  CLI::App app{"crush-mpi: a crush campaign distributed over MPI ranks (the options of crush campaign)", "crush-mpi"};
  app.set_version_flag("--version", std::string("crush-mpi ") + crush::version_string);
  cli::campaign_command cmd;
  cmd.add_to(&app);
  int status = cli::success;
  try {
    app.parse(argc, argv);
    cmd.command_line.assign(argv, argv + argc);
    status = cmd.engine.precision == "float" ? cli::run_distributed<float>(cmd, rank, size)
                                             : cli::run_distributed<double>(cmd, rank, size);
  } catch (const CLI::CallForHelp& e) {
    status = rank == 0 ? app.exit(e) : 0;
  } catch (const CLI::CallForVersion& e) {
    status = rank == 0 ? app.exit(e) : 0;
  } catch (const CLI::ParseError& e) {
    if (rank == 0) std::cerr << "crush-mpi: " << cli::one_line(e.what()) << '\n';
    status = cli::usage;
  } catch (const std::exception& e) {  // after the ranks have parted: the others cannot be told
    std::cerr << "crush-mpi (rank " << rank << "): error: " << cli::one_line(e.what()) << '\n';
    MPI_Abort(MPI_COMM_WORLD, cli::failure);
  }
  MPI_Finalize();
  return status;
}
