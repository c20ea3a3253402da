// fuzz/fuzz_cli.cpp: the crush program's option parsing on arbitrary argument vectors: the
// CLI::App that main() builds (make_app, examples/cli/app.cpp), stopped once parsing is complete
// so that parsing runs (types, IsMember checks, required / needs / excludes, help, version, the
// error messages of parse_and_run) and no command does. Input: the arguments after "crush", one
// per line. Contract: exit status 0 (help, version, a successful parse) or 2 (a usage error) with
// at most one line on stderr; nothing else escapes.
//
// How it stops: the root's parse-complete callback runs after every check and before any
// subcommand's callback (CLI11 2.1 App::parse: _parse, then run_callback). It throws `parsed`,
// which parse_and_run reports as an error (exit 1) with the sentinel text. The subcommands'
// callbacks are left in place: they own their options' storage (a shared_ptr in the lambda), so
// replacing them, as this harness once did, freed the storage CLI11 then wrote to (use after free).
#include "fuzz_common.hpp"

#include "../examples/cli/app.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

namespace {
struct parsed : std::exception {
  const char* what() const noexcept override { return "fuzz: parsed"; }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"crush"};
  std::string cur;
  for (std::size_t i = 0; i < size && args.size() < 64; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      args.push_back(cur);
      cur.clear();
    } else if (cur.size() < 512) {
      cur += c;
    }
  }
  if (!cur.empty() && args.size() < 64) args.push_back(cur);
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());

  int status = crush::cli::success;
  const auto app = crush::cli::make_app(status);
  app->parse_complete_callback([] { throw parsed{}; });
  std::ostringstream out, err;
  int rc = crush::cli::parse_and_run(*app, static_cast<int>(argv.size()), argv.data(), status, out, err);
  if (rc == crush::cli::failure && err.str() == "crush: error: fuzz: parsed\n") rc = crush::cli::success;
  crush::fuzz::require(rc == crush::cli::success || rc == crush::cli::usage, "parse: exit status other than 0 or 2");
  const std::string e = err.str();
  if (rc == crush::cli::usage) {
    crush::fuzz::require(!e.empty() && e.back() == '\n' && std::count(e.begin(), e.end(), '\n') == 1,
                         "usage error: not exactly one line on stderr");
  }
  return 0;
}
