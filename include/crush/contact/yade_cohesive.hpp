// crush/contact/yade_cohesive.hpp: YADE's cohesive-frictional bond law (Ip2_CohFrictMat_CohFrictMat
// _CohFrictPhys + Law2_ScGeom6D_CohFrictPhys_CohesionMoment, YADE 2023.02a; docs/yade-reference.md
// sections 5-6): normal and incremental shear springs, optional bending and twisting moments,
// fragile breakage, frictional contact after a shear break.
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

namespace crush {

/// The reference state of a new bond.
enum class bond_reference {
  force_free,  ///< Fn = kn (u_n - u_n at bonding): bonding changes no force (the default)
  yade_stock,  ///< Fn = kn u_n, as stock YADE: bonds made across a gap start in tension
};

/// YADE's cohesive-frictional law. `Moments` adds YADE's bending and twisting springs (total
/// form, from the relative orientation since bonding); they never break a bond (as in YADE).
template <std::floating_point T, bool Moments = false>
struct yade_cohesive {
  using value_type = T;  ///< the floating-point type of the law
  static constexpr bool has_moments = Moments;  ///< the bond exerts bending and twisting moments
  static constexpr bool needs_orientation = Moments;  ///< step() reads pair_kinematics::q1, q2
  /// The law's identifier, for printing.
  static constexpr const char* name = Moments ? "yade_cohesive_moments" : "yade_cohesive";

  /// Parameters shared by all bonds.
  struct params_type {
    T tan_friction = std::tan(T(0.5));       ///< tan of the friction angle (YADE default 0.5 rad)
    bool cohesion_disables_friction = false;  ///< YADE default: friction adds to shear adhesion
    T alpha_kr = T(2);                        ///< YADE alphaKr: kr = alpha_kr ks R1 R2
    T alpha_ktw = T(2);                       ///< YADE alphaKtw: ktw = alpha_ktw ks R1 R2
    bond_reference reference = bond_reference::force_free;  ///< the force-free state of a new bond

    /// Throws invalid_argument unless tan_friction, alpha_kr and alpha_ktw are finite and >= 0.
    void validate() const {
      require_non_negative("bond tan(friction angle)", tan_friction);
      require_non_negative("bond alpha_kr", alpha_kr);
      require_non_negative("bond alpha_ktw", alpha_ktw);
    }
  };

  /// Per-bond constants of one test.
  struct bond_type {
    T kn = 0;                ///< N/m
    T ks = 0;                ///< N/m
    T normal_adhesion = 0;   ///< N, tensile strength (0: a flaw)
    T shear_adhesion = 0;    ///< N, shear strength
    T kr = 0;                ///< N m/rad (moments only)
    T ktw = 0;               ///< N m/rad (moments only)
  };

  /// Per-bond history.
  struct state_type {
    vec3<T> normal = vec3<T>::UnitZ();       ///< last step's unit normal
    vec3<T> shear_force = vec3<T>::Zero();   ///< N
    T unp = 0;                  ///< m, overlap of the force-free state (YADE CohFrictPhys::unp)
    bool cohesion_broken = false;  ///< broken in shear: now a cohesionless frictional contact
  };

  /// The constants of a bond between spheres of radii r1, r2 (YADE Ip2_CohFrictMat_CohFrictMat
  /// _CohFrictPhys: harmonic-mean stiffnesses, kr = alphaKr ks R1 R2; strengths in N).
  static bond_type make_bond(const material<T>& m1, T r1, const material<T>& m2, T r2,
                             T normal_strength, T shear_strength, const params_type& p) noexcept {
    bond_type b;
    b.kn = yade_normal_stiffness(m1.young, r1, m2.young, r2);
    b.ks = yade_shear_stiffness(m1.young, r1, m1.poisson, m2.young, r2, m2.poisson);
    b.normal_adhesion = normal_strength;
    b.shear_adhesion = shear_strength;
    if constexpr (Moments) {
      b.kr = p.alpha_kr * b.ks * r1 * r2;
      b.ktw = p.alpha_ktw * b.ks * r1 * r2;
    }
    return b;
  }

  /// The state of a bond made now. Force-free by default: its reference overlap is the current
  /// one, so bonding moves nothing (DESIGN.md 3, item 5); stock YADE keeps unp = 0.
  static state_type make_state(const pair_kinematics<T>& k, const params_type& p = {}) noexcept {
    state_type s;
    const T dist = pair_distance(k.d);
    s.normal = k.d * (T(1) / dist);
    s.unp = p.reference == bond_reference::force_free ? k.r1 + k.r2 - dist : T(0);
    return s;
  }

  /// Elastic energy stored in the bond (J): Fn^2/2kn + |Fs|^2/2ks.
  static T elastic_energy(const bond_type& b, const state_type& s, T overlap) noexcept {
    const T fn = b.kn * (overlap - s.unp);
    T e = T(0.5) * fn * fn / b.kn;
    if (b.ks > T(0)) e += T(0.5) * s.shear_force.squaredNorm() / b.ks;
    return e;
  }

  /// kn, ks and, while cohesive, kr and ktw (0 without moments or once broken).
  static pair_stiffness<T> stiffness(const bond_type& b, const state_type& s) noexcept {
    if (s.cohesion_broken) return {b.kn, b.ks, T(0), T(0)};
    return {b.kn, b.ks, b.kr, b.ktw};
  }
  /// False once the bond has lost its cohesion in shear (it then acts as a frictional contact).
  static bool intact(const state_type& s) noexcept { return !s.cohesion_broken; }

  /// YADE SetBreakingState: the bond becomes a cohesionless frictional contact.
  static void lose_cohesion(bond_type& b, state_type& s) noexcept {
    s.cohesion_broken = true;
    b.normal_adhesion = T(0);
    b.shear_adhesion = T(0);
  }

  /// One step of one bond: YADE Law2_ScGeom6D_CohFrictPhys_CohesionMoment::go with fragile bonds,
  /// the failure decided by `criterion` (tension_or_shear reproduces YADE).
  template <class Criterion>
  static pair_response<T> step(const params_type& p, bond_type& b, state_type& s,
                               const pair_kinematics<T>& k, T dt, const Criterion& criterion) noexcept {
    pair_response<T> r;
    const pair_geometry<T> g = compute_pair_geometry(k, s.normal, dt);
    s.normal = g.normal;
    T fn = b.kn * (g.overlap - s.unp);  // > 0 in compression

    // A frictional contact left by a shear break: YADE's tension test with a_n = 0 erases it.
    if (s.cohesion_broken && -fn > T(0)) {
      r.remove = true;
      return r;
    }
    rotate_tangential(s.shear_force, g);
    s.shear_force -= b.ks * g.shear_increment;
    const T fs2 = s.shear_force.squaredNorm();
    T max_fs = b.shear_adhesion;
    if (!p.cohesion_disables_friction || max_fs == T(0)) max_fs += fn * p.tan_friction;
    max_fs = std::max(T(0), max_fs);

    if (!s.cohesion_broken) {
      // The common case, both demands below their capacities, needs no square root when the
      // criterion is known to hold a bond there (detail::holds_below_capacity).
      const bool quiet = detail::holds_below_capacity(criterion) && -fn <= b.normal_adhesion &&
                         fs2 <= max_fs * max_fs;
      const failure_mode mode =
          quiet ? failure_mode::intact
                : criterion(bond_demand<T>{-fn, b.normal_adhesion, std::sqrt(fs2), max_fs});
      if (mode == failure_mode::tension) {  // YADE: erased at once, no force this step
        r.broke = failure_mode::tension;
        r.remove = true;
        return r;
      }
      if (mode == failure_mode::shear) {  // YADE SetBreakingState: cohesion lost, friction stays
        r.broke = failure_mode::shear;
        lose_cohesion(b, s);
        max_fs = std::max(T(0), fn * p.tan_friction);
      } else if (-fn > b.normal_adhesion) {
        // Intact beyond its tensile capacity (a criterion that needs more than tension, e.g.
        // tension_and_shear): the bond yields in tension, as YADE's non-fragile law does.
        s.unp = g.overlap + b.normal_adhesion / b.kn;
        fn = -b.normal_adhesion;
      }
    }
    T normal_force = fn;
    if (fs2 > max_fs * max_fs) {  // Coulomb slip (or the post-break limit); no tension once sliding
      s.shear_force *= max_fs / std::sqrt(fs2);
      if (fn < T(0)) normal_force = T(0);
    }
    // YADE applyForceAtContactPoint(-Fn n - Fs): lever arms R - u_n/2 along the normal.
    r.force1 = -normal_force * g.normal - s.shear_force;
    const vec3<T> nxf = -g.normal.cross(s.shear_force);  // n x force1
    r.torque1 = g.arm1 * nxf;
    r.torque2 = g.arm2 * nxf;

    if constexpr (Moments) {
      if (!s.cohesion_broken) {
        const relative_rotation rot = rotation_since_bonding(k, g.normal);
        const vec3<T> moment = (b.ktw * rot.twist) * g.normal + b.kr * rot.bending;  // Mt + Mb
        r.torque1 -= moment;
        r.torque2 += moment;
      }
    }
    return r;
  }

  /// Energy of the bending and twisting springs (J), kr |bending|^2 / 2 + ktw twist^2 / 2; 0 once
  /// the cohesion is lost. Only with moments; scene::elastic_energy adds it to elastic_energy().
  static T rotational_energy(const bond_type& b, const state_type& s, const pair_kinematics<T>& k) noexcept
    requires Moments
  {
    if (s.cohesion_broken) return T(0);
    const relative_rotation rot = rotation_since_bonding(k, s.normal);
    return T(0.5) * (b.kr * rot.bending.squaredNorm() + b.ktw * rot.twist * rot.twist);
  }

 private:
  struct relative_rotation {
    T twist;          // rad, about the normal
    vec3<T> bending;  // rad, the rotation vector's part normal to the contact normal
  };
  // ScGeom6D::precomputeRotations (total form): the relative rotation since bonding, with the
  // initial orientations the identity (scenes start unrotated), split about the unit normal n.
  static relative_rotation rotation_since_bonding(const pair_kinematics<T>& k, const vec3<T>& n) noexcept {
    Eigen::Quaternion<T> delta = k.q1 * k.q2.conjugate();
    delta.normalize();
    Eigen::AngleAxis<T> aa(delta);
    T angle = aa.angle();
    if (std::isnan(angle)) angle = T(0);
    const T twist = angle * aa.axis().dot(n);
    return {twist, angle * aa.axis() - twist * n};
  }
};

}  // namespace crush
