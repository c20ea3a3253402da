// crush/agglomerate/orientation.hpp: uniformly random rotations (Haar measure on SO(3)) of a grain.
// Uniform unit quaternion from three uniforms: K. Shoemake, "Uniform random rotations", Graphics Gems III (1992).
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/core/random.hpp>
#include <crush/core/vec3.hpp>

#include <cmath>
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

}  // namespace crush
