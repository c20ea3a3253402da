// examples/cli/cmd_pack.cpp: the `crush pack` subcommand (placeholder until issue 4 lands).
#include "cli.hpp"

#include <iostream>

namespace crush::cli {

CLI::App* add_pack(CLI::App& root, int& status) {
  CLI::App* sub = root.add_subcommand("pack", "Fill a grain shape with a dense bonded packing of sub-spheres");
  sub->callback([&status] {
    std::cerr << "crush pack: not available in this version yet\n";
    status = failure;
  });
  return sub;
}

}  // namespace crush::cli
