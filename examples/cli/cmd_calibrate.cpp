// examples/cli/cmd_calibrate.cpp: the `crush calibrate` subcommand (placeholder until issue 8 lands).
#include "cli.hpp"

#include <iostream>

namespace crush::cli {

CLI::App* add_calibrate(CLI::App& root, int& status) {
  CLI::App* sub = root.add_subcommand("calibrate", "Find the bond-strength distribution for a target Weibull m and sigma_0");
  sub->callback([&status] {
    std::cerr << "crush calibrate: not available in this version yet\n";
    status = failure;
  });
  return sub;
}

}  // namespace crush::cli
