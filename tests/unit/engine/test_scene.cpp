// Scene-level analytic checks: a chain's stiffness, frictionless platens, moments, other laws,
// stability limits, compile-time features.
#include "engine_fixtures.hpp"

#include <crush/contact/hertz_mindlin.hpp>
#include <crush/contact/parallel_bond.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/solve/scene.hpp>
#include <crush/solve/time_step.hpp>

#include <catch2/catch.hpp>

#include <numbers>

using namespace crush;

TEST_CASE("a chain between rigid platens has the stiffness of springs in series", "[engine][scene]") {
  // n spheres, n-1 bonds of kn = E r, two platen contacts of 2 E r (rigid platens, YADE wall
  // rule): 1/k = 2/(2 E r) + (n-1)/(E r) = n/(E r).
  const double r = 3e-5, e = 100e6;
  const std::size_t n = 5;
  using S = scene<double, minimal_features, yade_cohesive<double>, unbreakable>;
  S::parameters p;
  p.platen_young = std::numeric_limits<double>::infinity();
  const auto g = test::chain<double>(n, r);
  // A slow, heavily damped compression is quasi-static: compare F with k u.
  test_options<double> o;
  o.velocity = 1e-5;
  o.max_strain = 1e-4;  // d = 10 r = 3e-4 m: a cap of 3e-8 m, reached in 3e-3 s
  o.stop_drop = 0;
  diametral_test<S, leapfrog<cundall_damping>> t(g, p, o, leapfrog<cundall_damping>{{0.7}});
  force_curve<double> curve;
  curve.every = 50;
  const auto res = t.run(test::uniform_strengths(g.bond_count(), 1.0, 1.0), observers(curve));
  const double k = e * r / static_cast<double>(n);
  // Fit the slope of the last half of the curve (the start has the transient).
  double sxx = 0, sxy = 0, sx = 0, sy = 0;
  int m = 0;
  for (std::size_t q = curve.points.size() / 2; q < curve.points.size(); ++q) {
    const double x = curve.points[q].displacement, y = curve.points[q].force_top;
    sx += x; sy += y; sxx += x * x; sxy += x * y; ++m;
  }
  const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
  // The loading time (3e-3 s) is ~500 periods of the chain's slowest mode (~6e-6 s): quasi-static
  // to well under 1 %; the two platens carry the same force.
  CHECK(slope == Approx(k).epsilon(0.01));
  CHECK(curve.points.back().force_bottom == Approx(curve.points.back().force_top).epsilon(0.01));
  CHECK(res.reason == stop_reason::displacement_cap);
  CHECK(res.bonds_broken == 0);
}

TEST_CASE("frictionless platens exert only normal force and no torque", "[engine][scene]") {
  const double r = 3e-5;
  using S = scene<double, yade_features, yade_cohesive<double>, unbreakable>;
  agglomerate<double> g;
  g.centres = {vec3<double>(0, 0, 0)};
  g.radii = {r};
  S s(g, bond_strengths<double>{}, {});
  // Press the sphere into both platens and slide and spin it.
  s.set_top_platen(r - 1e-8);
  s.set_bottom_platen(-r + 2e-8);
  s.particles().v[0] = vec3<double>(1e-2, -2e-2, 0);
  s.particles().w[0] = vec3<double>(300, 100, -50);
  for (int k = 0; k < 10; ++k) {
    s.compute_forces(1e-8);
    CHECK(s.particles().f[0].x() == 0.0);
    CHECK(s.particles().f[0].y() == 0.0);
    CHECK(s.particles().torque[0].norm() == 0.0);
    const double kw = 2 * 100e6 * 1e12 * r / (1e12 + 100e6);  // YADE wall: 2 Ep Es R / (Ep + Es)
    CHECK(s.force_top() == Approx(kw * 1e-8));
    CHECK(s.force_bottom() == Approx(kw * 2e-8));
    CHECK(s.particles().f[0].z() == Approx(kw * (2e-8 - 1e-8)));
  }
}

TEST_CASE("bond moments: bending and twisting springs restore a relative rotation", "[engine][scene]") {
  const double r = 3e-5;
  using S = scene<double, scene_features{true, false, false, false}, yade_cohesive<double, true>, unbreakable>;
  S s(test::bonded_pair(r), test::uniform_strengths(1, 1.0, 1.0), {});
  s.set_top_platen(1.0);
  s.set_bottom_platen(-1.0);
  const double ks = 0.25 * 100e6 * r, kr = 2 * ks * r * r;  // YADE: kr = ktw = 2 ks R1 R2
  const double phi = 1e-4;
  // Body 2 turned by +phi about x (bending, the normal is z): torque -kr phi on 2, +kr phi on 1.
  s.particles().q[1] = Eigen::Quaterniond(Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()));
  s.compute_forces(1e-9);
  CHECK(s.particles().torque[1].x() == Approx(-kr * phi).epsilon(1e-6));
  CHECK(s.particles().torque[0].x() == Approx(kr * phi).epsilon(1e-6));
  // About the normal: twist, the same spring constant by default.
  s.particles().q[1] = Eigen::Quaterniond(Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()));
  s.compute_forces(1e-9);
  CHECK(s.particles().torque[1].z() == Approx(-kr * phi).epsilon(1e-6));
  CHECK(s.particles().torque[1].x() == Approx(0.0).margin(1e-12 * kr));
}

TEST_CASE("parallel bond: breaks in tension at sigma_c, carries bending", "[engine][scene]") {
  const double r = 3e-5, c = 2e6;  // cohesion 2 MPa
  using S = scene<double, scene_features{true, false, false, false}, parallel_bond<double>, tension_or_shear>;
  S::parameters p;
  const double an = c * r * r;  // strengths arrive as YADE-area forces; the bond reads C back
  S s(test::bonded_pair(r), test::uniform_strengths(1, an, 10 * an), p);
  s.set_top_platen(1.0);
  s.set_bottom_platen(-1.0);
  const double area = std::numbers::pi * r * r, kbar = 100e6 / (2 * r);
  const double delta_break = c / kbar;  // sigma = kbar delta reaches sigma_c
  bool broke = false;
  for (int k = 1; k <= 400 && !broke; ++k) {
    const double delta = 1.5 * delta_break * k / 400;
    s.particles().u[1].z() = delta;
    s.compute_forces(1e-9);
    if (s.bonds_intact() == 0) {
      broke = true;
      CHECK(kbar * delta >= c);
      CHECK(kbar * (1.5 * delta_break * (k - 1) / 400) < c);
      CHECK(s.new_breaks()[0].mode == failure_mode::tension);
    } else {
      CHECK(s.particles().f[1].z() == Approx(-kbar * area * delta).epsilon(1e-6));
    }
  }
  CHECK(broke);
}

TEST_CASE("Hertz-Mindlin: Fn = 4/3 E* sqrt(R*) d^1.5", "[engine][scene]") {
  using L = hertz_mindlin<double>;
  const double r = 3e-5, e = 100e6;
  material<double> m;
  m.young = e;
  const L::params_type p;
  const auto c = L::make_contact(m, r, m, r, p);
  const double v = p.poisson_ratio;
  CHECK(c.e_star == Approx(e / (2 * (1 - v * v))));
  CHECK(c.r_star == Approx(r / 2));
  pair_kinematics<double> k{};
  const double delta = 1e-7;
  k.d = vec3<double>(0, 0, 2 * r - delta);
  k.v1 = k.v2 = k.w1 = k.w2 = vec3<double>::Zero();
  k.r1 = k.r2 = r;
  auto s = L::make_state(k);
  const auto out = L::step(p, c, s, k, 1e-9);
  CHECK(out.force1.z() == Approx(-4.0 / 3.0 * c.e_star * std::sqrt(c.r_star) * std::pow(delta, 1.5)));
  k.d.z() = 2 * r + 1e-12;
  CHECK(L::step(p, c, s, k, 1e-9).remove);
}

TEST_CASE("the stability limit is 2/omega_max of the linearised scene", "[engine][scene][stability]") {
  const double r = 3e-5;
  using S = scene<double, minimal_features, yade_cohesive<double>, unbreakable>;
  S s(test::bonded_pair(r), test::uniform_strengths(1, 1.0, 1.0), {});
  s.set_top_platen(1.0);
  s.set_bottom_platen(-1.0);
  // One bond: the stretching mode has omega^2 = 2 kn / m (the transverse ones 2 ks / m).
  const double m = s.particles().mass[0], kn = 100e6 * r;
  CHECK(max_squared_frequency(s, 0.0) == Approx(2 * kn / m).epsilon(1e-10));

  // Undamped leapfrog on that pair: bounded just below the limit, growing just above it.
  const double limit = 2 / std::sqrt(2 * kn / m);
  for (const double factor : {0.99, 1.01}) {
    S t(test::bonded_pair(r), test::uniform_strengths(1, 1.0, 1.0), {});
    t.set_top_platen(1.0);
    t.set_bottom_platen(-1.0);
    t.particles().u[1].z() = 1e-9;
    leapfrog<no_damping> lf;
    double biggest = 0;
    for (int k = 0; k < 3000; ++k) {
      lf.step(t, factor * limit);
      biggest = std::max(biggest, std::abs(t.particles().separation(0, 1).z() - 2 * r));
    }
    if (factor < 1) CHECK(biggest < 1e-7);   // leapfrog amplitude stays O(1e-9 / sqrt(1 - (w dt/2)^2))
    else CHECK(biggest > 1e-3);              // |growth factor| ~ 1.15 per step: 1e-9 x 1.15^3000
  }
}

TEST_CASE("a time step above the stability limit is refused, just below it accepted", "[engine][scene][stability]") {
  const double r = 3e-5;
  using S = scene<double, yade_features, yade_cohesive<double>, tension_or_shear>;
  const auto g = test::cubic_block<double>(3, 3, 3, r);
  diametral_test<S> probe(g, {});
  const double limit = probe.stability_limit_seconds();
  CHECK(limit > probe.time_step());  // the default 0.5 PWave is stable
  test_options<double> o;
  o.dt = 0.99 * limit;
  CHECK_NOTHROW(diametral_test<S>(g, {}, o));
  o.dt = 1.01 * limit;
  CHECK_THROWS_AS(diametral_test<S>(g, {}, o), invalid_argument);
  CHECK_THROWS_WITH(diametral_test<S>(g, {}, o), Catch::Matchers::Contains("exceeds the stability limit"));
}

namespace {
template <class P>
concept has_spin = requires(P p) { p.w[0]; };
}  // namespace

TEST_CASE("a feature that is off has no state", "[engine][scene][features]") {
  static_assert(sizeof(particle_state<double, false>) < sizeof(particle_state<double, true>));
  static_assert(!has_spin<particle_state<double, false>> && has_spin<particle_state<double, true>>);
  using S0 = scene<double, minimal_features, yade_cohesive<double>, tension_or_shear>;
  using S1 = scene<double, yade_features, yade_cohesive<double>, tension_or_shear>;
  static_assert(sizeof(S0) < sizeof(S1));
  SUCCEED();
}

TEST_CASE("update_neighbors_for: a copy moved to u sees what a rebuild of its own list would see",
          "[engine][scene][neighbors]") {
  // FIRE's committed history evaluates copies of the last equilibrium moved to trial positions;
  // the candidate list of unbonded contacts is made valid in the equilibrium
  // (update_neighbors_for) so that the copies do not rebuild it each time. The two ways must give
  // the same forces to the bit, also for a contact that one trial parts beyond the skin and a
  // later trial closes again: it keeps the equilibrium's shear history, as a rebuild from the
  // equilibrium's own list keeps it (without keep-touching it would restart with none). Two
  // layouts: the kept pair sorts before the trial's new pair (merged inside the list) and after
  // it (merged at the tail).
  const double r = 3e-5, dt = 1e-8;
  using S = scene<double, yade_features, yade_cohesive<double>, unbreakable>;
  // Spheres a and b overlap by 0.1 um (b slides on a: a shear history); c is 2 r from a (skin
  // 0.3 r). The trial parts a and b (3 r apart, beyond 2 r + skin) and brings c into touch with a:
  // both lists are rebuilt. Then a trial back at the start: a and b touch again.
  auto check = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    agglomerate<double> g;  // no bonds
    g.centres.resize(3);
    g.centres[a] = vec3<double>::Zero();
    g.centres[b] = vec3<double>(2 * r - 1e-7, 0, 0);
    g.centres[c] = vec3<double>(0, 4 * r, 0);
    g.radii = {r, r, r};
    S base(g, bond_strengths<double>{}, {});
    base.set_top_platen(1.0);  // far away: no platen contact
    base.set_bottom_platen(-1.0);
    base.particles().v[b] = vec3<double>(0, 1e-3, 0);
    for (int k = 0; k < 5; ++k) base.compute_forces(dt);
    REQUIRE(base.contacts_active() == 1);
    REQUIRE(base.particles().f[b].y() != 0.0);  // the shear spring is loaded

    S listed = base;  // the equilibrium whose list update_neighbors_for keeps valid
    auto same_forces = [&](const std::vector<vec3<double>>& u) {
      S x = base;  // the trial rebuilds its own list from the equilibrium's
      x.particles().u = u;
      x.update_neighbors();
      x.compute_forces(dt);
      listed.update_neighbors_for(u);
      S y = listed;
      y.particles().u = u;
      y.compute_forces(dt);  // no update: the list must already be valid at u
      for (std::size_t s = 0; s < 3; ++s) {
        INFO("sphere " << s);
        CHECK(x.particles().f[s] == y.particles().f[s]);
        CHECK(x.particles().torque[s] == y.particles().torque[s]);
      }
      CHECK(x.contacts_active() == y.contacts_active());
      return x.contacts_active();
    };
    std::vector<vec3<double>> parted(3, vec3<double>::Zero());
    parted[b] = vec3<double>(r, 0, 0);
    parted[c] = vec3<double>(0, -2 * r - 5e-8, 0);
    CHECK(same_forces(parted) == 1);
    CHECK(same_forces(std::vector<vec3<double>>(3, vec3<double>::Zero())) == 1);
    CHECK_THROWS_AS(listed.update_neighbors_for(std::vector<vec3<double>>(2)), invalid_argument);
  };
  SECTION("the kept pair (0, 1) before the new pair (0, 2)") { check(0, 1, 2); }
  SECTION("the kept pair (1, 2) after the new pair (0, 1)") { check(1, 2, 0); }
}
