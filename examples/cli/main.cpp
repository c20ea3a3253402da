// examples/cli/main.cpp: the `crush` command-line program: subcommands fit, pack, test,
// campaign, calibrate and study (built by make_app, examples/cli/app.cpp). Usage errors exit
// with status 2 and one line on stderr.
#include "app.hpp"

#include <iostream>

int main(int argc, char** argv) {
  int status = crush::cli::success;
  const auto app = crush::cli::make_app(status);
  return crush::cli::parse_and_run(*app, argc, argv, status, std::cout, std::cerr);
}
