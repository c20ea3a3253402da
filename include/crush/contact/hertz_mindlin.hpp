// crush/contact/hertz_mindlin.hpp: the Hertz-Mindlin contact of unbonded elastic spheres
// (Hertz 1882; Mindlin & Deresiewicz 1953, no-slip tangential stiffness; as in Di Renzo &
// Di Maio 2004 and LAMMPS granular "hertz/material" + "mindlin"): Fn = 4/3 E* sqrt(R*) d^1.5,
// ks = 8 G* a with a = sqrt(R* d), incremental shear capped by Coulomb friction.
#pragma once

#include <crush/contact/concepts.hpp>
#include <crush/contact/kinematics.hpp>
#include <crush/contact/material.hpp>
#include <crush/core/error.hpp>

#include <cmath>
#include <concepts>

namespace crush {

/// Hertz-Mindlin contact law of unbonded elastic spheres (a ContactLaw): Fn = 4/3 E* sqrt(R*) d^1.5,
/// no-slip tangential stiffness ks = 8 G* a, shear capped by Coulomb friction; no tension.
template <std::floating_point T>
struct hertz_mindlin {
  using value_type = T;  ///< the floating-point type of the law
  static constexpr const char* name = "hertz_mindlin";  ///< the law's identifier, for printing

  /// Parameters shared by all contacts.
  struct params_type {
    T poisson_ratio = T(0.25);          ///< the elastic Poisson ratio (not YADE's ks/kn)
    T tan_friction = std::tan(T(0.5));  ///< tan of the interparticle friction angle (default 0.5 rad)

    /// Throws invalid_argument unless -1 < poisson_ratio < 0.5 and tan_friction is finite and >= 0.
    void validate() const {
      if (!(poisson_ratio > T(-1) && poisson_ratio < T(0.5)))  // where E* and G* are positive
        throw invalid_argument(detail::cat("Hertz-Mindlin Poisson ratio must be in (-1, 0.5), got ", poisson_ratio));
      require_non_negative("contact tan(friction angle)", tan_friction);
    }
  };
  /// Per-contact constants: effective modulus and radius.
  struct contact_type {
    T e_star = 0;  ///< Pa, 1/E* = (1 - v1^2)/E1 + (1 - v2^2)/E2
    T g_star = 0;  ///< Pa, 1/G* = 2(2 - v1)(1 + v1)/E1 + 2(2 - v2)(1 + v2)/E2
    T r_star = 0;  ///< m, R1 R2 / (R1 + R2)
  };
  /// Per-contact history.
  struct state_type {
    vec3<T> normal = vec3<T>::UnitZ();      ///< last step's unit normal, from sphere 1 to sphere 2
    vec3<T> shear_force = vec3<T>::Zero();  ///< N, tangential force on sphere 2 (sphere 1 gets minus it)
  };

  /// The constants of a contact of spheres of radii r1, r2 (m). Uses the materials' Young's moduli
  /// and `p.poisson_ratio` for both spheres (material::poisson, YADE's ks/kn, is ignored).
  static contact_type make_contact(const material<T>& m1, T r1, const material<T>& m2, T r2,
                                   const params_type& p) noexcept {
    const T v = p.poisson_ratio;
    contact_type c;
    c.e_star = T(1) / ((T(1) - v * v) / m1.young + (T(1) - v * v) / m2.young);
    c.g_star = T(1) / (T(2) * (T(2) - v) * (T(1) + v) / m1.young + T(2) * (T(2) - v) * (T(1) + v) / m2.young);
    c.r_star = r1 * r2 / (r1 + r2);
    return c;
  }
  /// The history of a new contact: normal along the current separation, no shear force.
  static state_type make_state(const pair_kinematics<T>& k) noexcept {
    state_type s;
    s.normal = k.d.normalized();
    return s;
  }
  /// Tangent stiffnesses at `overlap` (m): kn = 2 E* a, ks = 8 G* a with a = sqrt(R* overlap); all 0
  /// when not overlapping.
  static pair_stiffness<T> stiffness(const contact_type& c, const state_type&, T overlap) noexcept {
    if (overlap <= T(0)) return {};
    const T a = std::sqrt(c.r_star * overlap);  // contact radius
    return {T(2) * c.e_star * a, T(8) * c.g_star * a, T(0), T(0)};
  }
  /// Elastic energy stored in the contact (J): 8/15 E* sqrt(R*) d^2.5 + |Fs|^2 / 2ks; 0 when not
  /// overlapping.
  static T elastic_energy(const contact_type& c, const state_type& s, T overlap) noexcept {
    if (overlap <= T(0)) return T(0);
    // Normal: integral of 4/3 E* sqrt(R*) d^1.5 = 8/15 E* sqrt(R*) d^2.5.
    T e = T(8) / T(15) * c.e_star * std::sqrt(c.r_star) * overlap * overlap * std::sqrt(overlap);
    const T ks = stiffness(c, s, overlap).ks;
    if (ks > T(0)) e += T(0.5) * s.shear_force.squaredNorm() / ks;
    return e;
  }

  /// One step of one contact over `dt` (s). A pair that does not overlap exerts nothing; its shear
  /// history is cleared and the response asks for its removal.
  static pair_response<T> step(const params_type& p, const contact_type& c, state_type& s,
                               const pair_kinematics<T>& k, T dt) noexcept {
    pair_response<T> r;
    const pair_geometry<T> g = compute_pair_geometry(k, s.normal, dt);
    s.normal = g.normal;
    if (g.overlap < T(0)) {
      s.shear_force.setZero();
      r.remove = true;
      return r;
    }
    const T a = std::sqrt(c.r_star * g.overlap);
    const T fn = T(4) / T(3) * c.e_star * a * g.overlap;  // 4/3 E* sqrt(R*) d^(3/2)
    rotate_tangential(s.shear_force, g);
    s.shear_force -= (T(8) * c.g_star * a) * g.shear_increment;
    const T cap = fn * p.tan_friction;
    const T f2 = s.shear_force.squaredNorm();
    if (f2 > cap * cap) s.shear_force *= cap / std::sqrt(f2);
    r.force1 = -fn * g.normal - s.shear_force;
    const vec3<T> nxf = -g.normal.cross(s.shear_force);
    r.torque1 = g.arm1 * nxf;
    r.torque2 = g.arm2 * nxf;
    return r;
  }
};

}  // namespace crush
