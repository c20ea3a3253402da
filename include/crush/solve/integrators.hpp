// crush/solve/integrators.hpp: explicit integrators with Cundall's local damping: leapfrog as
// YADE's NewtonIntegrator (cundallDamp2nd), velocity Verlet (kick-drift-kick), symplectic Euler.
#pragma once

#include <crush/core/error.hpp>
#include <crush/core/vec3.hpp>

#include <cmath>
#include <concepts>

namespace crush {

namespace detail {
/// YADE leapfrogSphericalRotate: q <- Q(|w| dt, w/|w|) q, then normalised (every step).
/// Q = (cos(a/2), sin(a/2) w/|w|) with a = |w| dt; for a <= 1e-2 the series
/// cos(a/2) = 1 - a^2/8 + a^4/384, sin(a/2)/a = 1/2 - a^2/48 + a^4/3840 is exact to < 1e-17
/// (the next terms, a^6/46080 and a^6/645120) and keeps the loop branch-free and vectorisable.
template <class P, class T>
inline void rotate_orientations(P& p, T dt) {
  if constexpr (P::has_orientations) {
    const std::size_t n = p.size();
    T* __restrict q = p.q[0].coeffs().data();  // x, y, z, w per sphere
    const T* __restrict w = p.w[0].data();
    // The flag of the exact branch is an int: a bool OR-ed across the loop kept GCC from
    // vectorising it (with AVX-512, 500 spheres: 1.3-1.6 us against 4.2-4.5 us;
    // benchmarks/probes/rotation_probe.cpp). The same operations on every sphere: in a generic
    // x86-64 build the same values as the scalar loop to the bit; where FMA is enabled the vector
    // loop may be contracted differently (a rounding change). Vectorises given -fno-math-errno,
    // as crush's own targets are built.
    int large = 0;
    for (std::size_t s = 0; s < n; ++s) {
      const T wx = w[3 * s] * dt, wy = w[3 * s + 1] * dt, wz = w[3 * s + 2] * dt;
      const T a2 = wx * wx + wy * wy + wz * wz;
      large |= a2 > T(1e-4);
      const T c = T(1) - a2 * (T(1) / T(8) - a2 * (T(1) / T(384)));
      const T k = T(0.5) - a2 * (T(1) / T(48) - a2 * (T(1) / T(3840)));
      const T rx = k * wx, ry = k * wy, rz = k * wz;  // vector part of Q
      const T x = q[4 * s], y = q[4 * s + 1], z = q[4 * s + 2], qw = q[4 * s + 3];
      // Hamilton product Q q
      const T nw = c * qw - rx * x - ry * y - rz * z;
      const T nx = c * x + rx * qw + ry * z - rz * y;
      const T ny = c * y - rx * z + ry * qw + rz * x;
      const T nz = c * z + rx * y - ry * x + rz * qw;
      const T inv = T(1) / std::sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
      q[4 * s] = nx * inv, q[4 * s + 1] = ny * inv, q[4 * s + 2] = nz * inv, q[4 * s + 3] = nw * inv;
    }
    if (large) {  // a sphere spun by more than 1e-2 rad this step (rare): make it exact
      for (std::size_t s = 0; s < n; ++s) {
        const T a = p.w[s].norm() * dt;
        if (a * a <= T(1e-4)) continue;
        // q_new = normalise(Q_series q_old): recover q_old with the inverse of the unit
        // Q_series, then apply the exact rotation.
        const Eigen::Quaternion<T> series_q = p.q[s];
        const T wx = p.w[s].x() * dt, wy = p.w[s].y() * dt, wz = p.w[s].z() * dt;
        const T a2 = a * a;
        const T c = T(1) - a2 * (T(1) / T(8) - a2 * (T(1) / T(384)));
        const T k = T(0.5) - a2 * (T(1) / T(48) - a2 * (T(1) / T(3840)));
        const Eigen::Quaternion<T> approx(c, k * wx, k * wy, k * wz);
        const Eigen::Quaternion<T> exact(Eigen::AngleAxis<T>(a, p.w[s] / p.w[s].norm()));
        p.q[s] = (exact * approx.normalized().conjugate() * series_q).normalized();
      }
    }
  }
}
}  // namespace detail

/// No damping.
struct no_damping {
  static constexpr const char* name = "none";           ///< damping name, for messages
  double coefficient() const noexcept { return 0.0; }  ///< the damping coefficient lambda: 0
};

/// Cundall's non-viscous local damping (Cundall 1987; YADE NewtonIntegrator.damping): each
/// acceleration component is scaled by 1 - lambda sign(a v).
struct cundall_damping {
  static constexpr const char* name = "cundall";          ///< damping name, for messages
  double lambda = 0.2;                                    ///< dimensionless, in [0, 1) (stability_limit checks)
  double coefficient() const noexcept { return lambda; }  ///< the damping coefficient lambda
};

namespace detail {

template <class T>
constexpr T sign(T x) noexcept {
  return T((T(0) < x) - (x < T(0)));
}

/// YADE NewtonIntegrator::cundallDamp2nd: a_i *= 1 - lambda sign(a_i (v_i + a_i dt/2)), with the
/// velocity estimated at mid step.
template <class T>
inline void damp_midstep(vec3<T>& a, const vec3<T>& v, T lambda, T dt) noexcept {
  for (int k = 0; k < 3; ++k) a[k] *= T(1) - lambda * sign(a[k] * (v[k] + T(0.5) * dt * a[k]));
}

/// Cundall's factor 1 - lambda sign(p) as a select (bit for bit the same value), so that loops
/// using it vectorise.
template <class T>
constexpr T cundall_factor(T p, T lambda) noexcept {
  return p > T(0) ? T(1) - lambda : (p < T(0) ? T(1) + lambda : T(1));
}

/// The leapfrog update of n bodies with 3 components each (flat arrays, one factor per body, so
/// the loop is vectorised): a = f / m, YADE's mid-step damping, v += a dt and, with Drift,
/// x += v dt.
template <bool Drift, class T>
inline void leapfrog_update(std::size_t n, const T* __restrict f, const T* __restrict inv_m, T* __restrict v,
                            T* __restrict x, T lambda, T dt) noexcept {
  const T half_dt = T(0.5) * dt;
#pragma GCC ivdep
  for (std::size_t s = 0; s < n; ++s) {
    const T im = inv_m[s];
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t k = 3 * s + c;
      T a = f[k] * im;
      a *= cundall_factor(a * (v[k] + half_dt * a), lambda);
      v[k] += dt * a;
      if constexpr (Drift) x[k] += dt * v[k];
    }
  }
}

/// Leapfrog kick and drift of the spheres' translation.
template <class T>
inline void kick_drift_midstep(std::size_t n, const T* f, const T* inv_m, T* v, T* x, T lambda, T dt) noexcept {
  leapfrog_update<true>(n, f, inv_m, v, x, lambda, dt);
}

/// The kick alone (angular velocities: orientations are advanced apart, when needed).
template <class T>
inline void kick_midstep(std::size_t n, const T* t, const T* inv_i, T* w, T lambda, T dt) noexcept {
  leapfrog_update<false>(n, t, inv_i, w, static_cast<T*>(nullptr), lambda, dt);
}

/// The same rule with the current velocity (velocity Verlet, symplectic Euler).
template <class T>
inline void damp_current(vec3<T>& a, const vec3<T>& v, T lambda) noexcept {
  for (int k = 0; k < 3; ++k) a[k] *= T(1) - lambda * sign(a[k] * v[k]);
}

template <class D>
concept damping_policy = requires(const D& d) {
  { d.coefficient() } -> std::convertible_to<double>;
};

}  // namespace detail

/// Leapfrog, exactly YADE's NewtonIntegrator for spheres: forces from x(t) and v(t - dt/2),
/// v(t + dt/2) = v(t - dt/2) + a dt, x(t + dt) = x(t) + v(t + dt/2) dt.
template <class Damping = cundall_damping>
struct leapfrog {
  static constexpr const char* name = "leapfrog";  ///< integrator name, for messages
  Damping damping{};                               ///< the local damping applied to accelerations

  /// Factor by which damping shrinks the stability limit: (1 + lambda) on the acceleration.
  double stability_factor() const noexcept { return 1.0 / std::sqrt(1.0 + damping.coefficient()); }

  /// Called once before the first step with the time step (s): nothing to prepare.
  template <class Scene>
  void start(Scene&, typename Scene::value_type) {}

  /// One time step of dt (s): forces at x(t), kick and drift of the spheres, platen drift,
  /// step counter.
  template <class Scene>
  void step(Scene& scene, typename Scene::value_type dt) {
    using T = typename Scene::value_type;
    scene.update_neighbors();
    scene.compute_forces(dt);
    auto& p = scene.particles();
    const T lambda = static_cast<T>(damping.coefficient());
    detail::kick_drift_midstep(p.size(), p.f[0].data(), p.inv_mass.data(), p.v[0].data(), p.u[0].data(), lambda, dt);
    if constexpr (Scene::features.rotations)
      detail::kick_midstep(p.size(), p.torque[0].data(), p.inv_inertia.data(), p.w[0].data(), lambda, dt);
    detail::rotate_orientations(p, dt);
    scene.drift_platens(dt);
    scene.advance_step_counter();
  }
};

/// Symplectic (semi-implicit) Euler: v(t+dt) = v(t) + a(x(t)) dt, x(t+dt) = x(t) + v(t+dt) dt.
/// Positions follow the same trajectory as leapfrog; velocities are read at whole steps, where
/// they are first-order accurate. Damping uses the current velocity.
template <class Damping = cundall_damping>
struct symplectic_euler {
  static constexpr const char* name = "euler";  ///< integrator name, for messages
  Damping damping{};                            ///< the local damping applied to accelerations

  /// Factor by which damping shrinks the stability limit, 1 / sqrt(1 + lambda).
  double stability_factor() const noexcept { return 1.0 / std::sqrt(1.0 + damping.coefficient()); }

  /// Called once before the first step with the time step (s): nothing to prepare.
  template <class Scene>
  void start(Scene&, typename Scene::value_type) {}

  /// One time step of dt (s): forces at x(t), then v and x updated, platen drift, step counter.
  template <class Scene>
  void step(Scene& scene, typename Scene::value_type dt) {
    using T = typename Scene::value_type;
    scene.update_neighbors();
    scene.compute_forces(dt);
    auto& p = scene.particles();
    const T lambda = static_cast<T>(damping.coefficient());
    for (std::size_t s = 0; s < p.size(); ++s) {
      vec3<T> a = p.f[s] * p.inv_mass[s];
      if (lambda != T(0)) detail::damp_current(a, p.v[s], lambda);
      p.v[s] += dt * a;
      p.u[s] += dt * p.v[s];
      if constexpr (Scene::features.rotations) {
        vec3<T> aw = p.torque[s] * p.inv_inertia[s];
        if (lambda != T(0)) detail::damp_current(aw, p.w[s], lambda);
        p.w[s] += dt * aw;
      }
    }
    detail::rotate_orientations(p, dt);
    scene.drift_platens(dt);
    scene.advance_step_counter();
  }
};

/// Velocity Verlet in kick-drift-kick form: v += a dt/2; x += v dt; forces; v += a dt/2.
/// Velocities are second-order accurate at whole steps. Pair laws see the half-step velocity.
template <class Damping = cundall_damping>
struct velocity_verlet {
  static constexpr const char* name = "verlet";  ///< integrator name, for messages
  /// The forces of a step are computed after the drift, at the new positions and platen offset
  /// (the fixture reads the platen offset accordingly).
  static constexpr bool forces_after_drift = true;
  Damping damping{};  ///< the local damping applied to accelerations

  /// Factor by which damping shrinks the stability limit, 1 / sqrt(1 + lambda).
  double stability_factor() const noexcept { return 1.0 / std::sqrt(1.0 + damping.coefficient()); }

  /// Called once before the first step with the time step dt (s): computes the initial forces
  /// that the first half kick uses.
  template <class Scene>
  void start(Scene& scene, typename Scene::value_type dt) {
    scene.update_neighbors();
    scene.compute_forces(dt);
  }

  /// One time step of dt (s): half kick, drift of spheres and platen, forces, half kick.
  template <class Scene>
  void step(Scene& scene, typename Scene::value_type dt) {
    using T = typename Scene::value_type;
    auto& p = scene.particles();
    const T half = T(0.5) * dt;
    kick(p, half, Scene::features.rotations);
    for (std::size_t s = 0; s < p.size(); ++s) p.u[s] += dt * p.v[s];
    detail::rotate_orientations(p, dt);
    scene.drift_platens(dt);
    scene.update_neighbors();
    scene.compute_forces(dt);
    kick(p, half, Scene::features.rotations);
    scene.advance_step_counter();
  }

 private:
  template <class P, class T>
  void kick(P& p, T h, bool rotations) const {
    const T lambda = static_cast<T>(damping.coefficient());
    for (std::size_t s = 0; s < p.size(); ++s) {
      vec3<T> a = p.f[s] * p.inv_mass[s];
      if (lambda != T(0)) detail::damp_current(a, p.v[s], lambda);
      p.v[s] += h * a;
    }
    if constexpr (requires { p.w[0]; }) {
      if (rotations) {
        for (std::size_t s = 0; s < p.size(); ++s) {
          vec3<T> aw = p.torque[s] * p.inv_inertia[s];
          if (lambda != T(0)) detail::damp_current(aw, p.w[s], lambda);
          p.w[s] += h * aw;
        }
      }
    }
  }
};

}  // namespace crush
