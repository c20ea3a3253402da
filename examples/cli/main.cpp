// examples/cli/main.cpp: the `crush` command-line program: subcommands fit, pack, test,
// campaign, calibrate and study. Usage errors exit with status 2 and one line on stderr.
#include "cli.hpp"

#include <crush/config.hpp>
#include <crush/core/error.hpp>

#include <cstdio>
#include <iostream>
#include <string>

namespace {

// One line naming what was not understood: an unknown subcommand or an unknown option.
std::string describe_extras(const CLI::App& root) {
  const CLI::App* where = &root;
  for (const CLI::App* sub : root.get_subcommands()) where = sub;
  const std::vector<std::string> rest = where->remaining();
  const std::string first = rest.empty() ? std::string("?") : rest.front();
  const std::string prefix = where == &root ? "crush" : "crush " + where->get_name();
  if (where == &root && (first.empty() || first[0] != '-'))
    return prefix + ": unknown subcommand '" + first + "' (run 'crush --help' for the list)";
  if (!first.empty() && first[0] == '-')
    return prefix + ": unknown option '" + first + "' (run '" + prefix + " --help')";
  return prefix + ": unexpected argument '" + first + "' (run '" + prefix + " --help')";
}

bool has_extras(const CLI::App& root) {
  if (!root.remaining().empty()) return true;
  for (const CLI::App* sub : root.get_subcommands())
    if (!sub->remaining().empty()) return true;
  return false;
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"crush: bonded-particle breakage statistics (agglomerates, diametral compression "
               "tests, Monte Carlo campaigns, Weibull fits, calibration)",
               "crush"};
  app.set_version_flag("--version", std::string("crush ") + crush::version_string);
  app.require_subcommand(1);
  app.fallthrough(false);

  int status = crush::cli::success;
  crush::cli::add_fit(app, status);
  crush::cli::add_pack(app, status);
  crush::cli::add_test(app, status);
  crush::cli::add_campaign(app, status);
  crush::cli::add_calibrate(app, status);
  crush::cli::add_study(app, status);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Something not understood is named first: it is the likely cause of any other complaint
    // (a required option "missing" because its name was mistyped).
    if (has_extras(app)) {
      std::cerr << describe_extras(app) << '\n';
    } else if (app.get_subcommands().empty() && dynamic_cast<const CLI::RequiredError*>(&e)) {
      std::cerr << "crush: a subcommand is required: fit, pack, test, campaign, calibrate or study "
                   "(run 'crush --help')\n";
    } else {
      std::cerr << "crush: " << one_line(e.what()) << '\n';
    }
    return crush::cli::usage;
  } catch (const crush::cli::usage_error& e) {
    std::cerr << "crush: " << one_line(e.what()) << '\n';
    return crush::cli::usage;
  } catch (const crush::invalid_argument& e) {
    std::cerr << "crush: " << one_line(e.what()) << '\n';
    return crush::cli::usage;
  } catch (const crush::input_error& e) {
    std::cerr << "crush: " << one_line(e.what()) << '\n';
    return crush::cli::bad_data;
  } catch (const std::exception& e) {
    std::cerr << "crush: error: " << one_line(e.what()) << '\n';
    return crush::cli::failure;
  }
  return status;
}
