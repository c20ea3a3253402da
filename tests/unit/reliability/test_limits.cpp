// Limits of the explicit engine (docs/reliability.md): the time step at 0.99 and 1.01 of the
// stability limit for every integrator, with damping, in float, on a real grain with rotations;
// float against double through the first break; a float platen that must not stall.
// tests/unit/engine/test_scene.cpp has the undamped leapfrog pair and the refusal on a block.
#include "../engine/engine_fixtures.hpp"

#include <crush/fixture/diametral_test.hpp>
#include <crush/solve/integrators.hpp>
#include <crush/solve/scene.hpp>
#include <crush/solve/time_step.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace crush;

namespace {

template <class T>
using pair_scene = scene<T, minimal_features, yade_cohesive<T>, unbreakable>;
template <class T>
using grain_scene = scene<T, yade_features, yade_cohesive<T>, unbreakable>;
template <class T>
using yade_scene = scene<T, yade_features, yade_cohesive<T>, tension_or_shear>;

// Largest |stretch| of the pair over `steps` steps of `I` at dt, from a stretch of 1e-9 m.
template <class T, class I>
T pair_amplitude(I integrator, T dt, int steps) {
  const T r = T(3e-5);
  pair_scene<T> s(test::bonded_pair<T>(r), test::uniform_strengths<T>(1, T(1), T(1)), {});
  s.set_top_platen(T(1));
  s.set_bottom_platen(T(-1));
  s.particles().u[1].z() = T(1e-9);
  integrator.start(s, dt);
  T biggest = 0;
  for (int k = 0; k < steps && biggest < T(1); ++k) {
    integrator.step(s, dt);
    biggest = std::max(biggest, std::abs(s.particles().separation(0, 1).z() - 2 * r));
  }
  return biggest;
}

}  // namespace

TEMPLATE_TEST_CASE("limits: dt at 0.99 and 1.01 of the stability limit, every integrator", "[reliability][limits]",
                   float, double) {
  // The undamped pair: omega^2 = 2 kn / m, limit 2/omega for leapfrog, velocity Verlet and
  // symplectic Euler alike (the same position recurrence x+ - 2x + x- = -(omega dt)^2 x).
  // At omega dt = 1.98 the amplification matrix has |eigenvalues| = 1: the amplitude stays
  // O(1e-9 / sqrt(1 - 0.99^2)) = 7e-9 m; at 2.02 one eigenvalue is -(1.040 + 0.286) = -1.33 per
  // step: 1e-9 m grows past 1e-3 m within 50 steps. Float as double: roundoff 6e-8 relative does
  // not move a threshold 1 % away.
  using T = TestType;
  const T r = T(3e-5);
  pair_scene<T> probe(test::bonded_pair<T>(r), test::uniform_strengths<T>(1, T(1), T(1)), {});
  probe.set_top_platen(T(1));
  probe.set_bottom_platen(T(-1));
  const T limit = stability_limit(probe, leapfrog<no_damping>{}, T(0));
  const T kn = T(100e6) * r, m = probe.particles().mass[0];
  CHECK(limit == Approx(2 / std::sqrt(2 * kn / m)).epsilon(1e-5));
  CHECK(stability_limit(probe, velocity_verlet<no_damping>{}, T(0)) == limit);
  CHECK(stability_limit(probe, symplectic_euler<no_damping>{}, T(0)) == limit);
  CHECK(pair_amplitude<T>(leapfrog<no_damping>{}, T(0.99) * limit, 3000) < T(1e-7));
  CHECK(pair_amplitude<T>(leapfrog<no_damping>{}, T(1.01) * limit, 3000) > T(1e-3));
  CHECK(pair_amplitude<T>(velocity_verlet<no_damping>{}, T(0.99) * limit, 3000) < T(1e-7));
  CHECK(pair_amplitude<T>(velocity_verlet<no_damping>{}, T(1.01) * limit, 3000) > T(1e-3));
  CHECK(pair_amplitude<T>(symplectic_euler<no_damping>{}, T(0.99) * limit, 3000) < T(1e-7));
  CHECK(pair_amplitude<T>(symplectic_euler<no_damping>{}, T(1.01) * limit, 3000) > T(1e-3));
}

TEST_CASE("limits: dt at 0.99 and 1.01 of the damped stability limit", "[reliability][limits]") {
  // Cundall damping scales an acceleration by 1 - lambda sign(a v), by 1 + lambda in the phases
  // where a opposes v, and crush divides the limit by sqrt(1 + lambda). That is the edge: the
  // damped pair stays bounded at 0.99 of it and grows at 1.01 (lambda = 0.2 and 0.7; a scan of
  // the same recurrence finds the first unstable step at 1.005 x this limit for both, and
  // stable islands further on, which is why nothing above the limit is accepted). Every
  // explicit integrator's test refuses 1.01 x the limit and accepts 0.99 x.
  const double r = 3e-5;
  pair_scene<double> probe(test::bonded_pair<double>(r), test::uniform_strengths(1, 1.0, 1.0), {});
  probe.set_top_platen(1.0);
  probe.set_bottom_platen(-1.0);
  const double undamped = stability_limit(probe, leapfrog<no_damping>{}, 0.0);
  for (double lambda : {0.2, 0.7}) {
    const leapfrog<cundall_damping> lf{{lambda}};
    const double limit = stability_limit(probe, lf, 0.0);
    INFO("lambda = " << lambda);
    CHECK(limit == Approx(undamped / std::sqrt(1 + lambda)).epsilon(1e-12));
    CHECK(pair_amplitude<double>(lf, 0.99 * limit, 3000) < 1e-8);
    CHECK(pair_amplitude<double>(lf, 1.01 * limit, 3000) > 1e-3);
  }
  const auto g = test::cubic_block<double>(3, 3, 3, r);
  using S = scene<double, yade_features, yade_cohesive<double>, tension_or_shear>;
  for (double lambda : {0.0, 0.2, 0.7}) {
    const diametral_test<S> t(g, {}, {}, leapfrog<cundall_damping>{{lambda}});
    test_options<double> o;
    o.dt = 0.99 * t.stability_limit_seconds();
    CHECK_NOTHROW(diametral_test<S>(g, {}, o, leapfrog<cundall_damping>{{lambda}}));
    o.dt = 1.01 * t.stability_limit_seconds();
    CHECK_THROWS_AS(diametral_test<S>(g, {}, o, leapfrog<cundall_damping>{{lambda}}), invalid_argument);
    CHECK_THROWS_AS((diametral_test<S, symplectic_euler<cundall_damping>>(g, {}, o, {{lambda}})), invalid_argument);
  }
}

TEMPLATE_TEST_CASE("limits: the Lanczos limit of a real grain is its edge of stability", "[reliability][limits]",
                   float, double) {
  // 60 bonded sub-spheres with rotations (180 + 180 degrees of freedom), platens out of reach:
  // stability_limit estimates omega_max by Lanczos from below. If it were 1 % low, a step at
  // 0.99 of it would be unstable; if 1 % high, 1.01 would be stable. Undamped leapfrog from a
  // 1e-9 m random perturbation (float resolves 4e-12 m of a 6e-5 m centre distance: 0.4 %):
  // the top mode, present in a random start, grows by 1.33 per step at 1.01 (past 1e-6 m within
  // ~25 steps); at 0.99 every mode stays within 1/sqrt(1 - 0.99^2) = 7 x its start (1e-7 m is
  // 100 x; geometric nonlinearity at 1e-7 / 3e-5 is negligible).
  using T = TestType;
  const auto g = test::small_grain<T>();
  auto make = [&] {
    grain_scene<T> s(g, test::uniform_strengths<T>(g.bond_count(), T(1), T(1)), {});
    s.set_top_platen(s.top_platen() + T(1));
    s.set_bottom_platen(s.bottom_platen() - T(1));
    return s;
  };
  const T limit = stability_limit(make(), leapfrog<no_damping>{}, T(0));
  for (const T factor : {T(0.99), T(1.01)}) {
    auto s = make();
    auto e = make_stream(8, 0);
    for (auto& u : s.particles().u)
      for (int k = 0; k < 3; ++k) u[k] = T(1e-9) * (uniform01<T>(e) - T(0.5));
    leapfrog<no_damping> lf;
    T biggest = 0;
    for (int step = 0; step < 1000 && biggest < T(1e-5); ++step) {
      lf.step(s, factor * limit);
      for (const auto& u : s.particles().u) biggest = std::max(biggest, u.template lpNorm<Eigen::Infinity>());
    }
    INFO("dt = " << factor << " x limit " << limit);
    if (factor < 1) CHECK(biggest < T(1e-7));
    else CHECK(biggest > T(1e-6));
  }
}

TEST_CASE("limits: float against double through the first break", "[reliability][limits][float]") {
  // tests/unit/engine/test_diametral.cpp compares the elastic curves. With breaks the runs are
  // chaotic after the first one (DESIGN.md section 3, item 2), so compare up to it: the same
  // bond breaks first, at the same step or the next (float demands are off by ~1e-5 relative;
  // a demand grows by ~1/N of itself per step when the break takes N ~ 1000 steps, so the steps
  // differ only if the crossing falls within 1 % of a step), and the force curves agree before it
  // to 1e-3 of the peak (test_diametral's bound).
  const auto gd = test::small_grain<double>();
  agglomerate<float> gf;
  for (std::size_t i = 0; i < gd.size(); ++i) {
    gf.centres.push_back(gd.centres[i].cast<float>());
    gf.radii.push_back(static_cast<float>(gd.radii[i]));
  }
  gf.bonds = gd.bonds;
  for (double l : gd.bond_length) gf.bond_length.push_back(static_cast<float>(l));
  gf.diameter = static_cast<float>(gd.diameter);
  const double c = 2e-4;  // N: the first bonds break after a few hundred steps
  test_options<double> od;
  od.velocity = 0.05;
  od.max_strain = 0.05;
  test_options<float> of;
  of.velocity = 0.05f;
  of.max_strain = 0.05f;
  break_log<double> ld;
  break_log<float> lf;
  force_curve<double> cd;
  force_curve<float> cf;
  cd.every = cf.every = 1;
  const auto rd = diametral_test<yade_scene<double>>(gd, {}, od).run(test::uniform_strengths(gd.bond_count(), c, c), observers(ld, cd));
  const auto rf = diametral_test<yade_scene<float>>(gf, {}, of).run(test::uniform_strengths(gf.bond_count(), float(c), float(c)), observers(lf, cf));
  REQUIRE(!ld.events.empty());
  REQUIRE(!lf.events.empty());
  CHECK(ld.events.front().bond == lf.events.front().bond);
  const auto sd = ld.events.front().step, sf = lf.events.front().step;
  CHECK((sd == sf || sd + 1 == sf || sf + 1 == sd));
  double worst = 0;
  for (std::size_t k = 0; k < std::min<std::size_t>(std::min(sd, sf), cd.points.size()); ++k)
    worst = std::max(worst, std::abs(cd.points[k].force_top - double(cf.points[k].force_top)));
  CHECK(worst < 1e-3 * rd.peak_force);
  CHECK(std::isfinite(rf.peak_force));
}

TEST_CASE("limits: a float platen never stalls (regression)", "[reliability][limits][float][regression]") {
  // Fixed here (solve/scene.hpp, drift_platens). The platen offset was a plain float sum of
  // v dt per step; once the offset exceeds 2^24 v dt, v dt is below half an ulp of it and
  // rounds away: the platen stopped, the displacement cap was never reached, and a float test
  // with stop_drop = 0 (or a grain that kept its load path) ran forever; before that, steps were
  // rounded to a multiple of an ulp (a platen speed off by up to 25 %). Kahan's compensated sum
  // keeps the offset within an ulp of the exact travel at any step count: 2^25 steps of the
  // paper's 0.1 mm/s x 7.7e-8 s must travel 2^25 v dt to float precision.
  agglomerate<float> g;
  g.centres = {vec3<float>::Zero()};
  g.radii = {3e-5f};
  yade_scene<float> s(g, bond_strengths<float>{}, {});
  s.set_top_velocity(-1e-4f);
  const float dt = 7.7e-8f;
  const std::uint64_t n = std::uint64_t{1} << 25;  // a plain loop: 0.1 s under sanitizers too
  for (std::uint64_t k = 0; k < n; ++k) s.drift_platens(dt);
  const double exact = static_cast<double>(-1e-4f * dt) * static_cast<double>(n);  // the float step n times
  CHECK(std::abs(s.top_offset() - exact) <= 2 * std::numeric_limits<float>::epsilon() * std::abs(exact));
  s.set_top_offset(0.0f);  // a new start forgets the carry
  s.drift_platens(dt);
  CHECK(s.top_offset() == -1e-4f * dt);
}
