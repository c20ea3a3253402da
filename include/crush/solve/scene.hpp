// crush/solve/scene.hpp: the DEM scene of a diametral test: sub-spheres, bonds, unbonded
// contacts and two rigid platens normal to z; computes forces as YADE's InteractionLoop does.
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/contact/concepts.hpp>
#include <crush/contact/failure.hpp>
#include <crush/contact/kinematics.hpp>
#include <crush/contact/linear_friction.hpp>
#include <crush/contact/material.hpp>
#include <crush/contact/yade_cohesive.hpp>
#include <crush/core/error.hpp>
#include <crush/core/vec3.hpp>
#include <crush/solve/bond_set.hpp>
#include <crush/solve/features.hpp>
#include <crush/solve/neighbors.hpp>
#include <crush/solve/yade_cohesive_batch.hpp>
#include <crush/strength/bond_strengths.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

namespace crush {

namespace detail {
/// The strengths of a bond's constants, whatever the law calls them.
template <class C>
auto tension_capacity(const C& c) {
  if constexpr (requires { c.normal_adhesion; }) return c.normal_adhesion;
  else return c.sigma_c;
}
template <class C>
auto shear_capacity(const C& c) {
  if constexpr (requires { c.shear_adhesion; }) return c.shear_adhesion;
  else return c.tau_c;
}

template <class L>
constexpr bool needs_orientation() {
  if constexpr (requires { L::needs_orientation; })
    return L::needs_orientation;
  else
    return false;
}
}  // namespace detail

/// One bond that broke: which, when, how and where.
template <std::floating_point T>
struct break_event {
  std::uint32_t bond = 0;  ///< index into agglomerate::bonds
  std::uint64_t step = 0;                    ///< the scene's step_count() when it broke
  failure_mode mode = failure_mode::intact;  ///< tension or shear, as the criterion decided
  vec3<T> position = vec3<T>::Zero();  ///< m, midpoint of the two centres
};

/// Physical parameters of a scene.
template <std::floating_point T, class Bond, class Contact>
struct scene_parameters {
  material<T> spheres{};                    ///< sub-sphere material
  T platen_young = T(1e12);                 ///< Pa; +inf for perfectly rigid platens
  T platen_friction_angle = T(0);           ///< rad; used when platen_friction is on
  typename Bond::params_type bond{};     ///< bond law parameters
  typename Contact::params_type contact{};  ///< unbonded contact law parameters
  vec3<T> gravity{T(0), T(0), T(-9.81)};    ///< m/s^2; used when gravity is on
  T verlet_skin = T(0.3);                   ///< fraction of the smallest radius

  /// Throws crush::invalid_argument if a parameter is out of range (the laws' own included).
  void validate() const {
    spheres.validate("sub-sphere material");
    if (!(platen_young > T(0)) || std::isnan(platen_young))
      throw invalid_argument(detail::cat("platen Young's modulus must be > 0, got ", platen_young, " Pa"));
    require_in_range("platen friction angle", platen_friction_angle, T(0), T(1.5707963), "rad");
    require_positive("Verlet skin fraction", verlet_skin);
    if constexpr (requires { bond.validate(); }) bond.validate();
    if constexpr (requires { contact.validate(); }) contact.validate();
  }
};

/// The state of the sub-spheres (structure of arrays). A position is a reference position plus a
/// displacement, x = x0 + u: the displacements of a compression test are small, so storing them
/// apart keeps their resolution in float (a 1e-12 m step is lost against 3e-4 m in float, not
/// against 1e-6 m). Rotational state exists only when the scene has rotations.
template <std::floating_point T, bool Rotations, bool Orientations = false>
struct particle_state {
  static_assert(Rotations || !Orientations, "orientations need rotational degrees of freedom");
  static constexpr bool has_rotations = Rotations;        ///< w, torque, inertia are present
  static constexpr bool has_orientations = Orientations;  ///< q is present
  /// V with rotations, an empty placeholder without.
  template <class V>
  using if_rot = std::conditional_t<Rotations, V, detail::absent>;

  std::vector<vec3<T>> x0;   ///< m, reference positions (the agglomerate's)
  std::vector<vec3<T>> u;    ///< m, displacements from x0
  std::vector<vec3<T>> v;    ///< m/s
  std::vector<vec3<T>> f;    ///< N
  std::vector<T> radius;     ///< m
  std::vector<T> mass;       ///< kg
  std::vector<T> inv_mass;   ///< 1/kg
  [[no_unique_address]] if_rot<std::vector<vec3<T>>> w;        ///< rad/s
  [[no_unique_address]] if_rot<std::vector<vec3<T>>> torque;   ///< N m
  [[no_unique_address]] if_rot<std::vector<T>> inertia;        ///< kg m^2
  [[no_unique_address]] if_rot<std::vector<T>> inv_inertia;    ///< 1/(kg m^2)
  /// Orientations (unit quaternions, identity at the start); only when the bond law needs them.
  [[no_unique_address]] std::conditional_t<Orientations, std::vector<Eigen::Quaternion<T>>, detail::absent> q;

  /// Number of sub-spheres.
  std::size_t size() const noexcept { return x0.size(); }
  /// Current centre of sphere s, x0 + u (m).
  vec3<T> position(std::size_t s) const noexcept { return x0[s] + u[s]; }
  /// Moves sphere s's centre to x (m) by setting its displacement.
  void set_position(std::size_t s, const vec3<T>& x) noexcept { u[s] = x - x0[s]; }
  /// Centre of sphere j minus centre of sphere i, from the displacements.
  vec3<T> separation(std::size_t i, std::size_t j) const noexcept {
    return (x0[j] - x0[i]) + (u[j] - u[i]);
  }
};

/// The scene. Bond and Contact are pair laws (crush/contact); Criterion decides breaks.
template <std::floating_point T, scene_features Features, class Bond, class Criterion,
          class Contact = linear_friction<T>>
class scene {
 public:
  using value_type = T;                                   ///< scalar type
  using bond_law = Bond;                                  ///< pair law of the bonds
  using contact_law = Contact;                            ///< pair law of the unbonded contacts
  using criterion_type = Criterion;                       ///< failure criterion of the bonds
  using parameters = scene_parameters<T, Bond, Contact>;  ///< physical parameters
  static constexpr scene_features features = Features;    ///< what the scene models

  static_assert(crush::BondLaw<Bond>, "the bond law must satisfy crush::BondLaw (crush/contact/concepts.hpp)");
  static_assert(crush::ContactLaw<Contact>, "the contact law must satisfy crush::ContactLaw (crush/contact/concepts.hpp)");
  static_assert(std::is_same_v<typename Bond::value_type, T>, "bond law scalar must match the scene's");
  static_assert(FailureCriterion<Criterion, T>, "Criterion must satisfy crush::FailureCriterion");
  /// Whether the spheres carry orientations (the bond law needs them: moments).
  static constexpr bool orientations = detail::needs_orientation<Bond>();
  static_assert(!orientations || Features.rotations,
                "a bond law with moments needs a scene with rotations (scene_features::rotations)");
  using particles_type = particle_state<T, Features.rotations, orientations>;  ///< the sub-spheres' state

  /// Builds the scene of one test: the agglomerate's spheres at rest, its bonds made force-free
  /// with the given strengths (N), platens touching the grain at its lowest and highest points.
  scene(const agglomerate<T>& grain, const bond_strengths<T>& strengths, const parameters& params,
        Criterion criterion = {})
      : params_(params), criterion_(criterion) {
    params_.validate();
    grain.validate();
    strengths.validate(grain.bond_count());
    if (grain.size() == 0) throw invalid_argument("scene: the agglomerate has no sub-spheres");
    init_particles(grain);
    init_bonds(grain, strengths);
    init_platens();
    if constexpr (Features.unbonded_contacts) rebuild_contacts(p_.u, false);
  }

  // ---- state --------------------------------------------------------------------------------
  /// The sub-spheres' state (solvers integrate it in place).
  particles_type& particles() noexcept { return p_; }
  /// The sub-spheres' state.
  const particles_type& particles() const noexcept { return p_; }
  /// The physical parameters (validated).
  const parameters& params() const noexcept { return params_; }

  /// z of the top platen's face (m). Platen faces: z = start + offset; the offsets are what moves
  /// (small numbers, for float).
  T top_platen() const noexcept { return z_top0_ + du_top_; }
  T bottom_platen() const noexcept { return z_bottom0_ + du_bottom_; }  ///< m, z of the bottom platen's face
  T top_offset() const noexcept { return du_top_; }  ///< m, < 0 once the platen has moved down
  T bottom_offset() const noexcept { return du_bottom_; }  ///< m, > 0 once the platen has moved up
  void set_top_platen(T z) noexcept { set_top_offset(z - z_top0_); }  ///< moves the top face to z (m)
  void set_bottom_platen(T z) noexcept { du_bottom_ = z - z_bottom0_; }  ///< moves the bottom face to z (m)
  /// Sets the top offset (m) and clears the compensation carry of drift_platens().
  void set_top_offset(T du) noexcept {
    du_top_ = du;
    du_top_carry_ = T(0);
  }
  /// Overlap of sphere s with the top platen (m; > 0 in contact).
  T top_overlap(std::size_t s) const noexcept { return (p_.u[s].z() - du_top_) - gap_top_[s]; }
  /// Overlap of sphere s with the bottom platen (m; > 0 in contact).
  T bottom_overlap(std::size_t s) const noexcept { return (du_bottom_ - p_.u[s].z()) - gap_bottom_[s]; }
  /// Velocity of the top platen along z (m/s; < 0 compresses). Integrators move the platen with
  /// the spheres, as YADE's NewtonIntegrator moves a body of imposed velocity.
  T top_velocity() const noexcept { return top_velocity_; }
  /// Sets the top platen's velocity along z (m/s; < 0 compresses).
  void set_top_velocity(T v) noexcept { top_velocity_ = v; }
  /// Moves the top platen by v dt, with Kahan's compensated summation (Higham, "Accuracy and
  /// Stability of Numerical Algorithms", 4.3): a plain sum loses every step below half an ulp of
  /// the offset, so in float a platen stalled after ~2^24 steps of any speed (a run that never
  /// reached its displacement cap); the carry keeps the travel exact to an ulp at any step count.
  void drift_platens(T dt) noexcept {
    const T y = top_velocity_ * dt - du_top_carry_;
    const T t = du_top_ + y;
    du_top_carry_ = (t - du_top_) - y;
    du_top_ = t;
  }
  T initial_gap() const noexcept { return z_top0_ - z_bottom0_; }  ///< m, platen gap at the start
  T top_platen_start() const noexcept { return z_top0_; }  ///< m, z of the top face at the start

  /// Force the grain exerts on the top platen along +z (N), as computed by the last compute_forces
  /// (YADE O.forces.f(platen)).
  T force_top() const noexcept { return force_top_; }
  /// Force the grain exerts on the bottom platen along -z (N), as computed by the last compute_forces.
  T force_bottom() const noexcept { return force_bottom_; }

  std::size_t bond_count_initial() const noexcept { return bond_count0_; }  ///< bonds of the agglomerate
  std::size_t bonds_intact() const noexcept { return intact_; }  ///< bonds not yet broken
  std::size_t bonds_active() const noexcept { return bonds_.size(); }  ///< intact + sliding ones
  /// Unbonded contacts in touch at the last compute_forces (0 without unbonded contacts).
  std::size_t contacts_active() const noexcept { return contacts_active_; }
  /// Steps (or quasi-static load steps) taken; stamps break_event::step.
  std::uint64_t step_count() const noexcept { return step_; }
  /// Counts one step (called by the solvers at the end of each step).
  void advance_step_counter() noexcept { ++step_; }

  /// Breaks since the last clear_new_breaks() (a solver may call compute_forces several times
  /// per loading step; the fixture reads and clears them once per step).
  const std::vector<break_event<T>>& new_breaks() const noexcept { return new_breaks_; }
  /// Forgets the breaks listed by new_breaks().
  void clear_new_breaks() noexcept { new_breaks_.clear(); }

  /// With breakage off, compute_forces applies no failure criterion (bonds hold whatever they
  /// carry): quasi-static solvers relax to equilibrium first and test the bonds there.
  void set_breakage(bool on) noexcept { breakage_ = on; }
  /// Whether compute_forces applies the failure criterion (on by default).
  bool breakage() const noexcept { return breakage_; }

  /// Intact state of every original bond (for fragments and VTK output).
  const std::vector<std::uint8_t>& bond_intact_mask() const noexcept { return intact_mask_; }

  /// The active bonds (intact ones and those left sliding by a shear break).
  const bond_set_for<Bond>& bonds() const noexcept { return bonds_; }

  /// Calls pair(i, j, n, kn, ks, kr, ktw, arm1, arm2) for every active bond and unbonded contact,
  /// and platen(s, kn) for every sphere within `platen_reach` of a platen: the springs of the
  /// linearised scene (for stability limits and linear solvers).
  template <class PairFn, class PlatenFn>
  void for_each_linear_spring(PairFn&& pair, PlatenFn&& platen, T platen_reach) const {
    for (std::size_t b = 0; b < bonds_.size(); ++b) {
      const std::uint32_t i = bonds_.i(b), j = bonds_.j(b);
      const vec3<T> d = p_.separation(i, j);
      const T dist = d.norm();
      const T ov = p_.radius[i] + p_.radius[j] - dist;
      const pair_stiffness<T> k = Bond::stiffness(bonds_.constants(b), bonds_.state(b));
      pair(i, j, vec3<T>(d / dist), k.kn, k.ks, k.kr, k.ktw, p_.radius[i] - T(0.5) * ov,
           p_.radius[j] - T(0.5) * ov);
    }
    if constexpr (Features.unbonded_contacts) {
      for (std::size_t c = 0; c < ci_.size(); ++c) {
        if (!cactive_[c]) continue;
        const std::uint32_t i = ci_[c], j = cj_[c];
        const vec3<T> d = p_.separation(i, j);
        const T dist = d.norm();
        const T ov = p_.radius[i] + p_.radius[j] - dist;
        const pair_stiffness<T> k = Contact::stiffness(contacts_[c], cstate_[c], ov);
        pair(i, j, vec3<T>(d / dist), k.kn, k.ks, T(0), T(0), p_.radius[i] - T(0.5) * ov,
             p_.radius[j] - T(0.5) * ov);
      }
    }
    for (std::size_t s = 0; s < p_.size(); ++s) {
      if (-bottom_overlap(s) < platen_reach) platen(s, platen_kn_[s]);
      if (-top_overlap(s) < platen_reach) platen(s, platen_kn_[s]);
    }
  }


  // ---- forces -------------------------------------------------------------------------------

  /// Computes every force and torque from the current positions and velocities (YADE:
  /// ForceResetter + InteractionLoop): bonds, unbonded contacts, platens, gravity. Bonds that
  /// break are queued during the loop and removed after it.
  void compute_forces(T dt) {
    for (auto& f : p_.f) f.setZero();
    if constexpr (Features.rotations)
      for (auto& t : p_.torque) t.setZero();

    bond_forces(dt);
    if constexpr (Features.unbonded_contacts) contact_forces(dt);
    platen_forces(dt);
    if constexpr (Features.gravity)
      for (std::size_t s = 0; s < p_.size(); ++s) p_.f[s] += p_.mass[s] * params_.gravity;
    apply_removals();
  }

  /// Breaks now every bond that the criterion breaks under an infinitesimal demand: the flaws
  /// (zero strength). An explicit run breaks them within nanometres of platen travel at any
  /// speed (the loading wave puts every bond in tension or shear for an instant; docs/engine.md,
  /// "Flaws at the onset"); a quasi-static solver does it here to reproduce that. A bond that
  /// fails in shear keeps its frictional contact when the law can (YADE), else it is removed.
  /// Returns the number broken.
  std::size_t break_onset_flaws() {
    const T eps = std::numeric_limits<T>::denorm_min();
    std::vector<std::uint32_t> gone;
    std::size_t count = 0;
    for (std::size_t b = 0; b < bonds_.size(); ++b) {
      auto c = bonds_.constants(b);
      auto st = bonds_.state(b);
      if (!Bond::intact(st)) continue;
      const bond_demand<T> probe{eps, detail::tension_capacity(c), eps, detail::shear_capacity(c)};
      const failure_mode mode = criterion_(probe);
      if (mode == failure_mode::intact) continue;
      const std::uint32_t i = bonds_.i(b), j = bonds_.j(b);
      new_breaks_.push_back({bonds_.id(b), step_, mode, T(0.5) * (p_.position(i) + p_.position(j))});
      intact_mask_[bonds_.id(b)] = 0;
      --intact_;
      ++count;
      if constexpr (requires { Bond::lose_cohesion(c, st); }) {
        if (mode == failure_mode::shear) {
          Bond::lose_cohesion(c, st);
          bonds_.set(b, c, st);
          continue;
        }
      }
      gone.push_back(static_cast<std::uint32_t>(b));
    }
    if (!gone.empty()) {
      bonds_.compact(gone);
      contacts_dirty_ = true;
    }
    return count;
  }

  /// Total elastic energy in bonds (their moment springs included), contacts and platen contacts (J).
  T elastic_energy() const {
    T e = T(0);
    const sphere_view<T> sv = view();
    for (std::size_t b = 0; b < bonds_.size(); ++b) {
      const std::uint32_t i = bonds_.i(b), j = bonds_.j(b);
      const T ov = p_.radius[i] + p_.radius[j] - pair_distance(p_.separation(i, j));
      e += Bond::elastic_energy(bonds_.constants(b), bonds_.state(b), ov);
      // Optional hook of a law with moment springs (yade_cohesive<T, true>): their energy.
      if constexpr (requires { Bond::rotational_energy(bonds_.constants(b), bonds_.state(b), bonds_.kinematics(sv, b)); })
        e += Bond::rotational_energy(bonds_.constants(b), bonds_.state(b), bonds_.kinematics(sv, b));
    }
    if constexpr (Features.unbonded_contacts) {
      for (std::size_t c = 0; c < ci_.size(); ++c) {
        const T ov = p_.radius[ci_[c]] + p_.radius[cj_[c]] - p_.separation(ci_[c], cj_[c]).norm();
        e += Contact::elastic_energy(contacts_[c], cstate_[c], ov);
      }
    }
    for (std::size_t s = 0; s < p_.size(); ++s) {
      const T ob = bottom_overlap(s);
      const T ot = top_overlap(s);
      if (ob > T(0)) e += T(0.5) * platen_kn_[s] * ob * ob;
      if (ot > T(0)) e += T(0.5) * platen_kn_[s] * ot * ot;
    }
    return e;
  }

  /// Kinetic energy of the sub-spheres (J), translational and rotational.
  T kinetic_energy() const {
    T e = T(0);
    for (std::size_t s = 0; s < p_.size(); ++s) {
      e += T(0.5) * p_.mass[s] * p_.v[s].squaredNorm();
      if constexpr (Features.rotations) e += T(0.5) * p_.inertia[s] * p_.w[s].squaredNorm();
    }
    return e;
  }

  /// Rebuilds the candidate list of unbonded contacts if spheres moved more than half the skin
  /// since the last build (or a bond was removed). Called by the solvers once per step.
  void update_neighbors() {
    if constexpr (Features.unbonded_contacts) {
      if (contacts_dirty_ || max_squared_displacement_since_build(p_.u) > T(0.25) * skin_ * skin_)
        rebuild_contacts(p_.u, false);
    }
  }

  /// Makes the candidate list valid for the displacements `u` (one per sphere) instead of the
  /// scene's own: rebuilds it if a sphere of `u` is more than half the skin from the last build
  /// (or a bond was removed). For a solver that evaluates copies of this scene moved to `u`, as
  /// FIRE's committed history does: a copy then finds its list valid and does not rebuild it, and
  /// this scene keeps the list for the next copy. The contacts touching in this scene's state (at
  /// its last compute_forces) stay listed even where `u` parts them, so a copy sees the same
  /// contact histories as a copy that rebuilt its own list from this scene's. The merge relies on
  /// bonds never being added: a kept contact cannot have become bonded.
  void update_neighbors_for(const std::vector<vec3<T>>& u) {
    if constexpr (Features.unbonded_contacts) {
      if (u.size() != p_.size())
        throw invalid_argument(detail::cat("scene::update_neighbors_for: ", u.size(), " displacements for ",
                                           p_.size(), " spheres"));
      if (contacts_dirty_ || max_squared_displacement_since_build(u) > T(0.25) * skin_ * skin_)
        rebuild_contacts(u, true);
    }
  }

 private:
  void init_particles(const agglomerate<T>& g) {
    const std::size_t n = g.size();
    p_.x0 = g.centres;
    p_.u.assign(n, vec3<T>::Zero());
    p_.v.assign(n, vec3<T>::Zero());
    p_.f.assign(n, vec3<T>::Zero());
    p_.radius = g.radii;
    p_.mass.resize(n);
    p_.inv_mass.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      p_.mass[s] = sphere_mass(params_.spheres.density, g.radii[s]);
      p_.inv_mass[s] = T(1) / p_.mass[s];
    }
    if constexpr (Features.rotations) {
      p_.w.assign(n, vec3<T>::Zero());
      p_.torque.assign(n, vec3<T>::Zero());
      p_.inertia.resize(n);
      p_.inv_inertia.resize(n);
      for (std::size_t s = 0; s < n; ++s) {
        p_.inertia[s] = sphere_inertia(p_.mass[s], g.radii[s]);
        p_.inv_inertia[s] = T(1) / p_.inertia[s];
      }
    }
    if constexpr (orientations) p_.q.assign(n, Eigen::Quaternion<T>::Identity());
    min_radius_ = *std::min_element(g.radii.begin(), g.radii.end());
    skin_ = params_.verlet_skin * min_radius_;
  }

  pair_kinematics<T> kinematics(std::uint32_t i, std::uint32_t j, const vec3<T>& d0) const noexcept {
    pair_kinematics<T> k;
    k.d = d0 + (p_.u[j] - p_.u[i]);
    k.v1 = p_.v[i];
    k.v2 = p_.v[j];
    if constexpr (Features.rotations) {
      k.w1 = p_.w[i];
      k.w2 = p_.w[j];
    } else {
      k.w1.setZero();
      k.w2.setZero();
    }
    k.r1 = p_.radius[i];
    k.r2 = p_.radius[j];
    if constexpr (orientations) {
      k.q1 = p_.q[i];
      k.q2 = p_.q[j];
    }
    return k;
  }

  void init_bonds(const agglomerate<T>& g, const bond_strengths<T>& st) {
    const std::size_t nb = g.bond_count();
    bond_count0_ = nb;
    bonds_.reserve(nb);
    intact_mask_.assign(nb, 1);
    for (std::size_t b = 0; b < nb; ++b) {
      const auto [i, j] = g.bonds[b];
      const vec3<T> d0 = p_.x0[j] - p_.x0[i];
      bonds_.push(i, j, static_cast<std::uint32_t>(b), d0,
                  Bond::make_bond(params_.spheres, g.radii[i], params_.spheres, g.radii[j], st.normal[b],
                                  st.shear[b], params_.bond),
                  Bond::make_state(kinematics(i, j, d0), params_.bond), g.radii[i], g.radii[j]);
    }
    intact_ = nb;
    new_breaks_.reserve(nb);
    removals_.reserve(nb);
  }

  sphere_view<T> view() const noexcept {
    sphere_view<T> v;
    v.u = p_.u.empty() ? nullptr : p_.u[0].data();
    v.v = p_.v.empty() ? nullptr : p_.v[0].data();
    if constexpr (Features.rotations) v.w = p_.w.empty() ? nullptr : p_.w[0].data();
    v.radius = p_.radius.data();
    if constexpr (orientations) v.q = p_.q.data();
    return v;
  }

  void init_platens() {
    z_bottom0_ = std::numeric_limits<T>::infinity();
    z_top0_ = -std::numeric_limits<T>::infinity();
    for (std::size_t s = 0; s < p_.size(); ++s) {
      z_bottom0_ = std::min(z_bottom0_, p_.x0[s].z() - p_.radius[s]);
      z_top0_ = std::max(z_top0_, p_.x0[s].z() + p_.radius[s]);
    }
    gap_top_.resize(p_.size());
    gap_bottom_.resize(p_.size());
    for (std::size_t s = 0; s < p_.size(); ++s) {  // >= 0: the platens touch the grain at the start
      gap_top_[s] = z_top0_ - (p_.x0[s].z() + p_.radius[s]);
      gap_bottom_[s] = (p_.x0[s].z() - p_.radius[s]) - z_bottom0_;
    }
    platen_kn_.resize(p_.size());
    platen_ks_.resize(p_.size());
    for (std::size_t s = 0; s < p_.size(); ++s) {
      platen_kn_[s] = yade_platen_stiffness(params_.platen_young, params_.spheres.young, p_.radius[s]);
      platen_ks_[s] = params_.spheres.poisson * platen_kn_[s];
    }
    if constexpr (Features.platen_friction) {
      platen_shear_top_.assign(p_.size(), vec3<T>::Zero());
      platen_shear_bottom_.assign(p_.size(), vec3<T>::Zero());
      platen_tan_ = std::tan(params_.platen_friction_angle);
    }
  }

  void bond_forces(T dt) {
    force_view<T> out;
    out.f = p_.f[0].data();
    if constexpr (Features.rotations) out.t = p_.torque[0].data();
    auto sink = [this](std::size_t b, const pair_response<T>& r) {
      const std::uint32_t i = bonds_.i(b), j = bonds_.j(b);
      if (r.broke != failure_mode::intact) {
        new_breaks_.push_back({bonds_.id(b), step_, r.broke, T(0.5) * (p_.position(i) + p_.position(j))});
        intact_mask_[bonds_.id(b)] = 0;
        --intact_;
      }
      if (r.remove) {
        removals_.push_back(static_cast<std::uint32_t>(b));
        return;
      }
      p_.f[i] += r.force1;
      p_.f[j] -= r.force1;
      if constexpr (Features.rotations) {
        p_.torque[i] += r.torque1;
        p_.torque[j] += r.torque2;
      }
    };
    if (breakage_) bonds_.step_all(params_.bond, view(), dt, criterion_, out, sink);
    else bonds_.step_all(params_.bond, view(), dt, unbreakable{}, out, sink);
  }

  void apply_removals() {
    if (removals_.empty()) return;
    bonds_.compact(removals_);  // keeps the order (and so the summation order) deterministic
    removals_.clear();
    contacts_dirty_ = true;  // the pair may meet again as an unbonded contact
  }

  // ---- unbonded contacts (Verlet list of candidate pairs) ------------------------------------

  T max_squared_displacement_since_build(const std::vector<vec3<T>>& u) const noexcept {
    T m2 = T(0);
    for (std::size_t s = 0; s < p_.size(); ++s) m2 = std::max(m2, (u[s] - u_at_build_[s]).squaredNorm());
    return m2;
  }

  // The candidate list for the spheres displaced by u; keep_touching also keeps the pairs in
  // contact now that u would part (update_neighbors_for).
  void rebuild_contacts(const std::vector<vec3<T>>& u, bool keep_touching) {
    // Candidate pairs: within r1 + r2 + skin, not joined by an active bond.
    std::vector<std::uint64_t> bonded;
    bonded.reserve(bonds_.size());
    for (std::size_t b = 0; b < bonds_.size(); ++b)
      bonded.push_back((std::uint64_t{bonds_.i(b)} << 32) | bonds_.j(b));
    std::sort(bonded.begin(), bonded.end());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    std::vector<vec3<T>> x(p_.size());
    for (std::size_t s = 0; s < p_.size(); ++s) x[s] = p_.x0[s] + u[s];
    find_close_pairs(x, p_.radius, skin_, pairs);
    std::vector<std::uint32_t> ni, nj;
    std::vector<typename Contact::contact_type> nc;
    std::vector<typename Contact::state_type> ns;
    std::vector<std::uint8_t> nactive;
    ni.reserve(pairs.size());
    auto keep_old = [&](std::size_t o) {  // an old candidate in contact, listed again as it is
      ni.push_back(ci_[o]), nj.push_back(cj_[o]);
      nc.push_back(contacts_[o]), ns.push_back(cstate_[o]), nactive.push_back(cactive_[o]);
    };
    std::size_t old = 0;
    for (const auto& [i, j] : pairs) {
      const std::uint64_t key = (std::uint64_t{i} << 32) | j;
      if (std::binary_search(bonded.begin(), bonded.end(), key)) continue;
      // Keep the history of a pair that was already a candidate (both lists are sorted).
      for (; old < ci_.size() && ((std::uint64_t{ci_[old]} << 32) | cj_[old]) < key; ++old)
        if (keep_touching && cactive_[old]) keep_old(old);
      ni.push_back(i);
      nj.push_back(j);
      if (old < ci_.size() && ci_[old] == i && cj_[old] == j) {
        nc.push_back(contacts_[old]);
        ns.push_back(cstate_[old]);
        nactive.push_back(cactive_[old]);
        ++old;  // taken: not kept a second time below
      } else {
        nc.push_back(Contact::make_contact(params_.spheres, p_.radius[i], params_.spheres,
                                              p_.radius[j], params_.contact));
        ns.push_back(Contact::make_state(kinematics(i, j, p_.x0[j] - p_.x0[i])));
        nactive.push_back(0);
      }
    }
    if (keep_touching)
      for (; old < ci_.size(); ++old)
        if (cactive_[old]) keep_old(old);
    ci_ = std::move(ni);
    cj_ = std::move(nj);
    contacts_ = std::move(nc);
    cstate_ = std::move(ns);
    cactive_ = std::move(nactive);
    u_at_build_ = u;
    contacts_dirty_ = false;
  }

  void contact_forces(T dt) {
    std::size_t active = 0;
    for (std::size_t c = 0; c < ci_.size(); ++c) {
      const std::uint32_t i = ci_[c];
      const std::uint32_t j = cj_[c];
      const vec3<T> d0 = p_.x0[j] - p_.x0[i];
      const vec3<T> d = d0 + (p_.u[j] - p_.u[i]);
      const T reach = p_.radius[i] + p_.radius[j];
      if (d.squaredNorm() > reach * reach) {  // apart: no interaction, no history (YADE erases)
        if (cactive_[c]) {
          cactive_[c] = 0;
          cstate_[c].shear_force.setZero();
        }
        continue;
      }
      const pair_kinematics<T> k = kinematics(i, j, d0);
      if (!cactive_[c]) {  // a new contact starts with the current normal and no shear force
        cstate_[c] = Contact::make_state(k);
        cactive_[c] = 1;
      }
      const pair_response<T> r = Contact::step(params_.contact, contacts_[c], cstate_[c], k, dt);
      if (r.remove) {
        cactive_[c] = 0;
        continue;
      }
      ++active;
      p_.f[i] += r.force1;
      p_.f[j] -= r.force1;
      if constexpr (Features.rotations) {
        p_.torque[i] += r.torque1;
        p_.torque[j] += r.torque2;
      }
    }
    contacts_active_ = active;
  }

  // ---- platens --------------------------------------------------------------------------------

  void platen_forces(T dt) {
    T top = T(0), bottom = T(0);
    if constexpr (!Features.platen_friction) {
      // Frictionless platens: a branch-free loop (YADE FrictPhys: Fn = kn max(overlap, 0)).
      const std::size_t n = p_.size();
      for (std::size_t s = 0; s < n; ++s) {
        const T fb = platen_kn_[s] * std::max(T(0), bottom_overlap(s));
        const T ft = platen_kn_[s] * std::max(T(0), top_overlap(s));
        p_.f[s].z() += fb - ft;
        bottom += fb;
        top += ft;
      }
      force_top_ = top;
      force_bottom_ = bottom;
      (void)dt;
      return;
    }
    for (std::size_t s = 0; s < p_.size(); ++s) {
      const T r = p_.radius[s];
      const T ob = bottom_overlap(s);
      const T ot = top_overlap(s);
      if (ob > T(0)) {
        const T fn = platen_kn_[s] * ob;  // YADE FrictPhys: Fn = kn overlap, no tension
        p_.f[s].z() += fn;
        bottom += fn;
        if constexpr (Features.platen_friction) platen_shear(s, fn, r, T(1), platen_shear_bottom_[s], dt);
      } else if constexpr (Features.platen_friction) {
        platen_shear_bottom_[s].setZero();
      }
      if (ot > T(0)) {
        const T fn = platen_kn_[s] * ot;
        p_.f[s].z() -= fn;
        top += fn;
        if constexpr (Features.platen_friction) platen_shear(s, fn, r, T(-1), platen_shear_top_[s], dt);
      } else if constexpr (Features.platen_friction) {
        platen_shear_top_[s].setZero();
      }
    }
    force_top_ = top;
    force_bottom_ = bottom;
  }

  // Tangential spring at a platen whose outward normal (into the grain) is side * z; the platens
  // do not move sideways, so the slip is the sphere's contact-point velocity in the plane.
  void platen_shear(std::size_t s, T fn, T r, T side, vec3<T>& fs, T dt)
    requires(Features.platen_friction)
  {
    const vec3<T> n(T(0), T(0), side);  // from the platen into the sphere
    vec3<T> vc = p_.v[s];
    if constexpr (Features.rotations) vc += p_.w[s].cross(-r * n);
    vc -= n.dot(vc) * n;
    fs -= platen_ks_[s] * vc * dt;
    fs.z() = T(0);
    const T max_fs = fn * platen_tan_;
    const T f2 = fs.squaredNorm();
    if (f2 > max_fs * max_fs) fs *= max_fs / std::sqrt(f2);
    p_.f[s] += fs;
    if constexpr (Features.rotations) p_.torque[s] += (-r * n).cross(fs);
  }

  parameters params_;
  [[no_unique_address]] Criterion criterion_;
  particles_type p_;
  T min_radius_ = T(0);
  T skin_ = T(0);

  bond_set_for<Bond> bonds_;  // the active bonds
  std::vector<std::uint8_t> intact_mask_;
  std::size_t bond_count0_ = 0;
  std::size_t intact_ = 0;
  std::vector<std::uint32_t> removals_;
  std::vector<break_event<T>> new_breaks_;
  std::uint64_t step_ = 0;
  bool breakage_ = true;

  // unbonded contact candidates
  std::vector<std::uint32_t> ci_, cj_;
  std::vector<typename Contact::contact_type> contacts_;
  std::vector<typename Contact::state_type> cstate_;
  std::vector<std::uint8_t> cactive_;
  std::vector<vec3<T>> u_at_build_;
  bool contacts_dirty_ = true;
  std::size_t contacts_active_ = 0;

  // platens
  T z_bottom0_ = T(0), z_top0_ = T(0), du_top_ = T(0), du_bottom_ = T(0), top_velocity_ = T(0);
  T du_top_carry_ = T(0);  // m, the rounding drift_platens still owes du_top_ (Kahan)
  std::vector<T> gap_top_, gap_bottom_;  // m, distance of each sphere to the platens at the start
  std::vector<T> platen_kn_, platen_ks_;
  [[no_unique_address]] std::conditional_t<Features.platen_friction, std::vector<vec3<T>>, detail::absent>
      platen_shear_top_, platen_shear_bottom_;
  [[no_unique_address]] std::conditional_t<Features.platen_friction, T, detail::absent> platen_tan_{};
  T force_top_ = T(0), force_bottom_ = T(0);
};

}  // namespace crush
