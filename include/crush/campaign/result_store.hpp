// crush/campaign/result_store.hpp: the resumable result store of a campaign directory:
// campaign.json (the parameters), results.csv (a row per test, flushed as written), timings.csv.
#pragma once

#include <crush/campaign/detail/json.hpp>
#include <crush/campaign/parameters.hpp>
#include <crush/config.hpp>
#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/fixture/diametral_test.hpp>

#include <algorithm>
#include <array>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#if __has_include(<sys/file.h>) && __has_include(<unistd.h>) && __has_include(<fcntl.h>)
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#define CRUSH_CAMPAIGN_POSIX 1
#else
#define CRUSH_CAMPAIGN_POSIX 0
#endif

namespace crush {

/// The result of test `index` of a campaign: what results.csv holds, plus its timing.
template <std::floating_point T>
struct campaign_row {
  std::uint64_t index = 0;      ///< test number k, 0-based
  std::uint64_t seed = 0;       ///< s_k = stream_seed(master, k)
  T peak_force = 0;             ///< N
  T sigma = 0;                  ///< Pa, F / d^2
  T displacement_at_peak = 0;   ///< m
  std::size_t bonds_broken = 0;          ///< bonds broken by the end of the test
  std::size_t bonds_broken_tension = 0;  ///< of which in tension
  std::size_t bonds_broken_shear = 0;    ///< of which in shear
  std::size_t bonds_initial = 0;         ///< bonds of the grain
  std::size_t fragments = 0;             ///< connected components of intact bonds at the end
  T largest_fragment_fraction = 0;       ///< mass fraction of the largest fragment
  std::uint64_t steps = 0;               ///< time steps, or load steps of a quasi-static solver
  stop_reason reason = stop_reason::displacement_cap;  ///< which stop rule ended the test
  std::size_t n_spheres = 0;             ///< sub-spheres of the grain tested
  T diameter = 0;               ///< m, the d of sigma = F / d^2
  // Not in results.csv, whose rows must not depend on the run (timings.csv holds them):
  double wall_seconds = 0;      ///< s, the whole test (packing and set-up included)
  unsigned rank = 0;            ///< MPI rank (0 without MPI)
  unsigned thread = 0;          ///< worker thread

  /// Equal results (the timing is not compared).
  bool same_result(const campaign_row& o) const noexcept {
    return index == o.index && seed == o.seed && peak_force == o.peak_force && sigma == o.sigma &&
           displacement_at_peak == o.displacement_at_peak && bonds_broken == o.bonds_broken &&
           bonds_broken_tension == o.bonds_broken_tension && bonds_broken_shear == o.bonds_broken_shear &&
           bonds_initial == o.bonds_initial && fragments == o.fragments &&
           largest_fragment_fraction == o.largest_fragment_fraction && steps == o.steps && reason == o.reason &&
           n_spheres == o.n_spheres && diameter == o.diameter;
  }
};

/// The header of results.csv (SI units in the names).
inline constexpr std::string_view results_header =
    "index,seed,peak_force_N,sigma_Pa,displacement_at_peak_m,bonds_broken,bonds_broken_tension,"
    "bonds_broken_shear,bonds_initial,fragments,largest_fragment_fraction,steps,stop_reason,n_spheres,diameter_m";
/// The header of timings.csv.
inline constexpr std::string_view timings_header = "index,wall_seconds,rank,thread";
/// The format tag of campaign.json.
inline constexpr std::string_view campaign_format = "crush-campaign/1";

/// The results.csv line of a row (with its newline): shortest round-trip numbers, so that the
/// same result is the same text on every run.
template <std::floating_point T>
std::string format_result_row(const campaign_row<T>& r) {
  using detail::format_number;
  std::string s;
  s.reserve(200);
  auto put = [&s](const std::string& f) {
    if (!s.empty()) s += ',';
    s += f;
  };
  put(format_number(r.index));
  put(format_number(r.seed));
  put(format_number(r.peak_force));
  put(format_number(r.sigma));
  put(format_number(r.displacement_at_peak));
  put(format_number(r.bonds_broken));
  put(format_number(r.bonds_broken_tension));
  put(format_number(r.bonds_broken_shear));
  put(format_number(r.bonds_initial));
  put(format_number(r.fragments));
  put(format_number(r.largest_fragment_fraction));
  put(format_number(r.steps));
  put(to_string(r.reason));
  put(format_number(r.n_spheres));
  put(format_number(r.diameter));
  s += '\n';
  return s;
}

/// The timings.csv line of a row (with its newline).
template <std::floating_point T>
std::string format_timing_row(const campaign_row<T>& r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%llu,%.6g,%u,%u\n", static_cast<unsigned long long>(r.index), r.wall_seconds,
                r.rank, r.thread);
  return buf;
}

namespace detail {
inline std::optional<stop_reason> parse_stop_reason(std::string_view s) {
  for (stop_reason r : {stop_reason::load_path_lost, stop_reason::displacement_cap, stop_reason::step_limit,
                        stop_reason::observer, stop_reason::mechanism})
    if (s == to_string(r)) return r;
  return std::nullopt;
}
}  // namespace detail

/// Parses one results.csv line (without its newline). Errors name `source`, the line and column.
template <std::floating_point T>
campaign_row<T> parse_result_row(std::string_view line, const std::string& source, std::size_t line_number) {
  static constexpr std::array<std::string_view, 15> names = {
      "index", "seed", "peak_force_N", "sigma_Pa", "displacement_at_peak_m", "bonds_broken", "bonds_broken_tension",
      "bonds_broken_shear", "bonds_initial", "fragments", "largest_fragment_fraction", "steps", "stop_reason",
      "n_spheres", "diameter_m"};
  std::array<std::string_view, 15> f{};
  std::array<std::size_t, 15> col{};
  std::size_t n = 0, start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      if (n < f.size()) {
        f[n] = line.substr(start, i - start);
        col[n] = start + 1;
      }
      ++n;
      start = i + 1;
    }
  }
  if (n != f.size())
    throw input_error(source, line_number, 0, detail::cat("a results row has ", n, " fields, expected ", f.size()));
  campaign_row<T> r;
  auto bad = [&](std::size_t k) {
    return input_error(source, line_number, col[k],
                       detail::cat("field '", names[k], "' is not a valid value: '", std::string(f[k]), "'"));
  };
  auto u64 = [&](std::size_t k, std::uint64_t& out) {
    if (!detail::parse_number(f[k], out)) throw bad(k);
  };
  auto sz = [&](std::size_t k, std::size_t& out) {
    std::uint64_t v = 0;
    u64(k, v);
    out = static_cast<std::size_t>(v);
  };
  auto real = [&](std::size_t k, T& out) {
    if (!detail::parse_number(f[k], out)) throw bad(k);
  };
  u64(0, r.index);
  u64(1, r.seed);
  real(2, r.peak_force);
  real(3, r.sigma);
  real(4, r.displacement_at_peak);
  sz(5, r.bonds_broken);
  sz(6, r.bonds_broken_tension);
  sz(7, r.bonds_broken_shear);
  sz(8, r.bonds_initial);
  sz(9, r.fragments);
  real(10, r.largest_fragment_fraction);
  u64(11, r.steps);
  const auto reason = detail::parse_stop_reason(f[12]);
  if (!reason) throw bad(12);
  r.reason = *reason;
  sz(13, r.n_spheres);
  real(14, r.diameter);
  return r;
}

namespace detail {

inline std::string read_whole_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw input_error(p.string(), 0, 0, "cannot open for reading");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Writes `content` to `path` atomically: a temporary file in the same folder, flushed to disk,
/// renamed over `path` (a kill leaves the old file or the new one, never a mixture).
inline void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  std::FILE* f = std::fopen(tmp.string().c_str(), "wb");
  if (!f) throw input_error(tmp.string(), 0, 0, "cannot open for writing");
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size() && std::fflush(f) == 0;
#if CRUSH_CAMPAIGN_POSIX
  const bool synced = ::fsync(::fileno(f)) == 0;
#else
  const bool synced = true;
#endif
  if (std::fclose(f) != 0 || !ok || !synced) throw input_error(tmp.string(), 0, 0, "write failed (disk full?)");
  std::filesystem::rename(tmp, path);
}

/// An exclusive advisory lock on DIR/.lock, held while the object lives (released by the
/// system if the process dies).
class directory_lock {
 public:
  explicit directory_lock(const std::filesystem::path& dir) {
#if CRUSH_CAMPAIGN_POSIX
    const std::string p = (dir / ".lock").string();
    fd_ = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw input_error(p, 0, 0, "cannot create the lock file");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw invalid_argument(cat("campaign directory ", dir.string(),
                                 " is in use by another running campaign (its lock file .lock is held)"));
    }
#else
    (void)dir;
#endif
  }
  directory_lock(const directory_lock&) = delete;
  directory_lock& operator=(const directory_lock&) = delete;
  ~directory_lock() {
#if CRUSH_CAMPAIGN_POSIX
    if (fd_ >= 0) ::close(fd_);
#endif
  }

 private:
  int fd_ = -1;
};

/// An append-only text file, each line flushed to the system as it is written.
class line_log {
 public:
  line_log() = default;
  line_log(const line_log&) = delete;
  line_log& operator=(const line_log&) = delete;
  ~line_log() { close(); }

  void open(const std::filesystem::path& p) {
    close();
    path_ = p.string();
    f_ = std::fopen(path_.c_str(), "ab");
    if (!f_) throw input_error(path_, 0, 0, "cannot open for appending");
  }
  void write(const std::string& line) {
    if (!f_) return;
    if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fflush(f_) != 0)
      throw input_error(path_, 0, 0, "write failed (disk full?)");
  }
  void close() noexcept {
    if (f_) {
#if CRUSH_CAMPAIGN_POSIX
      (void)::fsync(::fileno(f_));
#endif
      std::fclose(f_);
      f_ = nullptr;
    }
  }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

/// Reads a CSV log written line by line: checks the header, cuts a half-written last line
/// (no newline: the line being written when the process died) off the file and returns the
/// complete lines after the header, each with its 1-based line number.
struct log_contents {
  std::vector<std::pair<std::size_t, std::string>> lines;
  std::string discarded;  // the half-written last line that was cut off ("" if none)
};

inline log_contents open_log(const std::filesystem::path& p, std::string_view header) {
  log_contents out;
  const std::string text = std::filesystem::exists(p) ? read_whole_file(p) : std::string();
  const std::string head = std::string(header) + "\n";
  if (text.size() < head.size() && head.compare(0, text.size(), text) == 0) {
    write_file_atomic(p, head);  // missing, empty or a half-written header: no row was ever written
    return out;
  }
  if (text.compare(0, head.size(), head) != 0) {
    const std::string first = text.substr(0, std::min(text.find('\n'), text.size()));
    throw input_error(p.string(), 1, 0, cat("unexpected header '", first, "', expected '", header, "'"));
  }
  std::size_t end = text.size();
  if (text.back() != '\n') {
    const std::size_t cut = text.rfind('\n') + 1;
    out.discarded = text.substr(cut);
    std::filesystem::resize_file(p, cut);
    end = cut;
  }
  std::size_t line = 2;
  for (std::size_t pos = head.size(); pos < end; ++line) {
    const std::size_t nl = text.find('\n', pos);
    out.lines.emplace_back(line, text.substr(pos, nl - pos));
    pos = nl + 1;
  }
  return out;
}

}  // namespace detail

/// What opening a campaign directory found.
struct resume_report {
  bool resumed = false;             ///< the directory held a campaign with the same parameters
  std::size_t rows_loaded = 0;      ///< results read back from results.csv
  std::size_t duplicates = 0;       ///< identical repeated rows ignored
  std::string discarded_line;       ///< a half-written last line of results.csv, cut off ("" if none)
};

/// A campaign directory: campaign.json, results.csv (one row per finished test, in completion
/// order, flushed as written) and timings.csv. Opening it takes its lock; a new directory gets
/// the parameters, an existing one is resumed only if asked and only with the same parameters.
template <std::floating_point T>
class result_store {
 public:
  /// Opens (creating it if needed) and locks `dir`. A new directory gets campaign.json with
  /// `params` and `info`; an existing campaign throws invalid_argument unless `resume`, and
  /// campaign_mismatch if its parameters differ from `params`. The rows of results.csv are read
  /// back and checked against `master_seed`; a half-written last line is cut off.
  result_store(std::filesystem::path dir, const campaign_parameters& params, const campaign_parameters& info,
               bool resume, std::uint64_t master_seed)
      : dir_(std::move(dir)) {
    namespace fs = std::filesystem;
    if (dir_.empty()) throw invalid_argument("campaign: the output directory is empty");
    std::error_code ec;
    if (fs::exists(dir_) && !fs::is_directory(dir_))
      throw invalid_argument(detail::cat("campaign output ", dir_.string(), " exists and is not a directory"));
    fs::create_directories(dir_, ec);
    if (ec) throw input_error(dir_.string(), 0, 0, "cannot create the directory: " + ec.message());
    lock_.emplace(dir_);

    const fs::path json = dir_ / "campaign.json", results = dir_ / "results.csv", timings = dir_ / "timings.csv";
    if (fs::exists(json)) {
      const std::string source = json.string();
      const detail::json_value doc = detail::json_reader(detail::read_whole_file(json), source).read();
      const detail::json_value* fmt = doc.find("format");
      if (!fmt || fmt->text != campaign_format)
        throw input_error(source, 0, 0, detail::cat("not a crush campaign file (format '", fmt ? fmt->text : "",
                                                    "', expected '", campaign_format, "')"));
      const detail::json_value* stored = doc.find("parameters");
      if (!stored) throw input_error(source, 0, 0, "no 'parameters' object");
      const std::size_t existing = fs::exists(results) ? count_lines(results) : 0;
      if (!resume)
        throw invalid_argument(detail::cat(
            "campaign directory ", dir_.string(), " already holds a campaign (", existing,
            " results): resume it (crush campaign --resume; campaign_options::resume) or choose another directory"));
      const auto mismatch =
          campaign_parameters::compare(campaign_parameters::from_json(*stored, source), params, source);
      if (mismatch) throw *mismatch;
      report_.resumed = true;
    } else {
      if (fs::exists(results) && fs::file_size(results) > 0)
        throw invalid_argument(detail::cat("campaign directory ", dir_.string(),
                                           " has results.csv but no campaign.json: its parameters are unknown, so "
                                           "it cannot be resumed or overwritten; move it away"));
      detail::json_value doc = detail::json_value::object();
      doc.set("format", detail::json_value::string(std::string(campaign_format)));
      doc.set("crush_version", detail::json_value::string(version_string));
      doc.set("parameters", params.to_json());
      doc.set("info", info.to_json());
      detail::write_file_atomic(json, doc.dump(2) + "\n");
    }

    detail::log_contents log = detail::open_log(results, results_header);
    report_.discarded_line = log.discarded;
    std::unordered_map<std::uint64_t, std::size_t> position;  // index -> place in rows_
    for (const auto& [line, text] : log.lines) {
      campaign_row<T> r = parse_result_row<T>(text, results.string(), line);
      if (r.seed != stream_seed(master_seed, r.index))
        throw input_error(results.string(), line, 0,
                          detail::cat("test ", r.index, " has seed ", r.seed, " but the master seed ", master_seed,
                                      " gives ", stream_seed(master_seed, r.index),
                                      ": the row was made by another campaign"));
      const auto [it, fresh] = position.try_emplace(r.index, rows_.size());
      if (!fresh) {
        if (!rows_[it->second].same_result(r))
          throw input_error(results.string(), line, 0,
                            detail::cat("test ", r.index, " appears twice with different results"));
        ++report_.duplicates;
        continue;
      }
      rows_.push_back(r);
    }
    report_.rows_loaded = rows_.size();
    (void)detail::open_log(timings, timings_header);  // cuts a half-written timing line
    results_.open(results);
    timings_.open(timings);
  }

  const std::filesystem::path& dir() const noexcept { return dir_; }  ///< the campaign directory
  /// The rows read back from results.csv (in file order).
  const std::vector<campaign_row<T>>& loaded() const noexcept { return rows_; }
  const resume_report& report() const noexcept { return report_; }  ///< what opening the directory found

  /// Appends a finished test to results.csv and timings.csv, flushed.
  void append(const campaign_row<T>& r) {
    results_.write(format_result_row(r));
    timings_.write(format_timing_row(r));
  }

  /// Rewrites results.csv with `rows` sorted by index (atomically): the final, run-independent
  /// form of the file. `rows` must hold every row the file holds.
  void rewrite_sorted(std::vector<campaign_row<T>> rows) {
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
    std::string text(results_header);
    text += '\n';
    for (const auto& r : rows) text += format_result_row(r);
    results_.close();
    detail::write_file_atomic(dir_ / "results.csv", text);
    results_.open(dir_ / "results.csv");
  }

 private:
  static std::size_t count_lines(const std::filesystem::path& p) {
    const std::string t = detail::read_whole_file(p);
    const auto n = static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
    return n > 0 ? n - 1 : 0;
  }

  std::filesystem::path dir_;
  std::optional<detail::directory_lock> lock_;
  std::vector<campaign_row<T>> rows_;
  resume_report report_;
  detail::line_log results_, timings_;
};

}  // namespace crush
