// examples/cli/test_runner_impl.hpp: the definition of run_recorded_test, included by the two
// files that instantiate it (one per scalar type, compiled in parallel).
#pragma once

#include "test_runner.hpp"

#include <algorithm>

namespace crush::cli {

template <std::floating_point T>
test_result<T> run_recorded_test(const agglomerate<T>& grain, const bond_strengths<T>& strengths,
                                 const test_setup<T>& setup, test_recorders<T>& rec, T& dt_out, T& limit_out) {
  const configured_test<T> test(grain, setup);
  dt_out = test.time_step();
  limit_out = test.stability_limit();
  rec.grain = &grain;
  if (rec.want_curve && rec.curve_every == 0 && (setup.integrator == integrator_kind::fire || setup.integrator == integrator_kind::event)) {
    rec.curve_every = 1;  // quasi-static: every load step (event: every equilibrium state)
  } else if (rec.want_curve && rec.curve_every == 0) {
    const T cap_time = setup.test.max_strain * test.diameter() / setup.test.velocity;
    rec.curve_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(cap_time / test.time_step() / T(4000)));
  }
  rec.curve.every = std::max<std::uint64_t>(1, rec.curve_every);
  return test.run(strengths, rec);
}

}  // namespace crush::cli
