// crush/contact/kinematics.hpp: the geometry of a sphere-sphere pair that every pair law needs,
// computed as YADE's Ig2_Sphere_Sphere_ScGeom does (normal from 1 to 2, overlap, contact point,
// shear-force rotation axes, ScGeom::getIncidentVel with avoidGranularRatcheting); see
// docs/yade-reference.md section 3.
#pragma once

#include <crush/core/vec3.hpp>

#include <cmath>
#include <concepts>

namespace crush {

/// Relative position, velocities and radii of the two spheres of a pair (angular velocities are
/// zero in a scene without rotations). The separation is given, not the two positions: scenes
/// compute it from small displacements, which keeps it accurate in float.
template <std::floating_point T>
struct pair_kinematics {
  vec3<T> d;       ///< m, centre of sphere 2 minus centre of sphere 1
  /// \var v1
  /// m/s, velocity of sphere 1.
  vec3<T> v1, v2;  ///< m/s, velocity of sphere 2
  /// \var w1
  /// rad/s, angular velocity of sphere 1.
  vec3<T> w1, w2;  ///< rad/s, angular velocity of sphere 2
  /// \var r1
  /// m, radius of sphere 1.
  T r1, r2;        ///< m, radius of sphere 2
  Eigen::Quaternion<T> q1 = Eigen::Quaternion<T>::Identity();  ///< sphere 1's orientation (laws with moments)
  Eigen::Quaternion<T> q2 = Eigen::Quaternion<T>::Identity();  ///< sphere 2's orientation (laws with moments)
};

/// The contact geometry of one step, and the rotation that carries last step's tangential
/// vectors into this step's tangent plane.
template <std::floating_point T>
struct pair_geometry {
  vec3<T> normal;            ///< unit, from sphere 1 to sphere 2
  T distance;                ///< m, centre distance
  T overlap;                 ///< m, r1 + r2 - distance (YADE penetrationDepth; < 0 across a gap)
  vec3<T> orthonormal_axis;  ///< old normal x new normal (YADE ScGeom::precompute)
  vec3<T> twist_axis;        ///< dt/2 (n_old . (w1 + w2)) n_old
  vec3<T> shear_increment;   ///< m, tangential relative displacement of 2 w.r.t. 1 over dt
  /// \var arm1
  /// m, r1 - overlap/2: distance of the centre of sphere 1 to the contact point.
  T arm1, arm2;              ///< m, r2 - overlap/2: distance of the centre of sphere 2 to the contact point
  vec3<T> relative_velocity; ///< m/s, YADE's incident velocity v12 (before removing its normal part)
};

/// |d|, written out so that every path (scalar laws, batched loops, bond creation) rounds it the
/// same way: a force-free bond then starts at exactly zero force in float as in double.
template <std::floating_point T>
inline T pair_distance(const vec3<T>& d) noexcept {
  return std::sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
}

/// Computes the pair geometry from the kinematics and last step's normal (YADE
/// Ig2_Sphere_Sphere_ScGeom::go + ScGeom::precompute + getIncidentVel(avoidGranularRatcheting)).
template <std::floating_point T>
inline pair_geometry<T> compute_pair_geometry(const pair_kinematics<T>& k, const vec3<T>& old_normal,
                                              T dt) noexcept {
  pair_geometry<T> g;
  g.distance = pair_distance(k.d);
  g.normal = k.d * (T(1) / g.distance);
  g.overlap = k.r1 + k.r2 - g.distance;
  // ScGeom::precompute: the axes use the previous normal, then the normal is updated.
  g.orthonormal_axis = old_normal.cross(g.normal);
  g.twist_axis = (dt * T(0.5) * old_normal.dot(k.w1 + k.w2)) * old_normal;
  g.arm1 = k.r1 - T(0.5) * g.overlap;
  g.arm2 = k.r2 - T(0.5) * g.overlap;
  // ScGeom::getIncidentVel with avoidGranularRatcheting (McNamara et al. 2008): branch vectors
  // of the fixed radii and the relative translation scaled by alpha = (R1 + R2) / d,
  // v12 = alpha (v2 - v1) - (R1 w1 + R2 w2) x n.
  const T alpha = (k.r1 + k.r2) / g.distance;
  g.relative_velocity = alpha * (k.v2 - k.v1) - (k.r1 * k.w1 + k.r2 * k.w2).cross(g.normal);
  g.shear_increment = dt * (g.relative_velocity - g.normal.dot(g.relative_velocity) * g.normal);
  return g;
}

/// Carries a tangential vector (shear force) from last step's contact frame into this step's
/// (YADE ScGeom::rotate: two first-order rotations, by the turn of the normal and by the mean
/// spin about the old normal; no re-projection on the tangent plane).
template <std::floating_point T>
inline void rotate_tangential(vec3<T>& v, const pair_geometry<T>& g) noexcept {
  v -= v.cross(g.orthonormal_axis);
  v -= v.cross(g.twist_axis);
}

}  // namespace crush
