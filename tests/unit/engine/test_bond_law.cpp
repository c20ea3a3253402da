// The YADE cohesive bond law on hand-made cases with known answers.
#include "engine_fixtures.hpp"

#include <crush/contact/yade_cohesive.hpp>
#include <crush/solve/scene.hpp>

#include <catch2/catch.hpp>

using namespace crush;

namespace {
template <class T, scene_features F = yade_features, class Crit = tension_or_shear>
using yscene = scene<T, F, yade_cohesive<T>, Crit>;
}

TEMPLATE_TEST_CASE("two bonded spheres pulled apart break exactly at the adhesion", "[engine][bond]",
                   float, double) {
  using T = TestType;
  const T r = T(3e-5);
  const auto g = test::bonded_pair(r);
  const T an = T(1e-3);  // N
  yscene<T> s(g, test::uniform_strengths<T>(1, an, T(1)), {});
  s.set_top_platen(T(1));  // platens out of the way: only the bond acts
  s.set_bottom_platen(T(-1));
  const T kn = yade_normal_stiffness(T(100e6), r, T(100e6), r);
  REQUIRE(kn == Approx(T(100e6) * r));  // paper Eq. 5 for equal spheres: kn = E R
  const T delta_break = an / kn;
  // Quasi-static pull: set the separation, zero velocities, evaluate forces.
  const int n = 200;
  for (int k = 1; k <= n; ++k) {
    const T delta = delta_break * T(1.2) * static_cast<T>(k) / T(n);
    s.particles().set_position(1, vec3<T>(0, 0, 2 * r + delta));
    s.compute_forces(T(1e-9));
    if (s.bonds_intact() == 0) {
      // It broke at the first extension whose tension kn delta exceeds an.
      CHECK(kn * delta > an);
      const T previous = delta_break * T(1.2) * static_cast<T>(k - 1) / T(n);
      CHECK(kn * previous <= an * (1 + 8 * std::numeric_limits<T>::epsilon()));
      REQUIRE(s.new_breaks().size() == 1);
      CHECK(s.new_breaks()[0].mode == failure_mode::tension);
      CHECK(s.particles().f[0].norm() == T(0));  // YADE: a bond broken in tension exerts nothing
      return;
    }
    // Intact: the force is the spring force, pulling the spheres together. The extension is a
    // difference of positions of size 2r, so it carries an error of a few ulp(2r).
    const T tol = kn * 4 * std::numeric_limits<T>::epsilon() * 2 * r;
    CHECK(s.particles().f[1].z() == Approx(-kn * delta).margin(tol).epsilon(1e-5));
    CHECK(s.particles().f[0].z() == Approx(kn * delta).margin(tol).epsilon(1e-5));
  }
  FAIL("the bond never broke");
}

TEST_CASE("a flaw bond (zero adhesion) breaks at the first tension", "[engine][bond]") {
  const double r = 3e-5;
  yscene<double> s(test::bonded_pair(r), test::uniform_strengths(1, 0.0, 1.0), {});
  s.set_top_platen(1.0);
  s.set_bottom_platen(-1.0);
  s.particles().u[1].z() = -1e-12;  // compression: holds
  s.compute_forces(1e-9);
  CHECK(s.bonds_intact() == 1);
  s.particles().u[1].z() = 1e-15;  // the least tension: breaks
  s.compute_forces(1e-9);
  CHECK(s.bonds_intact() == 0);
}

TEST_CASE("shear: the incremental spring gives ks u and breaks at a_s + Fn tan(phi)", "[engine][bond]") {
  const double r = 3e-5, as = 2e-4;
  using S = scene<double, minimal_features, yade_cohesive<double>, tension_or_shear>;
  S::parameters p;
  S s(test::bonded_pair(r), test::uniform_strengths(1, 1.0, as), p);
  s.set_top_platen(1.0);
  s.set_bottom_platen(-1.0);
  const double ks = 0.25 * 100e6 * r;  // YADE: ks = poisson kn
  const double dt = 1e-9;
  // Move sphere 1 sideways at constant velocity; the shear increment is v dt per step.
  const double v = 1.0;  // 1 nm per step: ~270 steps to break
  s.particles().v[1] = vec3<double>(v, 0, 0);
  double u = 0;
  int broke_at = -1;
  for (int k = 0; k < 2000 && broke_at < 0; ++k) {
    s.particles().u[1].x() = u;  // x at the force evaluation
    s.compute_forces(dt);
    u += v * dt;
    if (s.bonds_intact() == 0) broke_at = k;
    else {
      // After k+1 increments of v dt (the normal barely turns: the spring is linear in u to 1e-6).
      CHECK(s.particles().f[1].x() == Approx(-ks * v * dt * (k + 1)).epsilon(1e-4));
    }
  }
  REQUIRE(broke_at >= 0);
  // The sideways move u opens the pair by u^2/4r (6e-10 m at the break), a tension of ~2e-6 N
  // that lowers the capacity a_s + Fn tan(phi) by 0.5 %: within the one-increment margin.
  const double expected = as / (ks * v * dt);  // increments needed to exceed a_s
  CHECK(broke_at + 1 == Approx(std::ceil(expected)).margin(1));
  CHECK(s.new_breaks()[0].mode == failure_mode::shear);
}

TEMPLATE_TEST_CASE("bonding is a pure state change: a grain with gaps starts force-free", "[engine][bond]",
                   float, double) {
  using T = TestType;
  const T r = T(3e-5);
  yscene<T> s(test::bonded_pair(r, T(0.05) * r), test::uniform_strengths<T>(1, T(1e-3), T(1e-3)), {});
  s.compute_forces(T(1e-8));
  CHECK(s.particles().f[0].norm() == T(0));
  CHECK(s.particles().f[1].norm() == T(0));
  CHECK(s.particles().v[0].norm() == T(0));
  CHECK(s.bonds_intact() == 1);
}

TEST_CASE("a rigid motion of the whole grain produces no bond force", "[engine][bond]") {
  const double r = 3e-5;
  const auto g = test::cubic_block(3, 3, 3, r);
  using S = scene<double, yade_features, yade_cohesive<double>, unbreakable>;
  S s(g, test::uniform_strengths(g.bond_count(), 1.0, 1.0), {});
  // Spin the block rigidly about a tilted axis through its centre, and translate it.
  vec3<double> centre(2 * r, 2 * r, 2 * r);
  s.set_top_platen(1.0);  // move the platens away
  s.set_bottom_platen(-1.0);
  const vec3<double> omega = vec3<double>(0.3, -0.5, 0.8).normalized() * 1e3;  // rad/s
  const vec3<double> vel(1e-3, -2e-3, 5e-4);
  const double dt = 1e-8;
  auto& p = s.particles();
  for (int step = 0; step < 2000; ++step) {
    for (std::size_t k = 0; k < p.size(); ++k) {
      p.v[k] = vel + omega.cross(p.position(k) - centre);
      p.w[k] = omega;
    }
    s.compute_forces(dt);
    double fmax = 0;
    for (std::size_t k = 0; k < p.size(); ++k) fmax = std::max(fmax, p.f[k].norm());
    // Bond forces stay at roundoff: below 1e-9 of kn r (the force of an overlap of one radius).
    REQUIRE(fmax < 1e-9 * 100e6 * r * r);
    // Exact rigid rotation of positions (Rodrigues) and translation.
    const Eigen::AngleAxisd rot(omega.norm() * dt, omega.normalized());
    for (std::size_t k = 0; k < p.size(); ++k)
      p.set_position(k, centre + rot * (p.position(k) - centre) + vel * dt);
    centre += vel * dt;
  }
}
