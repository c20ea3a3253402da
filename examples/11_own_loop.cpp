// 11_own_loop: crush as a component inside a simulation loop of your own. Bring your particle
// arrays and your integrator; call crush for the bond forces and the failure check only.
//
// Usage: example_11_own_loop
// Writes own_loop.csv (time_s, pull_N, bonds_intact).
//
// The "simulation" here is a chain of 8 bonded sub-spheres in our own arrays, its first sphere
// held, its last one pulled along the chain at constant speed; our own loop integrates the others
// with symplectic Euler and a viscous damping of our choosing. crush provides the bond law
// (crush::yade_cohesive), the failure criterion (crush::tension_or_shear), the bond strengths
// (crush::sample_bond_strengths needs an agglomerate: we fill one from our arrays) and the
// stiffness rule for a stable time step. The chain breaks at its weakest bond.
#include <crush/agglomerate/agglomerate.hpp>
#include <crush/contact/failure.hpp>
#include <crush/contact/kinematics.hpp>
#include <crush/contact/material.hpp>
#include <crush/contact/yade_cohesive.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

using T = double;
using V = crush::vec3<T>;
using law = crush::yade_cohesive<T>;

int main() {
  // Our own particle arrays.
  const int n = 8;
  const T r = T(0.03e-3);
  std::vector<V> x(n), v(n, V::Zero()), f(n);
  for (int k = 0; k < n; ++k) x[k] = V(0, 0, 2 * r * T(k));
  const crush::material<T> mat{};
  const T mass = crush::sphere_mass(mat.density, r);

  // Bond strengths from the paper's law, by way of a crush::agglomerate made from our arrays.
  crush::agglomerate<T> a;
  a.centres = x;
  a.radii.assign(n, r);
  for (std::uint32_t k = 0; k + 1 < std::uint32_t(n); ++k) {
    a.bonds.push_back({k, k + 1});
    a.bond_length.push_back(2 * r);
  }
  crush::random_engine engine = crush::make_stream(11, 0);
  const crush::rectified_normal<T> cohesion(T(500e3), T(200e3));  // few flaws, so the chain holds a while
  const crush::bond_strengths<T> s = crush::sample_bond_strengths(a, cohesion, cohesion, engine);

  // One crush bond per neighbour pair: constants, history, and whether it still exists.
  // YADE's default adds Fn tan(phi) to the shear capacity a_s: in tension (Fn < 0) the capacity
  // falls, to 0 at -Fn = a_s / tan(phi), where the rounding noise of a pure pull breaks the bond
  // "in shear". YADE's cohesionDisablesFriction keeps a_s alone while the bond is intact, so that
  // a pure pull breaks it at a_n: the hand calculation below.
  law::params_type p;
  p.cohesion_disables_friction = true;
  std::vector<law::bond_type> bond;
  std::vector<law::state_type> state;
  std::vector<bool> alive(n - 1, true);
  auto kin = [&](int i) {  // the pair (i, i+1) as crush sees it
    crush::pair_kinematics<T> k;
    k.d = x[i + 1] - x[i];
    k.v1 = v[i];
    k.v2 = v[i + 1];
    k.w1 = k.w2 = V::Zero();  // our loop has no rotations
    k.r1 = k.r2 = r;
    return k;
  };
  for (int i = 0; i + 1 < n; ++i) {
    bond.push_back(law::make_bond(mat, r, mat, r, s.normal[std::size_t(i)], s.shear[std::size_t(i)], p));
    state.push_back(law::make_state(kin(i), p));
  }

  // A stable step for our loop: crush reports each bond's linear stiffness; a chain of springs
  // k between masses m has omega_max = 2 sqrt(k/m), and symplectic Euler needs dt < 2/omega_max.
  T kmax = 0;
  for (int i = 0; i + 1 < n; ++i) kmax = std::max(kmax, law::stiffness(bond[i], state[i]).kn);
  const T dt = T(0.2) * std::sqrt(mass / kmax);
  const T speed = T(1e-3), damping = T(0.3) * 2 * std::sqrt(kmax * mass);  // our choice

  std::ofstream out("own_loop.csv");
  out << "time_s,pull_N,bonds_intact\n";
  T peak = 0;
  int broken_bond = -1;
  for (long step = 0; step < 2000000 && broken_bond < 0; ++step) {
    std::fill(f.begin(), f.end(), V::Zero());
    for (int i = 0; i + 1 < n; ++i) {
      if (!alive[i]) continue;
      // crush: the force of bond i, and whether it broke (tension or shear) this step.
      const crush::pair_response<T> res = law::step(p, bond[i], state[i], kin(i), dt, crush::tension_or_shear{});
      if (res.broke != crush::failure_mode::intact) {
        broken_bond = i;
        std::printf("bond %d broke in %s at t = %.4g s\n", i, crush::to_string(res.broke), T(step) * dt);
      }
      if (res.remove) alive[i] = false;
      f[i] += res.force1;
      f[i + 1] -= res.force1;
    }
    // Our own integrator: sphere 0 held, sphere n-1 driven, the rest symplectic Euler + damping.
    const T pull = -f[n - 1].z();  // what the driven sphere's motion costs
    peak = std::max(peak, pull);
    for (int k = 1; k + 1 < n; ++k) {
      v[k] += dt / mass * (f[k] - damping * v[k]);
      x[k] += dt * v[k];
    }
    v[n - 1] = V(0, 0, speed);
    x[n - 1] += dt * v[n - 1];
    if (step % 2000 == 0) out << T(step) * dt << ',' << pull << ',' << std::count(alive.begin(), alive.end(), true) << '\n';
  }
  const auto weakest = std::min_element(s.normal.begin(), s.normal.end()) - s.normal.begin();
  std::printf("dt = %.3g s; bond %d broke, the weakest in tension is bond %td (%.4g N); peak pull %.4g N\n", dt,
              broken_bond, weakest, s.normal[std::size_t(weakest)], peak);
  // A slowly pulled chain carries the same tension in every bond: it breaks at the weakest one,
  // at a pull equal to its strength (to within the damping force of the moving spheres).
  const bool ok = broken_bond == weakest && std::abs(peak - s.normal[std::size_t(weakest)]) <= T(0.02) * peak;
  return ok ? 0 : 1;
}
