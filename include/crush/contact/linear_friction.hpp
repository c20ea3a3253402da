// crush/contact/linear_friction.hpp: the linear frictional contact of unbonded spheres, YADE's
// FrictPhys with Law2_ScGeom_FrictPhys_CundallStrack (Cundall & Strack 1979): Fn = kn overlap,
// incremental shear spring capped by Coulomb friction, no tension.
#pragma once

#include <crush/contact/failure.hpp>
#include <crush/contact/kinematics.hpp>
#include <crush/contact/material.hpp>
#include <crush/core/error.hpp>
#include <crush/contact/concepts.hpp>

#include <cmath>
#include <concepts>

namespace crush {

/// Linear frictional contact law of unbonded spheres (a ContactLaw), YADE's FrictPhys with
/// Law2_ScGeom_FrictPhys_CundallStrack: Fn = kn overlap, shear spring capped by Coulomb friction.
template <std::floating_point T>
struct linear_friction {
  using value_type = T;  ///< the floating-point type of the law
  static constexpr const char* name = "linear_friction";  ///< the law's identifier, for printing

  /// Parameters shared by all contacts.
  struct params_type {
    T tan_friction = std::tan(T(0.5));  ///< tan of the interparticle friction angle

    /// Throws invalid_argument unless tan_friction is finite and >= 0.
    void validate() const { require_non_negative("contact tan(friction angle)", tan_friction); }
  };
  /// Per-contact constants.
  struct contact_type {
    T kn = 0;  ///< N/m
    T ks = 0;  ///< N/m
  };
  /// Per-contact history.
  struct state_type {
    vec3<T> normal = vec3<T>::UnitZ();      ///< last step's unit normal, from sphere 1 to sphere 2
    vec3<T> shear_force = vec3<T>::Zero();  ///< N, tangential force on sphere 2 (sphere 1 gets minus it)
  };

  /// YADE Ip2_FrictMat_FrictMat_FrictPhys: the same harmonic-mean stiffnesses as a bond.
  static contact_type make_contact(const material<T>& m1, T r1, const material<T>& m2, T r2,
                                   const params_type&) noexcept {
    return {yade_normal_stiffness(m1.young, r1, m2.young, r2),
            yade_shear_stiffness(m1.young, r1, m1.poisson, m2.young, r2, m2.poisson)};
  }

  /// The history of a new contact: normal along the current separation, no shear force.
  static state_type make_state(const pair_kinematics<T>& k) noexcept {
    state_type s;
    s.normal = k.d.normalized();
    return s;
  }

  /// Elastic energy stored in the contact (J): kn overlap^2 / 2 + |Fs|^2 / 2ks; 0 when not overlapping.
  static T elastic_energy(const contact_type& c, const state_type& s, T overlap) noexcept {
    if (overlap <= T(0)) return T(0);
    T e = T(0.5) * c.kn * overlap * overlap;
    if (c.ks > T(0)) e += T(0.5) * s.shear_force.squaredNorm() / c.ks;
    return e;
  }

  /// The constant stiffnesses kn, ks (no rolling or twisting stiffness).
  static pair_stiffness<T> stiffness(const contact_type& c, const state_type&, T) noexcept {
    return {c.kn, c.ks, T(0), T(0)};
  }

  /// One step of one contact. A pair that does not overlap exerts nothing; its shear history is
  /// cleared (YADE erases the interaction).
  static pair_response<T> step(const params_type& p, const contact_type& c, state_type& s,
                               const pair_kinematics<T>& k, T dt) noexcept {
    pair_response<T> r;
    const pair_geometry<T> g = compute_pair_geometry(k, s.normal, dt);
    s.normal = g.normal;
    if (g.overlap < T(0)) {  // YADE: -Fn > 0 erases the contact (no tension)
      s.shear_force.setZero();
      r.remove = true;
      return r;
    }
    const T fn = c.kn * g.overlap;
    rotate_tangential(s.shear_force, g);
    s.shear_force -= c.ks * g.shear_increment;
    const T max_fs = fn * p.tan_friction;
    const T fs2 = s.shear_force.squaredNorm();
    if (fs2 > max_fs * max_fs) s.shear_force *= max_fs / std::sqrt(fs2);
    r.force1 = -fn * g.normal - s.shear_force;
    const vec3<T> nxf = -g.normal.cross(s.shear_force);
    r.torque1 = g.arm1 * nxf;
    r.torque2 = g.arm2 * nxf;
    return r;
  }
};

}  // namespace crush
