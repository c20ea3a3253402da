// Numerical extremes (docs/reliability.md): strengths without scatter and with ten times the
// mean, every bond a flaw, grains of one and two sub-spheres, 20 000 sub-spheres, stiffness and
// strength from 1e-6 to 1e6 of the defaults. Each test states the behaviour it expects and why.
#include "../engine/engine_fixtures.hpp"

#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/fixture/configured_test.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/solve/fire.hpp>
#include <crush/solve/time_step.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

using namespace crush;

namespace {

template <class T>
using yade_scene = scene<T, yade_features, yade_cohesive<T>, tension_or_shear>;

test_options<double> quick(double strain = 0.05) {
  test_options<double> o;
  o.velocity = 0.05;  // fast: a few thousand steps on the small grains
  o.max_strain = strain;
  return o;
}

// The paper's mean cohesion.
constexpr double av = 500e3;  // Pa

}  // namespace

TEST_CASE("extremes: SD/Av = 0 is the constant law", "[reliability][extremes]") {
  // SD/Av = 0 cannot be a rectified normal (sd must be > 0: an error naming it); it is the
  // constant law: every bond C min(R1,R2)^2 whatever the stream, so the test result does not
  // depend on the seed at all (bit for bit). A rectified normal with sd = 1e-9 Av is that limit:
  // no flaw (Phi(-1e9) = 0) and every draw within 8.3 sd of the mean (uniform01 lies in
  // [2^-54, 1 - 2^-54], Phi^-1(2^-54) = -8.25).
  const auto g = test::small_grain<double>();
  CHECK_THROWS_WITH(rectified_normal<double>(av, 0.0), Catch::Matchers::Contains("standard deviation"));
  const constant<double> c(av);
  auto e1 = make_stream(1, 0), e2 = make_stream(2, 0);
  const auto s1 = sample_bond_strengths(g, c, c, e1);
  const auto s2 = sample_bond_strengths(g, c, c, e2);
  CHECK(s1.normal == s2.normal);
  for (std::size_t b = 0; b < g.bond_count(); ++b)
    CHECK(s1.normal[b] == av * yade_bond_area(g.radii[g.bonds[b].i], g.radii[g.bonds[b].j]));
  const diametral_test<yade_scene<double>> t(g, {}, quick());
  const auto r1 = t.run(s1), r2 = t.run(s2);
  CHECK(r1.peak_force == r2.peak_force);
  CHECK(r1.bonds_broken == r2.bonds_broken);
  CHECK(r1.peak_force > 0);

  const rectified_normal<double> narrow(av, 1e-9 * av);
  CHECK(flaw_probability(narrow) == 0.0);
  auto e3 = make_stream(3, 0);
  for (int k = 0; k < 20000; ++k) {
    const double x = narrow.sample(e3);
    REQUIRE(std::abs(x - av) <= 8.3e-9 * av);
  }
}

TEST_CASE("extremes: SD/Av = 10", "[reliability][extremes]") {
  // N(Av, 10 Av) rectified: flaws with probability Phi(-0.1) = 0.460172; mean of the law
  // mu Phi(0.1) + sigma phi(0.1) = Av (0.539828 + 10 x 0.396953) = 4.509 Av. Measured on 40 000
  // draws: the flaw fraction within 5 binomial standard errors (5 sqrt(p(1-p)/n) = 0.0125).
  // A test then has 1 - (1 - 0.46)^2 = 71 % of its bonds with a zero normal or shear strength;
  // with break_flaws_at_onset every one of them breaks at the first step, so at least that many
  // bonds break, and the result is a finite strength sigma = F/d^2.
  const rectified_normal<double> wide(av, 10 * av);
  CHECK(flaw_probability(wide) == Approx(0.460172).epsilon(1e-5));
  CHECK(mean(wide) == Approx(4.50936 * av).epsilon(1e-5));
  auto e = make_stream(4, 0);
  const int n = 40000;
  int zeros = 0;
  for (int k = 0; k < n; ++k) zeros += wide.sample(e) == 0.0;
  CHECK(std::abs(zeros / double(n) - 0.460172) < 5 * std::sqrt(0.460172 * 0.539828 / n));

  const auto g = test::small_grain<double>();
  auto es = make_stream(5, 0);
  const auto st = sample_bond_strengths(g, wide, wide, es);
  std::size_t flaws = 0;
  for (std::size_t b = 0; b < g.bond_count(); ++b) flaws += st.normal[b] == 0 || st.shear[b] == 0;
  auto o = quick();
  o.break_flaws_at_onset = true;
  const diametral_test<yade_scene<double>> t(g, {}, o);
  const auto r = t.run(st);
  CHECK(r.bonds_broken >= flaws);
  CHECK(std::isfinite(r.sigma));
  CHECK(r.sigma == Approx(r.peak_force / (r.diameter * r.diameter)));
}

TEST_CASE("extremes: every bond a flaw", "[reliability][extremes]") {
  // All strengths 0. With break_flaws_at_onset every bond breaks before the first step: the grain
  // is a heap of unbonded sub-spheres, every one a fragment, and the test measures only its
  // frictional contacts (a finite force, no NaN). Under the explicit dynamics alone (YADE's way)
  // a flaw breaks at its first tension or shear: each bond that breaks is counted once and the
  // count never exceeds the bonds there are.
  const auto g = test::small_grain<double>();
  const auto zero = test::uniform_strengths(g.bond_count(), 0.0, 0.0);
  auto o = quick();
  o.break_flaws_at_onset = true;
  const auto r = diametral_test<yade_scene<double>>(g, {}, o).run(zero);
  CHECK(r.bonds_broken == r.bonds_initial);
  CHECK(r.fragments == g.size());
  CHECK(std::isfinite(r.peak_force));
  CHECK(r.peak_force >= 0);
  const auto d = diametral_test<yade_scene<double>>(g, {}, quick()).run(zero);
  CHECK(d.bonds_broken > 0);
  CHECK(d.bonds_broken <= d.bonds_initial);
  CHECK(d.bonds_broken == d.bonds_broken_tension + d.bonds_broken_shear);
  CHECK(std::isfinite(d.peak_force));
}

TEST_CASE("extremes: grains of one and two sub-spheres", "[reliability][extremes]") {
  // Defined results, not errors: a sphere between rigid-ish platens is two platen springs in
  // series, kp = 2 Ep Es R / (Ep + Es) each (YADE's wall rule), k = kp / 2; two spheres bonded
  // along the loading axis add the bond kn = E R (YADE, equal spheres): 1/k = 2/kp + 1/kn. No
  // bond is in tension or shear, so none breaks (a flaw too, unless broken at the onset, and then
  // the contact that replaces it has the same kn): the test runs to the displacement cap u_c.
  // FIRE is in equilibrium at every load step, to its tolerance 1e-3 x max(E R increment, F) on
  // each sphere's net force; the top force differs from k u by at most half a sphere's residual:
  // 5e-4 relative. The explicit run overshoots k u_c by the oscillation the platen starts: the
  // sphere leaves rest while its steady speed is v/2, amplitude (v/2)/omega, omega = sqrt(2 kp/m),
  // a force error of kp (v/2)/omega, plus one step of travel k v dt.
  const double r = 3e-5, e = 100e6, ep = 1e12;
  const double kp = 2 * ep * e * r / (ep + e);
  const double cap = 0.05;
  agglomerate<double> one;
  one.centres = {vec3<double>::Zero()};
  one.radii = {r};
  const auto two = test::bonded_pair<double>(r);
  fire_relaxation f;
  auto o = quick(cap);
  for (int n : {1, 2}) {
    const agglomerate<double>& g = n == 1 ? one : two;
    const double k = n == 1 ? kp / 2 : 1 / (2 / kp + 1 / (e * r));
    const double d = 2 * r * n;
    for (double strength : {1.0, 0.0}) {
      const auto st = test::uniform_strengths(g.bond_count(), strength, strength);
      const auto q = diametral_test<yade_scene<double>, fire_relaxation>(g, {}, o, f).run(st);
      INFO(n << " sub-sphere(s), strength " << strength);
      CHECK(q.reason == stop_reason::displacement_cap);
      CHECK(q.diameter == Approx(d));
      CHECK(q.peak_force == Approx(k * q.final_displacement).epsilon(5e-4));
      CHECK(q.final_displacement == Approx(cap * d).epsilon(1e-9));
      const diametral_test<yade_scene<double>> x(g, {}, o);
      const auto p = x.run(st);
      CHECK(p.reason == stop_reason::displacement_cap);
      if (n == 1) {
        const double m = 4.0 / 3 * std::numbers::pi * 2650 * r * r * r;
        const double bound = kp * (o.velocity / 2) / std::sqrt(2 * kp / m) + k * o.velocity * x.time_step();
        CHECK(p.peak_force >= k * cap * d * (1 - 1e-12));
        CHECK(p.peak_force - k * cap * d <= bound);
      } else {
        CHECK(p.peak_force == Approx(k * cap * d).epsilon(0.01));
      }
      CHECK(p.bonds_broken == 0);
    }
  }
}

TEST_CASE("extremes: 20 000 sub-spheres", "[reliability][extremes][large]") {
  // The paper's largest particle has 3000 sub-spheres; 20 000 must pack (no overlap, inside),
  // bond, and run: 300 leapfrog steps at dt = 0.5 x P-wave (the default) with strong bonds.
  // 300 steps at 0.05 m/s move the platen by 300 v dt = 3.5e-10 m, far below any bond's breaking
  // stretch: every bond holds, forces stay finite, and no sub-sphere moves more than a radius
  // (an instability would grow without bound). The scene is driven directly: the fixture's
  // stability limit (120 Lanczos iterations, fully reorthogonalised, on 120 000 degrees of
  // freedom) alone takes 7 s here (measured), which is not this test's subject. Under sanitizers:
  // 2000 sub-spheres and 50 steps.
#ifdef CRUSH_SANITIZED
  const std::size_t n = 2000;
  const int steps = 50;
#else
  const std::size_t n = 20000;
  const int steps = 300;
#endif
  packing_options<double> po;
  po.count = n;
  po.radius = 0.3e-3 * std::cbrt(0.5 / static_cast<double>(n));  // solid fraction 0.5
  auto p = pack(sphere_shape<double>(0.6e-3), po);
  CHECK(p.report.n_spheres == n);
  CHECK(p.report.max_overlap < 0);
  CHECK(p.report.min_clearance > 0);
  auto& g = p.grain;
  detect_bonds(g, bond_rule<double>::interaction_factor(1.1));
  CHECK(g.coordination() > 4);
  yade_scene<double> s(g, test::uniform_strengths(g.bond_count(), 1.0, 1.0), {});
  const double dt = 0.5 * p_wave_time_step(g.radii, 100e6, 2650.0);
  s.set_top_velocity(-0.05);
  leapfrog<cundall_damping> lf;
  lf.start(s, dt);
  for (int k = 0; k < steps; ++k) lf.step(s, dt);
  CHECK(std::isfinite(s.force_top()));
  CHECK(std::isfinite(s.force_bottom()));
  CHECK(s.force_top() >= 0);
  CHECK(s.bonds_intact() == g.bond_count());
  double biggest = 0;
  for (const auto& u : s.particles().u) biggest = std::max(biggest, u.norm());
  CHECK(biggest < po.radius);
  CHECK(s.top_offset() == Approx(-0.05 * dt * steps).epsilon(1e-12));
}

TEST_CASE("extremes: stiffness and strength scaled together by 2^-20 and 2^20", "[reliability][extremes][scaling]") {
  // Dimensional analysis of the explicit test: scale E (spheres and platens) and the strengths by
  // s, and the platen speed by sqrt(s). Then kn, ks ~ s, forces at a displacement ~ s, dt ~
  // s^-1/2 (P-wave), accelerations f/m ~ s, velocities a dt ~ s^1/2, displacements v dt ~ 1:
  // the same trajectory, forces times s, every break at the same step. With s a power of two
  // every product and quotient scales exactly in binary floating point (and sqrt(2^20) = 2^10
  // exactly), so the results must agree bit for bit: peak(s) = s peak(1), same displacement at
  // the peak, same steps and breaks, dt(s) = dt(1) / 2^10, the stability limit likewise. FIRE
  // follows the same argument (its tolerance is relative to E R increment; its steps are dt0 and
  // the stability limit): the same numbers.
  const auto g = test::small_grain<double>();
  auto e = make_stream(6, 0);
  const rectified_normal<double> law(av, 700e3);
  const auto st = sample_bond_strengths(g, law, law, e);
  auto run = [&](double s, double root_s, bool fire) {
    yade_scene<double>::parameters p;
    p.spheres.young *= s;
    p.platen_young *= s;
    bond_strengths<double> ss = st;
    for (auto& v : ss.normal) v *= s;
    for (auto& v : ss.shear) v *= s;
    auto o = quick();
    o.velocity *= root_s;
    if (fire) {
      fire_relaxation f;
      f.options.increment_strain = 1e-4;
      o.max_strain = 0.02;
      const diametral_test<yade_scene<double>, fire_relaxation> t(g, p, o, f);
      return std::pair{t.run(ss), std::pair{t.time_step(), t.stability_limit_seconds()}};
    }
    const diametral_test<yade_scene<double>> t(g, p, o);
    return std::pair{t.run(ss), std::pair{t.time_step(), t.stability_limit_seconds()}};
  };
  for (bool fire : {false, true}) {
    const auto [ref, ref_dt] = run(1, 1, fire);
    REQUIRE(ref.bonds_broken > 0);  // the scaling is tested through breaks, not only elastically
    for (int k : {-20, 20}) {
      const double s = std::ldexp(1.0, k), root_s = std::ldexp(1.0, k / 2);
      const auto [r, dt] = run(s, root_s, fire);
      INFO((fire ? "FIRE" : "leapfrog") << ", s = 2^" << k);
      CHECK(r.peak_force == s * ref.peak_force);
      CHECK(r.displacement_at_peak == ref.displacement_at_peak);
      CHECK(r.steps == ref.steps);
      CHECK(r.bonds_broken_tension == ref.bonds_broken_tension);
      CHECK(r.bonds_broken_shear == ref.bonds_broken_shear);
      CHECK(dt.first == ref_dt.first / root_s);
      CHECK(dt.second == ref_dt.second / root_s);
    }
  }
}

TEST_CASE("extremes: Young's modulus from 1e-6 to 1e6 of the default", "[reliability][extremes][scaling]") {
  // An elastic test (bonds that cannot break) at E s, platen speed v sqrt(s): by the argument
  // above the trajectory is the same and every force is s times the reference. With decimal s
  // the products round differently, so the agreement is to rounding: each step perturbs the
  // state by ~eps relative, and the linear elastic dynamics (damped, no breaks) does not amplify
  // it: the peak agrees to 1e-9 relative after ~1000 steps (1e3 x 1.1e-16 x a margin of 1e4 for
  // contacts that switch on within a step of each other); the time step scales as s^-1/2.
  const auto g = test::small_grain<double>();
  const double huge = std::numeric_limits<double>::max() / 16;
  auto run = [&](double s) {
    yade_scene<double>::parameters p;
    p.spheres.young *= s;
    p.platen_young *= s;
    auto o = quick(0.02);
    o.velocity *= std::sqrt(s);
    o.stop_drop = 0;
    const diametral_test<yade_scene<double>> t(g, p, o);
    return std::pair{t.run(test::uniform_strengths(g.bond_count(), huge, huge)), t.time_step()};
  };
  const auto [ref, ref_dt] = run(1);
  for (double s : {1e-6, 1e-3, 1e3, 1e6}) {
    const auto [r, dt] = run(s);
    INFO("E x " << s);
    CHECK(r.peak_force / s == Approx(ref.peak_force).epsilon(1e-9));
    CHECK(r.steps == ref.steps);
    CHECK(dt * std::sqrt(s) == Approx(ref_dt).epsilon(1e-15));
  }
}

TEST_CASE("extremes: bond strengths from 1e-6 to 1e6 of the default", "[reliability][extremes][scaling]") {
  // Strengths alone (E fixed). x 1e6 of a law without flaws (truncated normal): no bond force
  // comes near C min(R1,R2)^2 before the displacement cap, so no criterion ever says "break"
  // and the test is the elastic one bit for bit (strengths enter only the criterion). (A
  // rectified normal keeps its flaws at any scale: 0 x 1e6 = 0.)
  // x 2^-20 (1e-6): with E fixed, strengths s C are exactly the test at E / s and strengths C
  // with the platen speed / sqrt(s) (the joint scaling above, applied with 1/s): forces s times
  // those, the same displacements, bit for bit. "Strength x 1e-6" and "stiffness x 1e6" are one
  // experiment. (That the peak is then proportional to the strength, as for a rate-independent
  // linear law, holds only in the small-strain limit, and even there two strength scales compare
  // as two samples: FIRE's equilibria, converged to 1e-3, decide which of two nearly equal bonds
  // breaks first. Measured with FIRE at 2^-20 and 2^-17: 10-40 % apart. Not a test.)
  const auto g = test::small_grain<double>();
  auto scaled = [&](const bond_strengths<double>& st, double s) {
    bond_strengths<double> x = st;
    for (auto& v : x.normal) v *= s;
    for (auto& v : x.shear) v *= s;
    return x;
  };
  auto e = make_stream(7, 0);
  const truncated_normal<double> no_flaws(av, 700e3);
  const auto sound = sample_bond_strengths(g, no_flaws, no_flaws, e);
  auto o = quick(0.02);
  o.stop_drop = 0;
  const diametral_test<yade_scene<double>> t(g, {}, o);
  const double huge = std::numeric_limits<double>::max() / 16;
  const auto strong = t.run(scaled(sound, 1e6));
  const auto elastic = t.run(test::uniform_strengths(g.bond_count(), huge, huge));
  CHECK(strong.bonds_broken == 0);
  CHECK(strong.peak_force == elastic.peak_force);
  CHECK(strong.steps == elastic.steps);

  const rectified_normal<double> law(av, 700e3);
  const auto paper = sample_bond_strengths(g, law, law, e);
  const double s = std::ldexp(1.0, -20);
  const auto weak = t.run(scaled(paper, s));
  yade_scene<double>::parameters stiff;
  stiff.spheres.young /= s;
  stiff.platen_young /= s;
  auto fast = o;
  fast.velocity /= std::sqrt(s);
  const auto hard = diametral_test<yade_scene<double>>(g, stiff, fast).run(paper);
  REQUIRE(weak.bonds_broken > 0);
  CHECK(weak.peak_force == s * hard.peak_force);
  CHECK(weak.displacement_at_peak == hard.displacement_at_peak);
  CHECK(weak.bonds_broken == hard.bonds_broken);
  CHECK(weak.steps == hard.steps);
}
