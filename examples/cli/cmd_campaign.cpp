// examples/cli/cmd_campaign.cpp: the `crush campaign` subcommand (placeholder until issue 7 lands).
#include "cli.hpp"

#include <iostream>

namespace crush::cli {

CLI::App* add_campaign(CLI::App& root, int& status) {
  CLI::App* sub = root.add_subcommand("campaign", "Monte Carlo campaign of diametral tests with its Weibull fit");
  sub->callback([&status] {
    std::cerr << "crush campaign: not available in this version yet\n";
    status = failure;
  });
  return sub;
}

}  // namespace crush::cli
