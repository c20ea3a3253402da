// crush/contact/material.hpp: the material of sub-spheres and platens, and YADE's rules that turn
// materials and radii into contact stiffnesses (Ip2_FrictMat_FrictMat_FrictPhys,
// Ip2_CohFrictMat_CohFrictMat_CohFrictPhys; the paper's Eq. 5).
#pragma once

#include <crush/core/error.hpp>

#include <cmath>
#include <concepts>
#include <numbers>

namespace crush {

/// Elastic and frictional properties of a DEM material, in YADE's conventions.
template <std::floating_point T>
struct material {
  T young = T(100e6);           ///< Pa: YADE's "young", a contact modulus, not the bulk material's
  T poisson = T(0.25);          ///< YADE's "poisson": the ratio ks/kn, not an elastic Poisson ratio
  T density = T(2650);          ///< kg/m^3
  T friction_angle = T(0.5);    ///< rad (YADE default 0.5 rad = 28.6 deg)

  /// Throws invalid_argument unless young and density are finite and > 0, poisson is finite and
  /// >= 0 and friction_angle is in [0, pi/2]; `what` names the material in the message.
  void validate(const char* what = "material") const {
    require_positive(detail::cat(what, " Young's modulus"), young, "Pa");
    require_non_negative(detail::cat(what, " stiffness ratio (poisson)"), poisson);
    require_positive(detail::cat(what, " density"), density, "kg/m^3");
    require_in_range(detail::cat(what, " friction angle"), friction_angle, T(0),
                     std::numbers::pi_v<T> / T(2), "rad");
  }
};

/// Normal stiffness of a contact of two spheres, YADE: kn = 2 E1 R1 E2 R2 / (E1 R1 + E2 R2)
/// (paper Eq. 5; kn = E R for equal spheres). N/m.
template <std::floating_point T>
constexpr T yade_normal_stiffness(T e1, T r1, T e2, T r2) noexcept {
  return T(2) * e1 * r1 * e2 * r2 / (e1 * r1 + e2 * r2);
}

/// Shear stiffness, YADE: ks = 2 E1 R1 v1 E2 R2 v2 / (E1 R1 v1 + E2 R2 v2) with v the "poisson"
/// ratios (ks = v kn for equal spheres); 0 if either ratio is 0. N/m.
template <std::floating_point T>
constexpr T yade_shear_stiffness(T e1, T r1, T v1, T e2, T r2, T v2) noexcept {
  const T a = e1 * r1 * v1;
  const T b = e2 * r2 * v2;
  return a + b > T(0) ? T(2) * a * b / (a + b) : T(0);
}

/// Normal stiffness of a sphere against a flat platen (YADE's wall/box contact uses the sphere
/// radius on both sides): kn = 2 Ep Es R / (Ep + Es), which is 2 Es R for a rigid platen.
template <std::floating_point T>
constexpr T yade_platen_stiffness(T e_platen, T e_sphere, T r) noexcept {
  if (std::isinf(e_platen)) return T(2) * e_sphere * r;
  return T(2) * e_platen * e_sphere * r / (e_platen + e_sphere);
}

/// Mass of a homogeneous sphere of density rho (kg/m^3) and radius r (m): m = 4/3 pi rho R^3, kg.
template <std::floating_point T>
constexpr T sphere_mass(T density, T r) noexcept {
  return T(4) / T(3) * std::numbers::pi_v<T> * density * r * r * r;
}
/// Moment of inertia of a homogeneous sphere of mass m (kg) and radius r (m): I = 2/5 m R^2, kg m^2.
template <std::floating_point T>
constexpr T sphere_inertia(T mass, T r) noexcept {
  return T(2) / T(5) * mass * r * r;
}

}  // namespace crush
