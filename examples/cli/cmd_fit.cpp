// examples/cli/cmd_fit.cpp: the `crush fit` subcommand (placeholder until issue 3 lands).
#include "cli.hpp"

#include <iostream>

namespace crush::cli {

CLI::App* add_fit(CLI::App& root, int& status) {
  CLI::App* sub = root.add_subcommand("fit", "Weibull fit of a strength sample (CSV)");
  sub->callback([&status] {
    std::cerr << "crush fit: not available in this version yet\n";
    status = failure;
  });
  return sub;
}

}  // namespace crush::cli
