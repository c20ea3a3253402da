// examples/cli/cmd_study.cpp: the `crush study` subcommand (placeholder until issue 8 lands).
#include "cli.hpp"

#include <iostream>

namespace crush::cli {

CLI::App* add_study(CLI::App& root, int& status) {
  CLI::App* sub = root.add_subcommand("study", "The paper's studies and the speed-accuracy study");
  sub->callback([&status] {
    std::cerr << "crush study: not available in this version yet\n";
    status = failure;
  });
  return sub;
}

}  // namespace crush::cli
