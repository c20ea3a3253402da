// Integrators on a bonded pair (a harmonic oscillator): energy conservation, convergence order,
// and YADE's local damping rule.
#include "engine_fixtures.hpp"

#include <crush/solve/integrators.hpp>
#include <crush/solve/scene.hpp>
#include <crush/solve/time_step.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

using namespace crush;

namespace {

using pair_scene = scene<double, minimal_features, yade_cohesive<double>, unbreakable>;
constexpr double r = 3e-5;

pair_scene make_pair() {
  pair_scene s(test::bonded_pair(r), test::uniform_strengths(1, 1.0, 1.0), {});
  s.set_top_platen(1.0);
  s.set_bottom_platen(-1.0);
  return s;
}

// The pair's relative coordinate oscillates with omega^2 = kn / (m/2).
double omega(const pair_scene& s) {
  const double kn = 100e6 * r;
  return std::sqrt(kn / (0.5 * s.particles().mass[0]));
}

// Integrates the pair released at rest from extension A to time t_end; returns the extension
// error against A cos(omega t), relative to A. Starting at rest with a nonzero acceleration makes
// the start matter: leapfrog needs v(-dt/2) = A omega sin(omega dt/2) (relative) to be second
// order, and YADE's way (v(-dt/2) = v(0) = 0) costs one order.
template <class I>
double extension_error(double dt_fraction, bool leapfrog_start) {
  pair_scene s = make_pair();
  const double w = omega(s);
  const double period = 2 * std::numbers::pi / w;
  const double dt = period * dt_fraction;
  const double amplitude = 1e-8;  // m
  s.particles().u[1].z() += amplitude;
  const double v_start = leapfrog_start ? 0.5 * amplitude * w * std::sin(w * 0.5 * dt) : 0.0;
  s.particles().v[1] = vec3<double>(0, 0, v_start);
  s.particles().v[0] = vec3<double>(0, 0, -v_start);
  I integ{};
  integ.start(s, dt);
  // 2.25 periods: the extension crosses zero, where a phase error shows in full.
  const int steps = static_cast<int>(std::lround(2.25 / dt_fraction));
  for (int k = 0; k < steps; ++k) integ.step(s, dt);
  const double t = steps * dt;
  const double ext = s.particles().separation(0, 1).norm() - 2 * r;
  return std::abs(ext - amplitude * std::cos(w * t)) / amplitude;
}

template <class I>
double observed_order(bool leapfrog_start) {
  const double e1 = extension_error<I>(1.0 / 64, leapfrog_start);
  const double e2 = extension_error<I>(1.0 / 128, leapfrog_start);
  const double e3 = extension_error<I>(1.0 / 256, leapfrog_start);
  return 0.5 * (std::log2(e1 / e2) + std::log2(e2 / e3));
}

}  // namespace

TEST_CASE("convergence order of each integrator on a harmonic oscillator", "[engine][integrator]") {
  // Global error of the extension after 2.25 periods: second order for leapfrog (started
  // from v(-dt/2)) and velocity Verlet. Symplectic Euler gives the same positions as leapfrog, but
  // it reads the initial velocity at t = 0, so its positions carry the O(dt) offset of that start.
  // The observed order over dt = T/64..T/256 must be within 0.15 of the theory.
  CHECK(observed_order<leapfrog<no_damping>>(true) == Approx(2.0).margin(0.15));
  CHECK(observed_order<velocity_verlet<no_damping>>(false) == Approx(2.0).margin(0.15));
  CHECK(observed_order<symplectic_euler<no_damping>>(false) == Approx(1.0).margin(0.15));
  // YADE's leapfrog started as YADE starts it (velocity taken as v(-dt/2)) is first order.
  CHECK(observed_order<leapfrog<no_damping>>(false) == Approx(1.0).margin(0.15));
}

TEST_CASE("an undamped oscillator conserves energy to the integrator's order", "[engine][integrator]") {
  // Velocity Verlet conserves a shadow energy: the energy error is bounded, O((omega dt)^2),
  // with no drift. Harmonic oscillator: |E - E0| / E0 <= (omega dt)^2 / 4 (the exact VV bound for
  // H = p^2/2 + w^2 q^2/2 is (w dt)^2/4 / (1 - (w dt)^2/4)).
  for (double fraction : {1.0 / 50, 1.0 / 100}) {
    pair_scene s = make_pair();
    const double w = omega(s);
    const double dt = 2 * std::numbers::pi / w * fraction;
    s.particles().v[1] = vec3<double>(0, 0, 1e-3);
    s.particles().v[0] = vec3<double>(0, 0, -1e-3);
    velocity_verlet<no_damping> vv;
    vv.start(s, dt);
    const double e0 = s.kinetic_energy() + s.elastic_energy();
    double worst = 0, early = 0, late = 0;
    const int steps = 200000;
    for (int k = 0; k < steps; ++k) {
      vv.step(s, dt);
      const double e = s.kinetic_energy() + s.elastic_energy();
      worst = std::max(worst, std::abs(e - e0) / e0);
      if (k < 1000) early += e / 1000;
      if (k >= steps - 1000) late += e / 1000;
    }
    const double wdt2 = (w * dt) * (w * dt);
    // The bound is attained (to 1e-6 relative here): compare with a 1e-4 relative allowance.
    CHECK(worst <= wdt2 / 4 / (1 - wdt2 / 4) * (1 + 1e-4));
    CHECK(worst > 0.1 * wdt2 / 4);             // the bound is tight, not vacuous
    CHECK(std::abs(late - early) / e0 < 1e-3 * wdt2);  // no secular drift
  }
}

TEST_CASE("Cundall damping follows YADE's rule and removes energy", "[engine][integrator]") {
  vec3<double> a(1.0, -2.0, 3.0);
  const vec3<double> v(1.0, 1.0, -1.0);
  detail::damp_midstep(a, v, 0.2, 1e-3);
  // sign(a (v + a dt/2)): +, -, - => factors 0.8, 1.2, 1.2
  CHECK(a.x() == Approx(0.8));
  CHECK(a.y() == Approx(-2.4));
  CHECK(a.z() == Approx(3.6));
  vec3<double> still(1.0, 0.0, 0.0);
  detail::damp_midstep(still, vec3<double>(-0.0005, 0.0, 0.0), 0.2, 1e-3);  // v + a dt/2 = 0
  CHECK(still.x() == Approx(1.0));

  pair_scene s = make_pair();
  const double dt = 2 * std::numbers::pi / omega(s) / 50;
  s.particles().v[1] = vec3<double>(0, 0, 1e-3);
  s.particles().v[0] = vec3<double>(0, 0, -1e-3);
  leapfrog<cundall_damping> lf{cundall_damping{0.2}};
  const double e0 = s.kinetic_energy() + s.elastic_energy();
  for (int k = 0; k < 5000; ++k) lf.step(s, dt);
  CHECK(s.kinetic_energy() + s.elastic_energy() < 1e-6 * e0);
}

TEST_CASE("a spinning bonded pair with moment springs conserves energy (their energy counted)",
          "[engine][integrator][moments]") {
  // Sphere 1 spins about x (bending) and z (twist, the bond axis); without damping velocity Verlet
  // conserves K + E to O((omega dt)^2) (the bound of the oscillator test above: (w dt)^2/4 per
  // mode, 2.5e-3 at dt = 0.05 x 2/omega_max). Fixed here: elastic_energy() left out the bending
  // and twisting springs, so K + E fell by the share of the spin energy they held (order 1).
  constexpr scene_features rot{true, false, false, false};
  using spin_scene = scene<double, rot, yade_cohesive<double, true>, unbreakable>;
  spin_scene s(test::bonded_pair(r), test::uniform_strengths(1, 1.0, 1.0), {});
  s.set_top_platen(1.0);
  s.set_bottom_platen(-1.0);
  s.particles().w[1] = vec3<double>(2.0, 0.0, 3.0);  // rad/s
  velocity_verlet<no_damping> vv;
  const double dt = 0.05 * stability_limit(s, vv, 0.0);
  vv.start(s, dt);
  const double e0 = s.kinetic_energy() + s.elastic_energy();
  INFO("E0 = " << e0 << " J, elastic " << s.elastic_energy() << " J, dt " << dt << " s");
  double worst = 0, most_stored = 0;
  for (int k = 0; k < 4000; ++k) {
    vv.step(s, dt);
    worst = std::max(worst, std::abs(s.kinetic_energy() + s.elastic_energy() - e0) / e0);
    most_stored = std::max(most_stored, s.elastic_energy() / e0);
  }
  CHECK(most_stored > 0.3);  // the springs held a large share of the energy at some time: not vacuous
  INFO("worst relative energy error " << worst << ", largest stored share " << most_stored);
  CHECK(worst < 2.5e-3);
}

TEST_CASE("orientations advance by the exact rotation of w dt, sphere by sphere",
          "[engine][integrator][rotation]") {
  // rotate_orientations runs as a vectorised loop (odd counts leave remainders) and uses the
  // series of Q(|w| dt) up to 1e-2 rad, the exact rotation above. Every sphere must get its
  // own rotation: q_new = Q(|w| dt, w / |w|) q_old, normalised.
  // Tolerance, 16 eps = 3.6e-15 on every component. Series path: the series is exact to < 1e-17
  // (its first omitted term), each component is four products summed and normalised (a few eps),
  // the reference (Eigen's AngleAxis and product) as many. Exact path (|w| dt = 0.1 to 0.3 here,
  // where the series alone is off by 4e3 eps and more): three quaternion products and two
  // normalisations, about as many roundings again. Measured: at most 1.5 eps (series) and 1.0 eps
  // (exact). Failures this catches: a sphere given another's w (off by more than 1e-9), the
  // exact branch skipped (119 failures) or its flag reset by a later sphere (100 failures).
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss;
  const double eps = std::numeric_limits<double>::epsilon();
  // {n, spheres spun beyond the series: every 7th (7) or only sphere 5 (0)}
  for (const auto& [n, every] : std::vector<std::pair<std::size_t, std::size_t>>{
           {1, 7}, {63, 7}, {64, 7}, {65, 7}, {130, 7}, {500, 7}, {130, 0}, {500, 0}}) {
    particle_state<double, true, true> p;
    p.x0.assign(n, vec3<double>::Zero());
    p.w.resize(n);
    p.q.resize(n);
    const double dt = 1e-6;
    auto big = [&](std::size_t s) { return every ? s % every == 3 : s == 5; };
    for (std::size_t s = 0; s < n; ++s) {
      const vec3<double> axis = vec3<double>(gauss(rng), gauss(rng), gauss(rng)).normalized();
      // |w| dt from 1e-9 to 1e-5 rad on the series path; 0.1 to 0.3 rad on the exact one.
      const double a = big(s) ? 0.1 + 0.2 * static_cast<double>(rng() % 1000) / 1000.0
                               : std::pow(10.0, -9.0 + static_cast<double>(s % 5));
      p.w[s] = axis * (a / dt);
      p.q[s] = Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
    }
    const auto before = p.q;
    detail::rotate_orientations(p, dt);
    for (std::size_t s = 0; s < n; ++s) {
      const double a = p.w[s].norm() * dt;
      const Eigen::Quaterniond expect =
          (Eigen::Quaterniond(Eigen::AngleAxisd(a, p.w[s] / p.w[s].norm())) * before[s]).normalized();
      // q and -q are the same rotation; the update keeps the sign (Q is near the identity).
      const double err = (p.q[s].coeffs() - expect.coeffs()).cwiseAbs().maxCoeff();
      INFO("n " << n << ", sphere " << s << ", |w| dt " << a << ", error " << err / eps << " eps");
      CHECK(err < 16 * eps);
    }
  }
}
