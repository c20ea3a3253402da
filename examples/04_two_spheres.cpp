// 04_two_spheres: two bonded sub-spheres pulled apart, the bond law called by hand.
//
// Usage: example_04_two_spheres
// Writes two_spheres.csv (opening_m, tension_N, shear_case_tension_N, shear_N).
//
// A bond law in crush is a stateless kernel (crush/contact/concepts.hpp, concept BondLaw):
//   make_bond(material1, R1, material2, R2, normal_strength_N, shear_strength_N, params) -> constants
//   make_state(kinematics, params)                                                     -> history
//   step(params, constants, history, kinematics, dt, criterion)                        -> forces
// Here we drive YADE's cohesive law (crush::yade_cohesive) ourselves: sphere 2 moves away from
// sphere 1 along z at 1 mm/s; the tensile force grows as kn (opening) until it reaches the
// bond's normal adhesion, where the bond breaks in tension and is removed. A second run slides
// sphere 2 sideways: the shear force grows as ks (slip) until |Fs| > a_s + Fn tan(phi).
#include <crush/contact/failure.hpp>
#include <crush/contact/kinematics.hpp>
#include <crush/contact/material.hpp>
#include <crush/contact/yade_cohesive.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

int main() {
  using T = double;
  using law = crush::yade_cohesive<T>;  // without bending/twisting moments
  static_assert(crush::BondLaw<law>);

  const crush::material<T> mat{};   // YADE defaults of the paper: E = 100 MPa, ks/kn = 0.25
  const T r = T(0.03e-3);           // m, the paper's sub-sphere
  const T cohesion = T(500e3);      // Pa, the paper's Av
  const T strength = cohesion * r * r;  // N, YADE: normalAdhesion = C min(R1, R2)^2 = 4.5e-4 N
  law::params_type p;               // friction tan(0.5 rad), force-free reference

  // Kinematics of the pair: separation d = x2 - x1, velocities, spins and radii.
  auto kin = [&](const crush::vec3<T>& d, const crush::vec3<T>& v2) {
    crush::pair_kinematics<T> k;
    k.d = d;
    k.v1 = crush::vec3<T>::Zero();
    k.v2 = v2;
    k.w1 = k.w2 = crush::vec3<T>::Zero();
    k.r1 = k.r2 = r;
    return k;
  };
  const crush::vec3<T> d0(0, 0, 2 * r);  // touching, bonded here (force-free: no initial force)
  const T dt = T(1e-8);                  // s
  const T speed = T(1e-3);               // m/s

  // Run 1: pure tension.
  law::bond_type bond = law::make_bond(mat, r, mat, r, strength, strength, p);
  law::state_type state = law::make_state(kin(d0, crush::vec3<T>::Zero()), p);
  std::printf("bond: kn = %.4g N/m (= E R), ks = %.4g N/m, normal adhesion %.4g N\n", bond.kn, bond.ks,
              bond.normal_adhesion);
  std::ofstream out("two_spheres.csv");
  out << "run,opening_m,normal_force_N,shear_force_N\n";
  T peak = 0, opening_at_break = 0;
  for (int n = 1; n < 100000; ++n) {
    const T opening = speed * dt * T(n);
    const auto k = kin(d0 + crush::vec3<T>(0, 0, opening), crush::vec3<T>(0, 0, speed));
    const crush::pair_response<T> res = law::step(p, bond, state, k, dt, crush::tension_or_shear{});
    if (res.broke != crush::failure_mode::intact) {
      opening_at_break = opening;
      std::printf("tension run: broke (%s) at opening %.4g um, peak force %.4g N\n", crush::to_string(res.broke),
                  opening * 1e6, peak);
      break;
    }
    const T tension = res.force1.z();  // the pull on sphere 1 towards sphere 2
    peak = std::max(peak, tension);
    if (n % 100 == 0) out << "tension," << opening << ',' << tension << ",0\n";
  }
  // Hand calculation: the bond breaks at the first step where kn x opening > a_n.
  const T expected = strength / bond.kn;
  std::printf("expected break opening a_n / kn = %.4g um\n", expected * 1e6);
  // It can only be off by one step (0.01 um here), up to the rounding of the distance.
  const T step = speed * dt;
  bool ok = std::abs(opening_at_break - expected) <= T(1.001) * step && std::abs(peak - strength) <= bond.kn * step;

  // Run 2: shear. The incremental shear spring: Fs <- Fs - ks dus every step.
  bond = law::make_bond(mat, r, mat, r, strength, strength, p);
  state = law::make_state(kin(d0, crush::vec3<T>::Zero()), p);
  T shear_peak = 0, capacity = 0;
  for (int n = 1; n < 100000; ++n) {
    const T slip = speed * dt * T(n);
    const auto k = kin(d0 + crush::vec3<T>(slip, 0, 0), crush::vec3<T>(speed, 0, 0));
    const auto res = law::step(p, bond, state, k, dt, crush::tension_or_shear{});
    if (res.broke != crush::failure_mode::intact) {
      // After a shear break YADE keeps a frictional contact: the pair is not removed at once.
      std::printf("shear run: broke (%s) at slip %.4g um, peak shear %.4g N, pair removed: %s\n",
                  crush::to_string(res.broke), slip * 1e6, shear_peak, res.remove ? "yes" : "no");
      // YADE's capacity a_s + Fn tan(phi): the slip opens the pair by sqrt(4r^2 + slip^2) - 2r,
      // a small tension Fn < 0 that lowers it (by 1 % here).
      const T fn = -bond.kn * (std::sqrt(4 * r * r + slip * slip) - 2 * r);
      capacity = strength + fn * p.tan_friction;
      break;
    }
    shear_peak = std::max(shear_peak, state.shear_force.norm());  // |Fs|, the history of the bond
    if (n % 100 == 0) out << "shear," << slip << ',' << -res.force1.z() << ',' << state.shear_force.norm() << '\n';
  }
  // The last intact step is within one slip step (ks x 0.01 um = 7.5e-6 N) of the capacity.
  std::printf("shear capacity at the break a_s + Fn tan(phi) = %.4g N\n", capacity);
  ok = ok && std::abs(capacity - shear_peak) <= T(1.001) * bond.ks * step;
  std::printf("wrote two_spheres.csv\n");
  return ok ? 0 : 1;
}
