// examples/cli/app.hpp: the crush program's command line, built apart from main() so that the
// option-parsing fuzz target (fuzz/fuzz_cli.cpp) parses with exactly the program's CLI::App.
#pragma once

#include "cli.hpp"

#include <iosfwd>
#include <memory>

namespace crush::cli {

/// The root CLI::App with every subcommand and its options. `status` receives the exit status of
/// the subcommand that runs (its callback runs inside CLI::App::parse); it must outlive the App.
std::unique_ptr<CLI::App> make_app(int& status);

/// Parses argv, which runs the chosen subcommand, and maps every exception to the exit status
/// (2 usage, 3 bad input data, 1 any other failure) with exactly one line on `err`; help and
/// version go to `out`. Returns the exit status of the program.
int parse_and_run(CLI::App& app, int argc, const char* const* argv, const int& status, std::ostream& out,
                  std::ostream& err);

}  // namespace crush::cli
