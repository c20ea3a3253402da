// crush/contact/parallel_bond.hpp: the Potyondy-Cundall parallel bond (Potyondy & Cundall 2004,
// "A bonded-particle model for rock", Int. J. Rock Mech. Min. Sci. 41:1329): an elastic beam of
// radius R = lambda min(R1,R2) in parallel with a linear frictional contact; it breaks when the
// maximum tensile or shear stress on its cross-section reaches its strength.
#pragma once

#include <crush/contact/concepts.hpp>
#include <crush/contact/failure.hpp>
#include <crush/contact/kinematics.hpp>
#include <crush/contact/material.hpp>
#include <crush/core/error.hpp>
#include <crush/core/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <numbers>

namespace crush {

/// Potyondy-Cundall parallel bond law (a BondLaw): an elastic beam of radius lambda min(R1, R2) that
/// carries force and moments, in parallel with a linear frictional contact; breaks on the maximum
/// tensile or shear stress of its cross-section.
template <std::floating_point T>
struct parallel_bond {
  using value_type = T;  ///< the floating-point type of the law
  static constexpr bool has_moments = true;  ///< the beam carries bending and twisting moments
  static constexpr const char* name = "parallel_bond";  ///< the law's identifier, for printing

  /// Parameters shared by all bonds.
  struct params_type {
    T radius_multiplier = T(1);   ///< lambda: bond radius / min(R1, R2)
    T bond_young = T(0);          ///< Pa, E of the bond (kn_bar = E / (R1 + R2)); 0: the spheres' E
    T stiffness_ratio = T(4);     ///< kn_bar / ks_bar (4: the same ks/kn = 0.25 as YADE's default)
    T tan_friction = std::tan(T(0.5));  ///< of the parallel linear contact

    /// Throws invalid_argument unless radius_multiplier and stiffness_ratio are finite and > 0 and
    /// bond_young and tan_friction are finite and >= 0.
    void validate() const {
      require_positive("parallel bond radius multiplier", radius_multiplier);
      require_non_negative("parallel bond Young's modulus", bond_young, "Pa");
      require_positive("parallel bond stiffness ratio kn/ks", stiffness_ratio);
      require_non_negative("parallel bond tan(friction angle)", tan_friction);
    }
  };

  /// Per-bond constants: beam radius R = lambda min(R1, R2), area A = pi R^2, moment of inertia
  /// I = pi R^4 / 4 and polar moment J = 2 I.
  struct bond_type {
    /// \var kn_bar
    /// Pa/m, normal stiffness per unit area of the beam.
    T kn_bar = 0, ks_bar = 0;   ///< Pa/m, shear stiffness per unit area (P&C Eq. 8-9)
    /// \var area
    /// m^2, cross-section A of the beam.
    /// \var inertia
    /// m^4, moment of inertia I of the cross-section.
    /// \var polar
    /// m^4, polar moment J of the cross-section.
    T area = 0, inertia = 0, polar = 0, radius = 0;  ///< m, beam radius R
    /// \var sigma_c
    /// Pa, tensile strength of the beam.
    T sigma_c = 0, tau_c = 0;   ///< Pa, shear strength of the beam
    /// \var kn
    /// N/m, normal stiffness of the parallel linear contact.
    T kn = 0, ks = 0;           ///< N/m, shear stiffness of the parallel linear contact
  };

  /// Per-bond history.
  struct state_type {
    vec3<T> normal = vec3<T>::UnitZ();  ///< last step's unit normal, from sphere 1 to sphere 2
    T overlap = 0;                             ///< m, last step's (for the normal increment)
    T fn = 0;                                  ///< N, bond normal force (> 0 compression)
    vec3<T> fs = vec3<T>::Zero();              ///< N, bond shear force
    vec3<T> m_twist = vec3<T>::Zero();         ///< N m, along the normal
    vec3<T> m_bend = vec3<T>::Zero();          ///< N m, in the tangent plane
    vec3<T> contact_fs = vec3<T>::Zero();      ///< N, shear force of the parallel contact
  };

  /// Strengths arrive as forces made by the YADE area rule (C min(R1,R2)^2); the parallel bond
  /// takes C back as its tensile and shear strengths (Pa).
  static bond_type make_bond(const material<T>& m1, T r1, const material<T>& m2, T r2, T normal_strength,
                             T shear_strength, const params_type& p) noexcept {
    bond_type b;
    const T rmin = std::min(r1, r2);
    b.radius = p.radius_multiplier * rmin;
    b.area = std::numbers::pi_v<T> * b.radius * b.radius;  // P&C Eq. 10
    b.inertia = T(0.25) * std::numbers::pi_v<T> * b.radius * b.radius * b.radius * b.radius;
    b.polar = T(2) * b.inertia;
    const T e = p.bond_young > T(0) ? p.bond_young : T(0.5) * (m1.young + m2.young);
    b.kn_bar = e / (r1 + r2);
    b.ks_bar = b.kn_bar / p.stiffness_ratio;
    b.sigma_c = normal_strength / (rmin * rmin);
    b.tau_c = shear_strength / (rmin * rmin);
    b.kn = yade_normal_stiffness(m1.young, r1, m2.young, r2);
    b.ks = yade_shear_stiffness(m1.young, r1, m1.poisson, m2.young, r2, m2.poisson);
    return b;
  }

  /// The beam is made unloaded in the current configuration (incremental law: force-free).
  static state_type make_state(const pair_kinematics<T>& k, const params_type& = {}) noexcept {
    state_type s;
    const T dist = pair_distance(k.d);
    s.normal = k.d * (T(1) / dist);
    s.overlap = k.r1 + k.r2 - dist;
    return s;
  }

  /// Elastic energy (J) of the beam (normal, shear, bending, twisting) plus that of the parallel
  /// contact when `overlap` (m) > 0.
  static T elastic_energy(const bond_type& b, const state_type& s, T overlap) noexcept {
    T e = T(0.5) * s.fn * s.fn / (b.kn_bar * b.area) + T(0.5) * s.fs.squaredNorm() / (b.ks_bar * b.area) +
          T(0.5) * s.m_bend.squaredNorm() / (b.kn_bar * b.inertia) + T(0.5) * s.m_twist.squaredNorm() / (b.ks_bar * b.polar);
    if (overlap > T(0)) e += T(0.5) * b.kn * overlap * overlap + T(0.5) * s.contact_fs.squaredNorm() / b.ks;
    return e;
  }

  /// Beam plus parallel contact: kn = kn_bar A + kn, ks = ks_bar A + ks, kr = kn_bar I, ktw = ks_bar J.
  static pair_stiffness<T> stiffness(const bond_type& b, const state_type&) noexcept {
    return {b.kn_bar * b.area + b.kn, b.ks_bar * b.area + b.ks, b.kn_bar * b.inertia, b.ks_bar * b.polar};
  }
  /// Always true: a broken bond is removed (pair_response::remove), so a live state is intact.
  static bool intact(const state_type&) noexcept { return true; }  // a broken bond is removed

  /// One step (P&C 2004, Eqs. 11-15): increments of force and moment, maximum stresses
  /// sigma = -Fn/A + |Mb| R / I, tau = |Fs|/A + |Mt| R / J, then the criterion.
  template <class Criterion>
  static pair_response<T> step(const params_type& p, bond_type& b, state_type& s, const pair_kinematics<T>& k,
                               T dt, const Criterion& criterion) noexcept {
    pair_response<T> r;
    const pair_geometry<T> g = compute_pair_geometry(k, s.normal, dt);
    s.normal = g.normal;
    s.fn += b.kn_bar * b.area * (g.overlap - s.overlap);
    s.overlap = g.overlap;
    rotate_tangential(s.fs, g);
    s.fs -= b.ks_bar * b.area * g.shear_increment;
    const vec3<T> dtheta = dt * (k.w2 - k.w1);
    const vec3<T> dtwist = g.normal.dot(dtheta) * g.normal;
    s.m_twist = g.normal.dot(s.m_twist) * g.normal - b.ks_bar * b.polar * dtwist;
    rotate_tangential(s.m_bend, g);
    s.m_bend -= b.kn_bar * b.inertia * (dtheta - dtwist);

    const T sigma = -s.fn / b.area + s.m_bend.norm() * b.radius / b.inertia;
    const T tau = s.fs.norm() / b.area + s.m_twist.norm() * b.radius / b.polar;
    const failure_mode mode = criterion(bond_demand<T>{sigma, b.sigma_c, tau, b.tau_c});
    if (mode != failure_mode::intact) {  // the beam is gone; the pair lives on as a contact
      r.broke = mode;
      r.remove = true;
      return r;
    }
    vec3<T> f1 = -s.fn * g.normal - s.fs;
    vec3<T> shear_total = s.fs;
    if (g.overlap > T(0)) {  // the parallel linear frictional contact
      const T fc = b.kn * g.overlap;
      rotate_tangential(s.contact_fs, g);
      s.contact_fs -= b.ks * g.shear_increment;
      const T cap = fc * p.tan_friction;
      const T f2 = s.contact_fs.squaredNorm();
      if (f2 > cap * cap) s.contact_fs *= cap / std::sqrt(f2);
      f1 += -fc * g.normal - s.contact_fs;
      shear_total += s.contact_fs;
    } else {
      s.contact_fs.setZero();
    }
    r.force1 = f1;
    const vec3<T> nxf = -g.normal.cross(shear_total);
    const vec3<T> moment = s.m_twist + s.m_bend;
    r.torque1 = g.arm1 * nxf - moment;
    r.torque2 = g.arm2 * nxf + moment;
    return r;
  }
};

}  // namespace crush
