// crush/solve/time_step.hpp: time-step estimates. P-wave step (YADE PWaveTimeStep:
// min R / sqrt(E / rho)); the stability limit of the explicit integrators, 2 / omega_max, with
// omega_max^2 the largest eigenvalue of M^-1 K of the linearised scene (Lanczos).
#pragma once

#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/core/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <vector>

namespace crush {

/// YADE's PWaveTimeStep: the time a P-wave takes to cross the smallest sphere's radius,
/// min_i R_i / sqrt(E / rho) (s). Scripts use a fraction of it (0.5 is typical).
template <std::floating_point T>
T p_wave_time_step(const std::vector<T>& radii, T young, T density) {
  if (radii.empty()) throw invalid_argument("p_wave_time_step: no sub-spheres");
  require_positive("Young's modulus", young, "Pa");
  require_positive("density", density, "kg/m^3");
  const T rmin = *std::min_element(radii.begin(), radii.end());
  require_positive("smallest sub-sphere radius", rmin, "m");
  return rmin / std::sqrt(young / density);
}

namespace detail {

/// Largest eigenvalue of a symmetric tridiagonal matrix (diagonal a, off-diagonal b) by Sturm
/// bisection (Wilkinson, "The Algebraic Eigenvalue Problem", 5.37).
template <class T>
T tridiagonal_max_eigenvalue(const std::vector<T>& a, const std::vector<T>& b) {
  const std::size_t m = a.size();
  T lo = a[0], hi = a[0];
  for (std::size_t i = 0; i < m; ++i) {  // Gershgorin interval
    const T r = (i > 0 ? std::abs(b[i - 1]) : T(0)) + (i + 1 < m ? std::abs(b[i]) : T(0));
    lo = std::min(lo, a[i] - r);
    hi = std::max(hi, a[i] + r);
  }
  auto count_below = [&](T x) {  // number of eigenvalues < x
    std::size_t c = 0;
    T q = T(1);
    for (std::size_t i = 0; i < m; ++i) {
      q = a[i] - x - (i > 0 ? b[i - 1] * b[i - 1] / q : T(0));
      if (q == T(0)) q = std::numeric_limits<T>::epsilon() * (std::abs(x) + T(1));
      if (q < T(0)) ++c;
    }
    return c;
  };
  for (int it = 0; it < 200 && hi - lo > std::numeric_limits<T>::epsilon() * std::max(std::abs(hi), T(1)); ++it) {
    const T mid = T(0.5) * (lo + hi);
    if (count_below(mid) == m) hi = mid; else lo = mid;
  }
  return hi;
}

}  // namespace detail

/// Largest eigenvalue of M^-1 K (1/s^2) of the scene's linearised springs (bonds, active
/// contacts, platen contacts of spheres within `platen_reach` of a platen), translations and,
/// when the scene has them, rotations. Lanczos with full reorthogonalisation on the symmetric
/// M^-1/2 K M^-1/2 (Golub & Van Loan, "Matrix Computations", 10.1); its extreme Ritz value
/// converges from below within a few tens of iterations.
template <class Scene>
typename Scene::value_type max_squared_frequency(const Scene& scene,
                                                 typename Scene::value_type platen_reach,
                                                 int iterations = 120) {
  using T = typename Scene::value_type;
  constexpr bool rot = Scene::features.rotations;
  const auto& p = scene.particles();
  const std::size_t n = p.size();
  const std::size_t dofs = (rot ? 6 : 3) * n;
  std::vector<T> inv_sqrt_m(dofs);
  for (std::size_t s = 0; s < n; ++s) {
    for (int k = 0; k < 3; ++k) inv_sqrt_m[3 * s + static_cast<std::size_t>(k)] = T(1) / std::sqrt(p.mass[s]);
    if constexpr (rot)
      for (int k = 0; k < 3; ++k)
        inv_sqrt_m[3 * n + 3 * s + static_cast<std::size_t>(k)] = T(1) / std::sqrt(p.inertia[s]);
  }
  // y = M^-1/2 K M^-1/2 x, with K the stiffness of the linear springs.
  auto apply = [&](const std::vector<T>& x, std::vector<T>& y) {
    std::fill(y.begin(), y.end(), T(0));
    auto u = [&](std::size_t s) {
      return vec3<T>(x[3 * s] * inv_sqrt_m[3 * s], x[3 * s + 1] * inv_sqrt_m[3 * s + 1],
                     x[3 * s + 2] * inv_sqrt_m[3 * s + 2]);
    };
    auto th = [&](std::size_t s) {
      const std::size_t o = 3 * n + 3 * s;
      return vec3<T>(x[o] * inv_sqrt_m[o], x[o + 1] * inv_sqrt_m[o + 1], x[o + 2] * inv_sqrt_m[o + 2]);
    };
    auto add = [&](std::size_t o, const vec3<T>& g) {
      for (int k = 0; k < 3; ++k) y[o + static_cast<std::size_t>(k)] += g[k];
    };
    scene.for_each_linear_spring(
        [&](std::uint32_t i, std::uint32_t j, const vec3<T>& nrm, T kn, T ks, T kr, T ktw, T a1, T a2) {
          vec3<T> delta = u(j) - u(i);
          if constexpr (rot) delta -= a2 * th(j).cross(nrm) + a1 * th(i).cross(nrm);
          const T dn = nrm.dot(delta);
          const vec3<T> f = kn * dn * nrm + ks * (delta - dn * nrm);  // force on i
          add(3 * i, -f);
          add(3 * j, f);
          if constexpr (rot) {
            const vec3<T> nxf = nrm.cross(f);
            add(3 * n + 3 * i, -a1 * nxf);
            add(3 * n + 3 * j, -a2 * nxf);
            if (kr > T(0) || ktw > T(0)) {
              const vec3<T> rel = th(j) - th(i);
              const T rn = nrm.dot(rel);
              const vec3<T> m = ktw * rn * nrm + kr * (rel - rn * nrm);  // moment on i
              add(3 * n + 3 * i, -m);
              add(3 * n + 3 * j, m);
            }
          }
        },
        [&](std::size_t s, T kn) { y[3 * s + 2] += kn * u(s).z(); }, platen_reach);
    for (std::size_t d = 0; d < dofs; ++d) y[d] *= inv_sqrt_m[d];
  };

  const int m = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(iterations), dofs));
  std::vector<std::vector<T>> q;
  q.reserve(static_cast<std::size_t>(m) + 1);
  std::vector<T> v(dofs), w(dofs);
  auto g = make_stream(0x5EED, 0);  // fixed start vector: the estimate is deterministic
  T norm = 0;
  for (auto& e : v) {
    e = uniform01<T>(g) - T(0.5);
    norm += e * e;
  }
  norm = std::sqrt(norm);
  for (auto& e : v) e /= norm;
  q.push_back(v);
  std::vector<T> alpha, beta;
  for (int it = 0; it < m; ++it) {
    apply(q.back(), w);
    T a = 0;
    for (std::size_t d = 0; d < dofs; ++d) a += w[d] * q.back()[d];
    alpha.push_back(a);
    for (int pass = 0; pass < 2; ++pass)  // full reorthogonalisation, twice is enough
      for (const auto& qk : q) {
        T c = 0;
        for (std::size_t d = 0; d < dofs; ++d) c += w[d] * qk[d];
        for (std::size_t d = 0; d < dofs; ++d) w[d] -= c * qk[d];
      }
    T b = 0;
    for (T e : w) b += e * e;
    b = std::sqrt(b);
    if (b <= std::numeric_limits<T>::epsilon() * std::abs(a) || it + 1 == m) break;
    beta.push_back(b);
    for (auto& e : w) e /= b;
    q.push_back(w);
  }
  beta.resize(alpha.size() > 0 ? alpha.size() - 1 : 0);
  return detail::tridiagonal_max_eigenvalue(alpha, beta);
}

/// The stability limit of an explicit integrator on the scene (s): 2 / omega_max for undamped
/// leapfrog / Verlet / Euler, times the integrator's damping factor (local damping can scale an
/// acceleration by 1 + lambda).
template <class Scene, class Integrator>
typename Scene::value_type stability_limit(const Scene& scene, const Integrator& integrator,
                                           typename Scene::value_type platen_reach) {
  using T = typename Scene::value_type;
  // Local damping outside [0, 1) makes the factor below NaN (lambda < -1) or the run unstable at
  // any step (lambda < 0 feeds energy in): refused, not turned into a limit nothing exceeds.
  if constexpr (requires { integrator.damping.coefficient(); }) {
    const double lambda = integrator.damping.coefficient();
    if (!(lambda >= 0.0 && lambda < 1.0))
      throw invalid_argument(detail::cat("local damping coefficient must be in [0, 1), got ", lambda));
  }
  const T w2 = max_squared_frequency(scene, platen_reach);
  // A stiffness or mass that overflowed the scalar type (E R squared in the harmonic mean, a
  // radius cubed to 0) gives inf or NaN here; NaN would compare as "no limit" and let the run go on.
  if (!std::isfinite(w2))
    throw invalid_argument(detail::cat(
        "stability limit: the linearised stiffness of the scene is not finite (omega_max^2 = ", w2,
        " 1/s^2): Young's moduli, radii or densities overflow or underflow the scalar type"));
  if (!(w2 > T(0))) return std::numeric_limits<T>::infinity();
  return T(2) / std::sqrt(w2) * static_cast<T>(integrator.stability_factor());
}

}  // namespace crush
