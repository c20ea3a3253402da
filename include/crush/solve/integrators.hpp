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
template <class P, class T>
inline void rotate_orientations(P& p, T dt) {
  if constexpr (P::has_orientations) {
    for (std::size_t s = 0; s < p.size(); ++s) {
      const T w = p.w[s].norm();
      if (w != T(0)) p.q[s] = Eigen::Quaternion<T>(Eigen::AngleAxis<T>(w * dt, p.w[s] / w)) * p.q[s];
      p.q[s].normalize();
    }
  }
}
}  // namespace detail

/// No damping.
struct no_damping {
  static constexpr const char* name = "none";
  double coefficient() const noexcept { return 0.0; }
};

/// Cundall's non-viscous local damping (Cundall 1987; YADE NewtonIntegrator.damping): each
/// acceleration component is scaled by 1 - lambda sign(a v).
struct cundall_damping {
  static constexpr const char* name = "cundall";
  double lambda = 0.2;
  double coefficient() const noexcept { return lambda; }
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

/// Leapfrog kick and drift of n bodies with 3 components each (flat arrays, so the loop is
/// vectorised): a = f / m, YADE's mid-step damping, v += a dt, x += v dt.
template <class T>
inline void kick_drift_midstep(std::size_t n, const T* __restrict f, const T* __restrict inv_m, T* __restrict v,
                               T* __restrict x, T lambda, T dt) noexcept {
  for (std::size_t k = 0; k < 3 * n; ++k) {
    T a = f[k] * inv_m[k / 3];
    a *= T(1) - lambda * sign(a * (v[k] + T(0.5) * dt * a));
    v[k] += dt * a;
    x[k] += dt * v[k];
  }
}

/// The kick alone (angular velocities: orientations are advanced apart, when needed).
template <class T>
inline void kick_midstep(std::size_t n, const T* __restrict t, const T* __restrict inv_i, T* __restrict w,
                         T lambda, T dt) noexcept {
  for (std::size_t k = 0; k < 3 * n; ++k) {
    T a = t[k] * inv_i[k / 3];
    a *= T(1) - lambda * sign(a * (w[k] + T(0.5) * dt * a));
    w[k] += dt * a;
  }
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
  static constexpr const char* name = "leapfrog";
  Damping damping{};

  /// Factor by which damping shrinks the stability limit: (1 + lambda) on the acceleration.
  double stability_factor() const noexcept { return 1.0 / std::sqrt(1.0 + damping.coefficient()); }

  template <class Scene>
  void start(Scene&, typename Scene::value_type) {}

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
  static constexpr const char* name = "euler";
  Damping damping{};

  double stability_factor() const noexcept { return 1.0 / std::sqrt(1.0 + damping.coefficient()); }

  template <class Scene>
  void start(Scene&, typename Scene::value_type) {}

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
  static constexpr const char* name = "verlet";
  static constexpr bool forces_after_drift = true;
  Damping damping{};

  double stability_factor() const noexcept { return 1.0 / std::sqrt(1.0 + damping.coefficient()); }

  template <class Scene>
  void start(Scene& scene, typename Scene::value_type dt) {
    scene.update_neighbors();
    scene.compute_forces(dt);
  }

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
