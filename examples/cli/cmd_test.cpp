// examples/cli/cmd_test.cpp: the `crush test` subcommand (placeholder until issue 5 lands).
#include "cli.hpp"

#include <iostream>

namespace crush::cli {

CLI::App* add_test(CLI::App& root, int& status) {
  CLI::App* sub = root.add_subcommand("test", "One virtual diametral compression test");
  sub->callback([&status] {
    std::cerr << "crush test: not available in this version yet\n";
    status = failure;
  });
  return sub;
}

}  // namespace crush::cli
