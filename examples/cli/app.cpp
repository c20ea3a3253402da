// examples/cli/app.cpp: the crush command line (subcommands fit, pack, test, campaign, calibrate,
// study) and the mapping of errors to exit statuses. Usage errors exit 2 with one line on stderr.
#include "app.hpp"

#include <crush/config.hpp>
#include <crush/core/error.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace crush::cli {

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

std::unique_ptr<CLI::App> make_app(int& status) {
  auto app = std::make_unique<CLI::App>(
      "crush: bonded-particle breakage statistics (agglomerates, diametral compression "
      "tests, Monte Carlo campaigns, Weibull fits, calibration)",
      "crush");
  app->set_version_flag("--version", std::string("crush ") + crush::version_string);
  app->require_subcommand(1);
  app->fallthrough(false);
  add_fit(*app, status);
  add_pack(*app, status);
  add_test(*app, status);
  add_campaign(*app, status);
  add_calibrate(*app, status);
  add_study(*app, status);
  return app;
}

int parse_and_run(CLI::App& app, int argc, const char* const* argv, const int& status, std::ostream& out,
                  std::ostream& err) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e, out, err);
  } catch (const CLI::ParseError& e) {
    // Something not understood is named first: it is the likely cause of any other complaint
    // (a required option "missing" because its name was mistyped).
    if (has_extras(app)) {
      err << describe_extras(app) << '\n';
    } else if (app.get_subcommands().empty() && dynamic_cast<const CLI::RequiredError*>(&e)) {
      err << "crush: a subcommand is required: fit, pack, test, campaign, calibrate or study "
             "(run 'crush --help')\n";
    } else {
      err << "crush: " << one_line(e.what()) << '\n';
    }
    return usage;
  } catch (const usage_error& e) {
    err << "crush: " << one_line(e.what()) << '\n';
    return usage;
  } catch (const crush::invalid_argument& e) {
    err << "crush: " << one_line(e.what()) << '\n';
    return usage;
  } catch (const crush::input_error& e) {
    err << "crush: " << one_line(e.what()) << '\n';
    return bad_data;
  } catch (const std::exception& e) {
    err << "crush: error: " << one_line(e.what()) << '\n';
    return failure;
  }
  return status;
}

}  // namespace crush::cli
