// examples/cli/cmd_campaign.cpp: `crush campaign`, a Monte Carlo campaign of diametral tests of
// one particle design with its Weibull fit, resumable (docs/campaign.md).
#include "campaign_command.hpp"
#include "cli.hpp"

#include <memory>

namespace crush::cli {

CLI::App* add_campaign(CLI::App& root, int& status) {
  auto cmd = std::make_shared<campaign_command>();
  CLI::App* sub = root.add_subcommand(
      "campaign",
      "Monte Carlo campaign of diametral tests with its Weibull fit (default: the paper's particle, 500 "
      "sub-spheres of radius 0.03 mm in 0.6 mm, bonds N(500 kPa, 700 kPa) rectified at 0)");
  cmd->add_to(sub);
  sub->callback([cmd, sub, &status] {
    cmd->command_line = {"crush", "campaign"};
    for (const std::string& a : sub->remaining()) cmd->command_line.push_back(a);  // (none: extras are errors)
    for (const CLI::Option* o : sub->get_options())
      for (const std::string& v : o->results())
        if (o->get_name() != "--help") cmd->command_line.push_back(o->get_name() + (v.empty() ? "" : " " + v));
    status = cmd->engine.precision == "float" ? run_campaign_command<float>(*cmd) : run_campaign_command<double>(*cmd);
  });
  return sub;
}

}  // namespace crush::cli
