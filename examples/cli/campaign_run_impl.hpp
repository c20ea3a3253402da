// examples/cli/campaign_run_impl.hpp: the threaded `crush campaign` for one scalar type; made
// for double and float in campaign_run_double.cpp / campaign_run_float.cpp (compiled in parallel).
#pragma once

#include "campaign_command.hpp"

#include <unistd.h>

namespace crush::cli {

template <std::floating_point T>
int run_campaign_command(const campaign_command& c) {
  const test_setup<T> setup = c.engine.setup<T>();
  const any_distribution<T> law = c.strength.make<T>();
  const particle_design<T> design = c.design<T>();
  const campaign_options opt = c.options();
  campaign_command::install_signal_handlers();
  progress_line<T> progress(std::cerr, ::isatty(2) == 1, c.progress_interval);
  const campaign_result<T> r = run_campaign(design, law, setup, opt, progress);
  return finish_campaign_command(c, r);
}

}  // namespace crush::cli
