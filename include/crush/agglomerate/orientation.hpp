// crush/agglomerate/orientation.hpp: uniformly random rotations (Haar measure on SO(3)) of a grain.
// Uniform unit quaternion from three uniforms: K. Shoemake, "Uniform random rotations", Graphics Gems III (1992).
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/core/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <concepts>
#include <numbers>

namespace crush {

/// The rotation matrix of the unit quaternion (w, x, y, z).
template <std::floating_point T>
mat3<T> rotation_from_quaternion(T w, T x, T y, T z) {
  mat3<T> r;
  r << T(1) - T(2) * (y * y + z * z), T(2) * (x * y - w * z), T(2) * (x * z + w * y),
       T(2) * (x * y + w * z), T(1) - T(2) * (x * x + z * z), T(2) * (y * z - w * x),
       T(2) * (x * z - w * y), T(2) * (y * z + w * x), T(1) - T(2) * (x * x + y * y);
  return r;
}

/// A rotation drawn uniformly on SO(3) from three crush::uniform01 draws (Shoemake 1992), so
/// that the same engine gives the same rotation on every platform.
template <std::floating_point T, class Engine>
mat3<T> random_rotation(Engine& engine) {
  const T u1 = uniform01<T>(engine), u2 = uniform01<T>(engine), u3 = uniform01<T>(engine);
  const T a = std::sqrt(T(1) - u1), b = std::sqrt(u1);
  const T two_pi = T(2) * std::numbers::pi_v<T>;
  return rotation_from_quaternion<T>(b * std::cos(two_pi * u3), a * std::sin(two_pi * u2),
                                     a * std::cos(two_pi * u2), b * std::sin(two_pi * u3));
}

/// The volume-weighted centre of the sub-spheres (the centre of mass for one density).
template <std::floating_point T>
vec3<T> centre_of_volume(const agglomerate<T>& a) {
  vec3<T> c = vec3<T>::Zero();
  T w = T(0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const T v = a.radii[i] * a.radii[i] * a.radii[i];
    c += v * a.centres[i];
    w += v;
  }
  return w > T(0) ? vec3<T>(c / w) : c;
}

/// Rotates the sub-spheres of `a` by `r` about its centre of volume. Bonds and their reference
/// lengths are unchanged (a rigid motion keeps every distance).
template <std::floating_point T>
void rotate(agglomerate<T>& a, const mat3<T>& r) {
  const vec3<T> c = centre_of_volume(a);
  for (auto& x : a.centres) x = c + r * (x - c);
}

/// Rotates `a` uniformly at random about its centre; returns the rotation used.
template <std::floating_point T, class Engine>
mat3<T> randomly_orient(agglomerate<T>& a, Engine& engine) {
  const mat3<T> r = random_rotation<T>(engine);
  rotate(a, r);
  return r;
}

/// Height of `a` along z: max(z + r) - min(z - r) (m), the platen gap of a diametral test.
template <std::floating_point T>
T height_along_z(const agglomerate<T>& a) {
  T lo = std::numeric_limits<T>::infinity(), hi = -std::numeric_limits<T>::infinity();
  for (std::size_t s = 0; s < a.size(); ++s) {
    lo = std::min(lo, a.centres[s].z() - a.radii[s]);
    hi = std::max(hi, a.centres[s].z() + a.radii[s]);
  }
  return hi - lo;
}

/// What seat_stably did.
template <std::floating_point T>
struct seat_report {
  mat3<T> rotation = mat3<T>::Identity();  ///< applied about the centre of volume
  /// \var height_before
  /// m: height along z before the rotation.
  T height_before = 0, height_after = 0;   ///< m: height along z after the rotation
  std::size_t evaluations = 0;  ///< heights computed by the search
};

/// Rotates `a` to a stable seat between two horizontal platens: a local minimum of its height
/// along z over rotations about x and y (DESIGN.md section 3, item 7: a grain resting on one
/// sub-sphere rolls when squeezed between frictionless platens). Compass search (Kolda, Lewis &
/// Torczon 2003) on the rotation vector, from steps of `first_step` rad down to `last_step`.
template <std::floating_point T>
seat_report<T> seat_stably(agglomerate<T>& a, T first_step = T(0.2), T last_step = T(1e-7)) {
  require_positive("seat first step", first_step, "rad");
  require_positive("seat last step", last_step, "rad");
  seat_report<T> rep;
  if (a.size() == 0) return rep;
  const vec3<T> c = centre_of_volume(a);
  const agglomerate<T> start = a;
  auto height_of = [&](const mat3<T>& r) {
    T lo = std::numeric_limits<T>::infinity(), hi = -std::numeric_limits<T>::infinity();
    for (std::size_t s = 0; s < start.size(); ++s) {
      const T z = (r * (start.centres[s] - c)).z();
      lo = std::min(lo, z - start.radii[s]);
      hi = std::max(hi, z + start.radii[s]);
    }
    ++rep.evaluations;
    return hi - lo;
  };
  mat3<T> best = mat3<T>::Identity();
  T h = height_of(best);
  rep.height_before = h;
  for (T step = first_step; step >= last_step;) {
    bool improved = false;
    for (int axis = 0; axis < 2 && !improved; ++axis)
      for (int sign = -1; sign <= 1 && !improved; sign += 2) {
        const vec3<T> ax = axis == 0 ? vec3<T>::UnitX() : vec3<T>::UnitY();
        const mat3<T> trial = Eigen::AngleAxis<T>(static_cast<T>(sign) * step, ax).toRotationMatrix() * best;
        const T ht = height_of(trial);
        if (ht < h) {
          h = ht;
          best = trial;
          improved = true;
        }
      }
    if (!improved) step *= T(0.5);
  }
  a = start;
  rotate(a, best);
  rep.rotation = best;
  rep.height_after = height_along_z(a);
  return rep;
}

}  // namespace crush
