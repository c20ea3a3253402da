// fuzz/fuzz_cli.cpp: the crush program's option parsing on arbitrary argument vectors: the
// CLI::App that main() builds (make_app, examples/cli/app.cpp) with every subcommand's callback
// removed, so that parsing runs (types, IsMember checks, required / needs / excludes, help,
// version, the error messages of parse_and_run) and no command does. Input: the arguments after
// "crush", one per line. Contract: exit status 0 (help, version, a successful parse) or 2 (a
// usage error) with at most one line on stderr; nothing else escapes.
#include "fuzz_common.hpp"

#include "../examples/cli/app.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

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
  for (CLI::App* sub : app->get_subcommands([](CLI::App*) { return true; })) sub->callback(std::function<void()>{});
  std::ostringstream out, err;
  const int rc = crush::cli::parse_and_run(*app, static_cast<int>(argv.size()), argv.data(), status, out, err);
  crush::fuzz::require(rc == crush::cli::success || rc == crush::cli::usage, "parse: exit status other than 0 or 2");
  const std::string e = err.str();
  if (rc == crush::cli::usage) {
    crush::fuzz::require(!e.empty() && e.back() == '\n' && std::count(e.begin(), e.end(), '\n') == 1,
                         "usage error: not exactly one line on stderr");
  }
  return 0;
}
