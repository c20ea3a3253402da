// examples/cli/cmd_calibrate.cpp: `crush calibrate`, the bond-strength law (Av, SD) for a target
// Weibull m and sigma_0 by DEM campaigns (docs/calibration.md).
#include "calibrate_command.hpp"
#include "cli.hpp"

#include <memory>

namespace crush::cli {

CLI::App* add_calibrate(CLI::App& root, int& status) {
  auto cmd = std::make_shared<calibrate_command>();
  CLI::App* sub = root.add_subcommand(
      "calibrate",
      "Find the bond-strength distribution N(Av, SD) rectified at 0 for a target Weibull m and sigma_0 "
      "(SD/Av by a root search on common random numbers, Av from the sigma_0 ratio, checked, then verified on "
      "fresh seeds)");
  cmd->add_to(sub);
  sub->callback([cmd, sub, &status] {
    cmd->particle.command_line = {"crush", "calibrate"};
    for (const CLI::Option* o : sub->get_options())
      for (const std::string& v : o->results())
        if (o->get_name() != "--help") cmd->particle.command_line.push_back(o->get_name() + (v.empty() ? "" : " " + v));
    status = cmd->particle.engine.precision == "float" ? run_calibrate_command<float>(*cmd)
                                                       : run_calibrate_command<double>(*cmd);
  });
  return sub;
}

}  // namespace crush::cli
