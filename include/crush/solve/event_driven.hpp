// crush/solve/event_driven.hpp: the event-driven sequentially linear solver of a diametral test: the
// bonded network linearised about its force-free start (YADE's kn, ks, kr, ktw; lever arms R - u_n/2),
// frictionless unilateral platen contacts in an active set, the exact load factor to the next bond
// failure, avalanches at fixed displacement. Sources: Rots, Belletti & Invernizzi, Eng. Fract. Mech.
// 75 (2008) 590 (sequentially linear analysis); Elias, Frantik & Vorechovsky, Eng. Fract. Mech. 77
// (2010) 2263; YADE 2023.02a (docs/yade-reference.md sections 5-7); docs/event-driven.md.
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/contact/failure.hpp>
#include <crush/contact/material.hpp>
#include <crush/core/error.hpp>
#include <crush/core/vec3.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/fixture/observers.hpp>
#include <crush/solve/event_driven_load_factor.hpp>
#include <crush/solve/sparse_ldlt.hpp>
#include <crush/strength/bond_strengths.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace crush {

/// What a broken bond becomes in the linear model.
enum class broken_bond_rule {
  contact,  ///< a frictionless unilateral contact kn between the two spheres, as YADE's pair after a
            ///< break (friction left out): after a shear break it keeps the bond's force-free
            ///< reference until it first opens (YADE CohFrictPhys keeps unp); after a tension break,
            ///< or once opened, it closes when the spheres touch again (YADE's new contact), at the
            ///< bond's reference for pairs bonded while overlapping
  removed,  ///< nothing: the pair no longer interacts (plain sequentially linear analysis)
};

/// What becomes of a piece that a break cuts off from the main body (docs/event-driven.md, "Loose
/// pieces").
enum class loose_piece_rule {
  eject,  ///< taken out of the test unless it rests on the bottom platen. With broken bonds
          ///< removed, when it is cut off: it touches the main body through no spring, so it
          ///< carries no load and would only end the test as a mechanism; the top platen passes
          ///< it by (as a chip falls away). With broken bonds as contacts it may carry load, so it
          ///< stays until a re-solve after a break would move it beyond the free travel (squeezed
          ///< out between frictionless contacts, a snap-through that ended the test before)
  keep,   ///< left in: a platen it alone touches drives it without resistance, and one squeezed out
          ///< ends the test (a mechanism either way)
};

/// Which bonds break at once at a fixed displacement.
enum class avalanche_rule {
  most_overloaded,  ///< one at a time, the most overloaded first, re-solving after each (Rots 2008)
  all_overloaded,   ///< every bond that fails at the event, and then every overloaded bond, at once
                    ///< (what one step of the explicit solver does); far fewer solves for the flaws
};

/// How the factorisation follows the changes of the network.
enum class factor_update {
  low_rank,     ///< rank-1 updates and downdates of the factor (Gill et al. 1974), refactorised
                ///< only when a residual check fails or an update touches a pinned unknown
  refactorize,  ///< a new numeric factorisation after every change (the reference)
};

/// Settings of the event-driven solver (the test's own settings are crush::test_options).
template <std::floating_point T>
struct event_options {
  bool moments = false;                 ///< YADE's bending and twisting springs kr = ktw = alpha ks R1 R2
  T alpha_kr = T(2);                    ///< YADE alphaKr
  T alpha_ktw = T(2);                   ///< YADE alphaKtw
  broken_bond_rule broken = broken_bond_rule::removed;         ///< what a broken bond becomes
  loose_piece_rule loose = loose_piece_rule::eject;            ///< what becomes of cut-off pieces
  avalanche_rule avalanche = avalanche_rule::most_overloaded;  ///< which bonds break at once
  factor_update update = factor_update::low_rank;              ///< how the factorisation follows changes
  std::uint64_t refactor_every = 1000;  ///< low_rank: at most this many modifications per factor
  T pivot_tolerance = T(0);             ///< 0: sqrt(u) (see sparse_ldlt and docs/event-driven.md)
  T stiffness_tolerance = T(0);         ///< 0: sqrt(u); platen stiffness below it x kp is zero
  bool throw_on_mechanism = false;      ///< throw crush::mechanism_error instead of stopping
  T max_free_travel = T(0);             ///< m of platen travel at zero stiffness (seating); 0: min radius

  /// Throws crush::invalid_argument if a setting is out of range.
  void validate() const {
    require_non_negative("alpha_kr", alpha_kr);
    require_non_negative("alpha_ktw", alpha_ktw);
    require_non_negative("pivot tolerance", pivot_tolerance);
    require_non_negative("stiffness tolerance", stiffness_tolerance);
    require_non_negative("maximum free travel", max_free_travel, "m");
    if (pivot_tolerance >= T(1)) throw invalid_argument(detail::cat("pivot tolerance must be < 1, got ", pivot_tolerance));
    if (refactor_every == 0) throw invalid_argument("refactor_every must be >= 1, got 0");
  }
};

/// What one event-driven test cost and met, beyond crush::test_result.
struct event_stats {
  std::uint64_t events = 0;           ///< load steps that ended at an event (a failure or a contact change)
  std::uint64_t breaks = 0;           ///< bonds broken
  std::uint64_t contact_changes = 0;  ///< platen contacts and compression springs joining or leaving
  std::uint64_t settle_flips = 0;     ///< of which at a fixed displacement, after a break
  std::uint64_t pair_changes = 0;     ///< of which compression springs
  std::uint64_t settle_rounds = 0;    ///< Newton steps at fixed displacements
  std::uint64_t solves = 0;           ///< linear solves (the state and its rate; the state alone in settling)
  std::uint64_t factorizations = 0;   ///< numeric factorisations (the first one is the constructor's)
  std::uint64_t rank1 = 0;            ///< rank-1 modifications of the factor
  std::uint64_t residual_refactorizations = 0;  ///< of the factorisations: a residual check failed
  std::uint64_t unpinned = 0;         ///< pinned unknowns brought back (no longer floppy)
  std::uint64_t unpin_rounds = 0;     ///< residual checks mended by bringing pinned unknowns back
  std::size_t pinned_max = 0;         ///< most unknowns pinned at once (null pivots: floppy modes)
  std::size_t ejected = 0;            ///< sub-spheres taken out with loose pieces (loose_piece_rule::eject)
  /// @var factor_seconds
  /// s of wall-clock time in numeric factorisations.
  /// @var update_seconds
  /// s in low-rank modifications of the factor and in bringing pinned unknowns back.
  /// @var solve_seconds
  /// s in linear solves and their residual checks.
  /// @var scan_seconds
  /// s in searching for the next event (load factor to the next failure or contact change).
  double factor_seconds = 0, update_seconds = 0, solve_seconds = 0, scan_seconds = 0;
  std::string mechanism;              ///< what became floppy, when the test ended as a mechanism
};

/// The result of an event-driven test: the fixture's result and the solver's statistics.
template <std::floating_point T>
struct event_result {
  test_result<T> test;  ///< what every diametral test reports
  event_stats stats;    ///< the solver's counters and timings
};

/// The sub-spheres as observers see them (the shape of scene::particles() that recorders use).
template <std::floating_point T>
struct event_particles {
  std::vector<vec3<T>> x0;        ///< m, reference positions
  std::vector<vec3<T>> u;         ///< m, displacements
  std::vector<vec3<T>> rotation;  ///< rad, small rotations
  std::vector<T> radius;          ///< m
  std::size_t size() const noexcept { return x0.size(); }  ///< number of sub-spheres
  vec3<T> position(std::size_t s) const noexcept { return x0[s] + u[s]; }  ///< m, centre of sphere s
  /// Centre of sphere j minus centre of sphere i (m).
  vec3<T> separation(std::size_t i, std::size_t j) const noexcept { return (x0[j] - x0[i]) + (u[j] - u[i]); }
};

/// The event-driven sequentially linear diametral test (docs/event-driven.md). The constructor does
/// everything that does not depend on bond strengths (sphere order, sparse pattern, symbolic
/// analysis, the factorisation of the intact network and its first solve); run() is const and
/// may be called concurrently.
template <std::floating_point T, class Criterion = tension_or_shear>
class event_driven_test {
  static_assert(FailureCriterion<Criterion, T>,
                "Criterion must satisfy crush::FailureCriterion (crush/contact/failure.hpp)");
  using index = typename sparse_ldlt<T>::index;

 public:
  using value_type = T;              ///< scalar type
  using criterion_type = Criterion;  ///< failure criterion of the bonds

  /// Sets up the test of `grain` with sub-spheres of material `spheres` between platens of
  /// Young's modulus `platen_young` (Pa); throws crush::invalid_argument on invalid input.
  event_driven_test(const agglomerate<T>& grain, const material<T>& spheres, T platen_young,
                    test_options<T> opts = {}, Criterion crit = {}, event_options<T> ev = {})
      : grain_(grain), spheres_(spheres), platen_young_(platen_young), opts_(opts), crit_(crit), ev_(ev) {
    opts_.validate();
    ev_.validate();
    // This solver breaks a flaw when a demand first fails it under the criterion (at x = 0 of the
    // first loaded state, the most demanded first; a flaw in compression can hold), not all of
    // them at the onset as FIRE does by default: the option is refused rather than ignored
    // (docs/engine.md, "Flaws at the onset").
    if (opts_.break_flaws_at_onset.value_or(false))
      throw invalid_argument(
          "event-driven test: test_options::break_flaws_at_onset = true is not supported (the event-driven "
          "solver breaks a flaw when a demand first fails it); leave it unset or false");
    grain_.validate();
    spheres_.validate("sub-sphere material");
    if (!(platen_young_ > T(0)))
      throw invalid_argument(detail::cat("platen Young's modulus must be > 0, got ", platen_young_, " Pa"));
    if (grain_.size() == 0) throw invalid_argument("event-driven test: the agglomerate has no sub-spheres");
    if (grain_.size() > static_cast<std::size_t>(std::numeric_limits<index>::max() / 8))
      throw invalid_argument(detail::cat("event-driven test: ", grain_.size(), " sub-spheres are too many"));
    const T u = std::numeric_limits<T>::epsilon() / T(2);
    pivot_tol_ = ev_.pivot_tolerance > T(0) ? ev_.pivot_tolerance : std::sqrt(u);
    stiff_tol_ = ev_.stiffness_tolerance > T(0) ? ev_.stiffness_tolerance : std::sqrt(u);
    tan_phi_ = std::tan(spheres_.friction_angle);
    init_spheres();
    init_bonds();
    init_pattern();
    init_state();
  }

  /// Runs one test with the given bond strengths (N); observers are called as by diametral_test.
  template <class Observer = null_observer>
  test_result<T> run(const bond_strengths<T>& strengths, Observer&& observer = {}) const {
    return run_detailed(strengths, observer).test;
  }

  /// The same, with the solver's statistics.
  template <class Observer = null_observer>
  event_result<T> run_detailed(const bond_strengths<T>& strengths, Observer&& observer = {}) const {
    strengths.validate(grain_.bond_count());
    runner<std::remove_reference_t<Observer>> r(*this, strengths, observer);
    return r.go();
  }

  /// The d of strain and sigma (m): test_options::diameter, else the grain's, else the platen gap.
  T diameter() const noexcept { return diameter_; }
  const agglomerate<T>& grain() const noexcept { return grain_; }  ///< the grain tested (a copy)
  const test_options<T>& options() const noexcept { return opts_; }  ///< the test's settings
  const event_options<T>& solver_options() const noexcept { return ev_; }  ///< the solver's settings
  /// Unknowns of the linear system: 6 per sub-sphere.
  std::size_t unknowns() const noexcept { return 6 * grain_.size(); }
  /// Entries of the initial factor's L below the diagonal.
  std::size_t factor_nonzeros() const noexcept { return start_.factor.factor_nonzeros(); }
  /// Entries of the stiffness matrix's upper-triangle pattern.
  std::size_t matrix_nonzeros() const noexcept { return start_.ax.size(); }
  /// Unknowns pinned (floppy modes) in the initial factorisation.
  std::size_t pinned_at_start() const noexcept { return start_.factor.pinned_count(); }
  /// Relative null-pivot tolerance in use (event_options::pivot_tolerance, else sqrt(u)).
  T pivot_tolerance() const noexcept { return pivot_tol_; }
  /// Relative residual every solve must meet, sqrt(u) (a normwise backward error).
  T residual_tolerance() const noexcept { return resid_tol_; }
  /// Top-platen stiffness dF/dD of the intact network at the start (N/m).
  T initial_stiffness() const noexcept { return k_start_; }
  /// Seconds the constructor spent on the ordering and symbolic analysis.
  double analysis_seconds() const noexcept { return analysis_seconds_; }
  /// Seconds the constructor spent on the first numeric factorisation.
  double factorization_seconds() const noexcept { return factor_seconds_; }
  /// For benchmarks and diagnostics: the factor of the intact network with its first contacts.
  const sparse_ldlt<T>& initial_factor() const noexcept { return start_.factor; }
  /// The matrix initial_factor() factorises (N/m; values in the factor's upper-triangle pattern).
  const std::vector<T>& initial_matrix() const noexcept { return start_.ax; }
  /// The reference magnitude of each unknown that the null-pivot test uses (its diagonal with
  /// every spring present, N/m).
  const std::vector<T>& unknown_scales() const noexcept { return scale_; }
  /// The first of the six unknowns (u_x, u_y, u_z, R theta_x, R theta_y, R theta_z) of a sub-sphere
  /// in the factor's (fill-reducing) order.
  index first_unknown(std::size_t sphere) const { return base_.at(sphere); }

 private:
  // ---- strength-independent data ---------------------------------------------------------------

  struct bond_geo {
    std::uint32_t i = 0, j = 0;
    index di = 0, dj = 0;                 // first unknown of each sphere
    vec3<T> n, t1, t2;                    // unit normal (i to j) and tangents
    T ai = 0, aj = 0;                     // lever arms over radii, (R - u_n/2) / R
    T inv_ri = 0, inv_rj = 0;             // 1/m
    T kn = 0, ks = 0, kr = 0, ktw = 0;    // N/m, N/m (times (R1+R2)/d), N m/rad
    std::array<index, 78> pos{};          // positions of the upper 12x12 entries in the values
  };

  // One spring term c w w^T of a bond: 0 normal, 1-2 shear, 3 twist, 4-5 bending.
  T bond_term(const bond_geo& g, int m, std::array<T, 12>& w) const noexcept {
    w.fill(T(0));
    auto put = [&](int off, const vec3<T>& v) {
      for (int k = 0; k < 3; ++k) w[static_cast<std::size_t>(off + k)] = v[k];
    };
    switch (m) {
      case 0:
        put(0, -g.n);
        put(6, g.n);
        return g.kn;
      case 1:
      case 2: {
        const vec3<T>& t = m == 1 ? g.t1 : g.t2;
        const vec3<T> txn = t.cross(g.n);
        put(0, -t);
        put(3, g.ai * txn);
        put(6, t);
        put(9, g.aj * txn);
        return g.ks;
      }
      case 3:
        put(3, -g.inv_ri * g.n);
        put(9, g.inv_rj * g.n);
        return g.ktw;
      default: {
        const vec3<T>& t = m == 4 ? g.t1 : g.t2;
        put(3, -g.inv_ri * t);
        put(9, g.inv_rj * t);
        return g.kr;
      }
    }
  }
  int bond_terms() const noexcept { return ev_.moments ? 6 : 3; }
  index local_dof(const bond_geo& g, int a) const noexcept { return a < 6 ? g.di + a : g.dj + (a - 6); }

  void init_spheres() {
    const std::size_t n = grain_.size();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    edges.reserve(grain_.bond_count());
    for (const auto& b : grain_.bonds) edges.emplace_back(b.i, b.j);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::uint32_t> order = amd_node_order(n, edges);
    base_.resize(n);
    for (std::size_t k = 0; k < n; ++k) base_[order[k]] = static_cast<index>(6 * k);
    analysis_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Platens touching the grain at its lowest and highest points (as crush::scene).
    T zb = std::numeric_limits<T>::infinity(), zt = -std::numeric_limits<T>::infinity();
    for (std::size_t s = 0; s < n; ++s) {
      zb = std::min(zb, grain_.centres[s].z() - grain_.radii[s]);
      zt = std::max(zt, grain_.centres[s].z() + grain_.radii[s]);
    }
    gap_top_.resize(n);
    gap_bottom_.resize(n);
    kp_.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      gap_top_[s] = zt - (grain_.centres[s].z() + grain_.radii[s]);
      gap_bottom_[s] = (grain_.centres[s].z() - grain_.radii[s]) - zb;
      // YADE FrictPhys wall rule: kn = 2 Ep Es R / (Ep + Es)
      kp_[s] = yade_platen_stiffness(platen_young_, spheres_.young, grain_.radii[s]);
    }
    const T gap0 = zt - zb;
    diameter_ = opts_.diameter > T(0) ? opts_.diameter : (grain_.diameter > T(0) ? grain_.diameter : gap0);
    cap_ = opts_.max_strain * diameter_;
    free_travel_ = ev_.max_free_travel > T(0) ? ev_.max_free_travel
                                              : *std::min_element(grain_.radii.begin(), grain_.radii.end());
  }

  void init_bonds() {
    const T e = spheres_.young, nu = spheres_.poisson;
    geo_.resize(grain_.bond_count());
    for (std::size_t b = 0; b < grain_.bond_count(); ++b) {
      bond_geo& g = geo_[b];
      g.i = grain_.bonds[b].i;
      g.j = grain_.bonds[b].j;
      const T ri = grain_.radii[g.i], rj = grain_.radii[g.j];
      const vec3<T> d = grain_.centres[g.j] - grain_.centres[g.i];
      const T dist = d.norm();
      if (!(dist > T(0)))
        throw invalid_argument(detail::cat("event-driven test: bond ", b, " joins sub-spheres ", g.i, " and ", g.j,
                                           " whose centres coincide"));
      g.n = d / dist;
      // Any orthonormal tangent pair (the shear spring is isotropic).
      const vec3<T> helper = std::abs(g.n.x()) < T(0.6) ? vec3<T>::UnitX() : vec3<T>::UnitY();
      g.t1 = g.n.cross(helper).normalized();
      g.t2 = g.n.cross(g.t1);
      const T un = ri + rj - dist;  // YADE penetrationDepth at bonding
      g.ai = (ri - T(0.5) * un) / ri;  // contact point: c - x_i = (R_i - u_n/2) n (yade-reference.md 6)
      g.aj = (rj - T(0.5) * un) / rj;
      g.inv_ri = T(1) / ri;
      g.inv_rj = T(1) / rj;
      g.di = base_[g.i];
      g.dj = base_[g.j];
      // YADE Ip2_CohFrictMat_CohFrictMat_CohFrictPhys: kn, ks harmonic means; kr = alphaKr ks R1 R2.
      g.kn = yade_normal_stiffness(e, ri, e, rj);
      const T ks = yade_shear_stiffness(e, ri, nu, e, rj, nu);
      // YADE's shear increment alpha (v2 - v1) - (R1 w1 + R2 w2) x n, alpha = (R1+R2)/d, linearised
      // and written with the arms R - u_n/2: for equal radii it is alpha times the relative
      // tangential displacement of the contact point, i.e. a spring alpha ks (docs/event-driven.md).
      g.ks = ks * (ri + rj) / dist;
      g.kr = ev_.alpha_kr * ks * ri * rj;
      g.ktw = ev_.alpha_ktw * ks * ri * rj;
    }
  }

  void init_pattern() {
    const std::size_t n = grain_.size();
    const index nd = static_cast<index>(6 * n);
    std::vector<std::vector<index>> cols(static_cast<std::size_t>(nd));
    auto add = [&](index r, index c) {
      if (r > c) std::swap(r, c);
      cols[static_cast<std::size_t>(c)].push_back(r);
    };
    for (std::size_t s = 0; s < n; ++s)
      for (index a = 0; a < 6; ++a)
        for (index c = a; c < 6; ++c) add(base_[s] + a, base_[s] + c);
    for (const bond_geo& g : geo_)
      for (index a = 0; a < 6; ++a)
        for (index c = 0; c < 6; ++c) add(g.di + a, g.dj + c);
    std::vector<index> ap(static_cast<std::size_t>(nd) + 1, 0), ai;
    for (index c = 0; c < nd; ++c) {
      auto& v = cols[static_cast<std::size_t>(c)];
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
      ai.insert(ai.end(), v.begin(), v.end());
      ap[static_cast<std::size_t>(c) + 1] = static_cast<index>(ai.size());
    }
    auto position = [&](index r, index c) {
      if (r > c) std::swap(r, c);
      const auto first = ai.begin() + ap[static_cast<std::size_t>(c)];
      const auto last = ai.begin() + ap[static_cast<std::size_t>(c) + 1];
      return static_cast<index>(std::lower_bound(first, last, r) - ai.begin());
    };
    for (bond_geo& g : geo_) {
      std::size_t q = 0;
      for (int a = 0; a < 12; ++a)
        for (int c = a; c < 12; ++c) g.pos[q++] = position(local_dof(g, a), local_dof(g, c));
    }
    dz_.resize(n);
    for (std::size_t s = 0; s < n; ++s) dz_[s] = base_[s] + 2;
    const auto t0 = std::chrono::steady_clock::now();
    start_.factor.analyze(nd, std::move(ap), std::move(ai));
    start_.factor.set_pivot_tolerance(pivot_tol_);
    analysis_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Residual tolerance sqrt(u): a backward-stable solve leaves (c + 1) u |L||D||L^T||x| (Higham
    // Thm 10.5), about 1e-13 relative in double on a well-conditioned grain and up to ~1e-9 on an
    // ill-conditioned one (measured, docs/event-driven.md); a pinned soft mode or an outdated factor
    // leaves 1e-6 to 1.
    const T u = std::numeric_limits<T>::epsilon() / T(2);
    resid_tol_ = std::sqrt(u);
    // Reference magnitude of each unknown: its diagonal with every spring present.
    scale_.assign(static_cast<std::size_t>(nd), T(0));
    std::array<T, 12> w{};
    for (const bond_geo& g : geo_)
      for (int m = 0; m < bond_terms(); ++m) {
        const T c = bond_term(g, m, w);
        for (int a = 0; a < 12; ++a)
          scale_[static_cast<std::size_t>(local_dof(g, a))] += c * w[static_cast<std::size_t>(a)] * w[static_cast<std::size_t>(a)];
      }
    for (std::size_t s = 0; s < n; ++s) scale_[static_cast<std::size_t>(dz_[s])] += kp_[s];
    k_scale_ = *std::max_element(scale_.begin(), scale_.end());
  }

  // ---- the per-test state ----------------------------------------------------------------------

  struct work {
    sparse_ldlt<T> factor;
    std::vector<T> ax;                      // values of K (upper triangle)
    std::vector<std::uint8_t> mode;         // failure_mode per bond
    std::vector<std::uint8_t> intact_mask;  // 1 while intact
    std::vector<std::uint8_t> pair_on;      // broken bond acting as a closed contact now
    std::vector<T> pair_c;                  // m, its overlap at the linear reference (<= 0: a gap)
    std::vector<std::uint8_t> top_on, bottom_on;
    std::vector<T> u, u1;                   // state at D and its rate per unit D (the unknowns)
    std::vector<T> rhs, res;                // workspace
    T D = 0;
    std::size_t intact = 0;
    std::uint64_t mods = 0;                 // modifications since the last factorisation
    bool dirty = false;                     // the factor no longer matches ax: refactorise
    event_stats stats;
  };

 public:
  /// The observers' view of the solver state ("scene" in on_start/on_step/on_end).
  class state_view {
   public:
    /// The sub-spheres at the current state (rebuilt when the state has changed since the last call).
    const event_particles<T>& particles() const {
      if (stamp_ != *version_) {
        owner_->fill_particles(*w_, parts_);
        stamp_ = *version_;
      }
      return parts_;
    }
    /// Intact state of every original bond (1 while intact).
    const std::vector<std::uint8_t>& bond_intact_mask() const noexcept { return w_->intact_mask; }
    T kinetic_energy() const noexcept { return T(0); }  ///< J; always 0 (quasi-static: no motion)
    /// Elastic energy of the bonds, closed contacts and platen springs (J).
    T elastic_energy() const { return owner_->elastic_energy(*w_); }
    T displacement() const noexcept { return w_->D; }  ///< m, top platen travel (> 0 compresses)
    T force_top() const { return owner_->force_top(*w_); }  ///< N, force on the top platen
    T force_bottom() const { return owner_->force_bottom(*w_); }  ///< N, force on the bottom platen
    std::size_t bonds_intact() const noexcept { return w_->intact; }  ///< bonds not yet broken
    /// Sub-spheres in the top platen's active set of contacts.
    std::size_t contacts_top() const noexcept { return owner_->contacts(w_->top_on); }
    /// Sub-spheres in the bottom platen's active set of contacts.
    std::size_t contacts_bottom() const noexcept { return owner_->contacts(w_->bottom_on); }
    /// Bonds of the agglomerate.
    std::size_t bond_count_initial() const noexcept { return owner_->grain_.bond_count(); }

    /// Made by the solver; `version` changes whenever the state does.
    state_view(const event_driven_test* o, const work* w, const std::uint64_t* version)
        : owner_(o), w_(w), version_(version) {}

   private:
    const event_driven_test* owner_;
    const work* w_;
    const std::uint64_t* version_;
    mutable event_particles<T> parts_;
    mutable std::uint64_t stamp_ = ~std::uint64_t{0};
  };

 private:
  void add_bond_terms(std::vector<T>& ax, const bond_geo& g, int m0, int m1, T sign) const {
    std::array<T, 12> w{};
    for (int m = m0; m < m1; ++m) {
      const T c = sign * bond_term(g, m, w);
      std::size_t q = 0;
      for (std::size_t a = 0; a < 12; ++a)
        for (std::size_t b = a; b < 12; ++b) ax[static_cast<std::size_t>(g.pos[q++])] += c * w[a] * w[b];
    }
  }

  // K of the current springs, assembled from scratch (exact zeros for what is gone).
  void assemble(work& w) const {
    std::fill(w.ax.begin(), w.ax.end(), T(0));
    for (std::size_t b = 0; b < geo_.size(); ++b) {
      if (w.intact_mask[b]) add_bond_terms(w.ax, geo_[b], 0, bond_terms(), T(1));
      else if (w.pair_on[b]) add_bond_terms(w.ax, geo_[b], 0, 1, T(1));
    }
    const auto& f = w.factor;
    for (std::size_t s = 0; s < grain_.size(); ++s) {
      const std::size_t d = static_cast<std::size_t>(f.diagonal_position(dz_[s]));
      if (w.top_on[s]) w.ax[d] += kp_[s];
      if (w.bottom_on[s]) w.ax[d] += kp_[s];
    }
  }

  void refactorize(work& w) const {
    const auto t0 = std::chrono::steady_clock::now();
    assemble(w);
    w.factor.factorize(w.ax, scale_);
    w.mods = 0;
    w.dirty = false;
    ++w.stats.factorizations;
    w.stats.pinned_max = std::max(w.stats.pinned_max, w.factor.pinned_count());
    w.stats.factor_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // K += sum_m c_m w_m w_m^T (k terms on the unknowns idx, w_m = val[m count ...]): the values
  // are changed by the caller; the factor by one multiple-rank modification. Stiffness added on a
  // pinned unknown may make it floppy no more: it is brought back (sparse_ldlt::unpin).
  void modify(work& w, std::size_t k, const T* c, const index* idx, const T* val, std::size_t count) const {
    if (ev_.update == factor_update::refactorize || w.dirty || w.mods >= ev_.refactor_every) {
      w.dirty = true;
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    w.factor.modify(k, c, idx, val, count, scale_);
    ++w.mods;
    w.stats.rank1 += k;
    for (std::size_t m = 0; m < k; ++m)
      if (c[m] > T(0))
        for (std::size_t q = 0; q < count; ++q)
          if (val[m * count + q] != T(0) && w.factor.pinned(idx[q]) && w.factor.unpin(idx[q], w.ax, scale_))
            ++w.stats.unpinned;
    w.stats.pinned_max = std::max(w.stats.pinned_max, w.factor.pinned_count());
    w.stats.update_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // After a failed residual check: the pinned unknowns that carry a reaction (their null mode is
  // no longer null) are brought back, the largest reaction first. Returns how many.
  std::size_t unpin_loaded(work& w, T threshold) const {
    const std::size_t nd = unknowns();
    std::vector<std::pair<T, index>> loaded;
    for (std::size_t k = 0; k < nd; ++k)
      if (w.factor.pinned(static_cast<index>(k))) {
        const T r = std::max(std::abs(w.res[k]), std::abs(w.res[nd + k]));
        if (r > threshold) loaded.emplace_back(r, static_cast<index>(k));
      }
    std::sort(loaded.begin(), loaded.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::size_t done = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& [r, k] : loaded)
      if (w.factor.unpin(k, w.ax, scale_)) ++done;
    w.stats.unpinned += done;
    w.stats.update_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return done;
  }

  void change_bond(work& w, std::size_t b, int m0, int m1, T sign) const {
    const bond_geo& g = geo_[b];
    add_bond_terms(w.ax, g, m0, m1, sign);
    std::array<T, 12 * 6> val{};
    std::array<T, 6> c{};
    std::array<index, 12> idx{};
    for (int a = 0; a < 12; ++a) idx[static_cast<std::size_t>(a)] = local_dof(g, a);
    std::size_t k = 0;
    std::array<T, 12> wv{};
    for (int m = m0; m < m1; ++m) {
      const T cm = bond_term(g, m, wv);
      if (!(cm > T(0))) continue;
      c[k] = sign * cm;
      std::copy(wv.begin(), wv.end(), val.begin() + static_cast<std::ptrdiff_t>(12 * k));
      ++k;
    }
    if (k > 0) modify(w, k, c.data(), idx.data(), val.data(), 12);
  }

  void change_platen(work& w, std::size_t s, T sign) const {
    w.ax[static_cast<std::size_t>(w.factor.diagonal_position(dz_[s]))] += sign * kp_[s];
    const T one = T(1), c = sign * kp_[s];
    modify(w, 1, &c, &dz_[s], &one, 1);
  }

  // ---- solving ---------------------------------------------------------------------------------

  // The load: top springs 1/2 kp (u_z + D - g_t)^2, bottom ones 1/2 kp (u_z + g_b)^2, so
  // f(D) = -sum_top kp (D - g_t) e_z - sum_bottom kp g_b e_z and df/dD = -sum_top kp e_z.
  void load(const work& w, T* f, T* f1) const {
    const std::size_t nd = unknowns();
    std::fill(f, f + nd, T(0));
    std::fill(f1, f1 + nd, T(0));
    for (std::size_t s = 0; s < grain_.size(); ++s) {
      const std::size_t z = static_cast<std::size_t>(dz_[s]);
      if (w.top_on[s]) {
        f[z] -= kp_[s] * (w.D - gap_top_[s]);
        f1[z] -= kp_[s];
      }
      if (w.bottom_on[s]) f[z] -= kp_[s] * gap_bottom_[s];
    }
    // A closed contact of a broken bond, energy 1/2 kn (c - w_n.u)^2: K += kn w_n w_n^T, f += kn c w_n.
    for (std::size_t b = 0; b < geo_.size(); ++b) {
      if (!w.pair_on[b] || w.pair_c[b] == T(0)) continue;
      const bond_geo& g = geo_[b];
      const T fc = g.kn * w.pair_c[b];
      for (int k = 0; k < 3; ++k) {
        f[static_cast<std::size_t>(g.di + k)] -= fc * g.n[k];
        f[static_cast<std::size_t>(g.dj + k)] += fc * g.n[k];
      }
    }
  }

  // Largest residual r = b - K x relative to scale = |b| + k_max |x| (a normwise backward error);
  // r holds K x on entry.
  T residual(const T* x, const T* b, T* r, T& scale) const {
    const std::size_t nd = unknowns();
    T worst = T(0), bmax = T(0), xmax = T(0);
    for (std::size_t k = 0; k < nd; ++k) {
      r[k] = b[k] - r[k];
      worst = std::max(worst, std::abs(r[k]));
      bmax = std::max(bmax, std::abs(b[k]));
      xmax = std::max(xmax, std::abs(x[k]));
    }
    scale = bmax + k_scale_ * xmax;
    return scale > T(0) ? worst / scale : (worst > T(0) ? std::numeric_limits<T>::infinity() : T(0));
  }

  // Solves for the state at D and its rate; checks the residuals of the full system (pinned
  // unknowns included: their reactions must vanish). On a failure: one step of iterative
  // refinement; then the pinned unknowns that carry a reaction are brought back; then a fresh
  // factorisation; a residual that survives all three is a loaded floppy mode (an error).
  void solve(work& w, bool with_rate = true) const {
    const std::size_t nd = unknowns();
    const std::size_t m = with_rate ? 2 : 1;
    if (w.dirty) refactorize(w);
    const auto t0 = std::chrono::steady_clock::now();
    w.rhs.resize(4 * nd);
    w.res.resize(2 * nd);
    T* f = w.rhs.data();
    T* f1 = f + nd;
    T* x = f1 + nd;  // x, x1 follow
    load(w, f, f1);
    T e0 = T(0), e1 = T(0), scale0 = T(0), scale1 = T(0);
    auto check = [&] {
      if (with_rate) w.factor.multiply2(w.ax, x, x + nd, w.res.data(), w.res.data() + nd);
      else w.factor.multiply(w.ax, x, w.res.data());
      e0 = residual(x, f, w.res.data(), scale0);
      e1 = with_rate ? residual(x + nd, f1, w.res.data() + nd, scale1) : T(0);
      if (!with_rate) std::fill(w.res.begin() + static_cast<std::ptrdiff_t>(nd), w.res.end(), T(0));
      return e0 <= resid_tol_ && e1 <= resid_tol_;
    };
    // The state is solved as an increment from the previous one, x = u + K^-1 (f - K u): the
    // pinned (floppy) unknowns keep their values, so that a floating piece stays where it was
    // instead of jumping to an arbitrary representative (its contacts would flicker). The rate's
    // floppy components are zero: nothing drives them.
    auto attempt = [&](bool refine) {
      w.factor.multiply(w.ax, w.u.data(), x);
      for (std::size_t k = 0; k < nd; ++k) x[k] = f[k] - x[k];
      if (with_rate) std::copy(f1, f1 + nd, x + nd);
      w.factor.solve_in_place(x, m);
      for (std::size_t k = 0; k < nd; ++k) x[k] += w.u[k];
      ++w.stats.solves;
      bool good = check();
      if (refine && !good) {  // one step of iterative refinement
        w.factor.solve_in_place(w.res.data(), m);
        for (std::size_t k = 0; k < m * nd; ++k) x[k] += w.res[k];
        good = check();
      }
      return good;
    };
    bool ok = attempt(true);
    for (int round = 0; !ok && round < 4; ++round) {
      if (unpin_loaded(w, resid_tol_ * std::max(scale0, scale1)) == 0) break;
      ++w.stats.unpin_rounds;
      ok = attempt(false);
    }
    if (!ok) {
      ++w.stats.residual_refactorizations;
      w.stats.solve_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      refactorize(w);
      ok = attempt(false);
    }
    if (!ok)
      throw mechanism_error(detail::cat(
          "event-driven test: the stiffness matrix is singular in a loaded direction at a platen displacement of ",
          w.D, " m (relative residual ", std::max(e0, e1), " > ", resid_tol_, " after a fresh factorisation with ",
          w.factor.pinned_count(), " pinned unknowns): a soft mode was taken for a floppy one; lower the pivot "
          "tolerance (now ", pivot_tol_, ")"));
    std::copy(x, x + nd, w.u.begin());
    if (with_rate) std::copy(x + nd, x + 2 * nd, w.u1.begin());
    w.stats.solve_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // y = K_bonds x: the matrix without the closed contacts' springs.
  void bond_product(const work& w, const std::vector<T>& x, std::vector<T>& y) const {
    w.factor.multiply(w.ax, x.data(), y.data());
    for (std::size_t s = 0; s < grain_.size(); ++s) {
      const std::size_t z = static_cast<std::size_t>(dz_[s]);
      const T on = static_cast<T>(w.top_on[s] + w.bottom_on[s]);
      if (on != T(0)) y[z] -= on * kp_[s] * x[z];
    }
    for (std::size_t b = 0; b < geo_.size(); ++b) {
      if (!w.pair_on[b]) continue;
      const bond_geo& g = geo_[b];
      const T dn = g.n.dot(translation(x, g.dj) - translation(x, g.di));
      for (int k = 0; k < 3; ++k) {
        y[static_cast<std::size_t>(g.di + k)] += g.kn * dn * g.n[k];
        y[static_cast<std::size_t>(g.dj + k)] -= g.kn * dn * g.n[k];
      }
    }
  }

  // ---- derived quantities ----------------------------------------------------------------------

  vec3<T> translation(const std::vector<T>& x, index base) const noexcept {
    const std::size_t o = static_cast<std::size_t>(base);
    return vec3<T>(x[o], x[o + 1], x[o + 2]);
  }
  vec3<T> phi(const std::vector<T>& x, index base) const noexcept {
    const std::size_t o = static_cast<std::size_t>(base) + 3;
    return vec3<T>(x[o], x[o + 1], x[o + 2]);
  }
  // Relative displacement of the contact point, delta = u_j - u_i + a_i n x theta_i + a_j n x theta_j
  // (theta = phi / R), m.
  vec3<T> bond_delta(const bond_geo& g, const std::vector<T>& x) const noexcept {
    return translation(x, g.dj) - translation(x, g.di) + g.n.cross(g.ai * phi(x, g.di) + g.aj * phi(x, g.dj));
  }

  // Platen forces (N); overlaps below the resolution of the solve are rounding and count as 0.
  T force_top(const work& w) const noexcept {
    const T tol = length_tolerance(w);
    T f = T(0);
    for (std::size_t s = 0; s < grain_.size(); ++s)
      if (w.top_on[s] && top_overlap(w, s) > tol) f += kp_[s] * top_overlap(w, s);
    return f;
  }
  T force_bottom(const work& w) const noexcept {
    const T tol = length_tolerance(w);
    T f = T(0);
    for (std::size_t s = 0; s < grain_.size(); ++s)
      if (w.bottom_on[s] && bottom_overlap(w, s) > tol) f += kp_[s] * bottom_overlap(w, s);
    return f;
  }
  std::size_t contacts(const std::vector<std::uint8_t>& on) const noexcept {
    return static_cast<std::size_t>(std::count(on.begin(), on.end(), std::uint8_t{1}));
  }
  // The resolution of a solved state (m) and of its rate (m per m of platen travel): the
  // residual tolerance times the largest unknown (a normwise bound of the solve's error).
  T length_tolerance(const work& w) const noexcept {
    T umax = T(0);
    for (T v : w.u) umax = std::max(umax, std::abs(v));
    return resid_tol_ * (umax + w.D) + std::numeric_limits<T>::min();
  }
  T rate_tolerance(const work& w) const noexcept {
    T umax = T(0);
    for (T v : w.u1) umax = std::max(umax, std::abs(v));
    return resid_tol_ * (umax + T(1));
  }
  T top_overlap(const work& w, std::size_t s) const noexcept {
    return w.u[static_cast<std::size_t>(dz_[s])] + w.D - gap_top_[s];
  }
  T bottom_overlap(const work& w, std::size_t s) const noexcept {
    return -w.u[static_cast<std::size_t>(dz_[s])] - gap_bottom_[s];
  }

  T elastic_energy(const work& w) const {
    T e = T(0);
    for (std::size_t b = 0; b < geo_.size(); ++b) {
      const bond_geo& g = geo_[b];
      if (!w.intact_mask[b] && !w.pair_on[b]) continue;
      const vec3<T> d = bond_delta(g, w.u);
      const T dn = g.n.dot(d);
      if (!w.intact_mask[b]) {  // a closed contact: overlap w.pair_c - dn
        const T o = w.pair_c[b] - dn;
        e += T(0.5) * g.kn * o * o;
        continue;
      }
      e += T(0.5) * g.kn * dn * dn;
      e += T(0.5) * g.ks * (d - dn * g.n).squaredNorm();
      if (ev_.moments) {
        const vec3<T> rho = g.inv_rj * phi(w.u, g.dj) - g.inv_ri * phi(w.u, g.di);
        const T rn = g.n.dot(rho);
        e += T(0.5) * (g.ktw * rn * rn + g.kr * (rho - rn * g.n).squaredNorm());
      }
    }
    for (std::size_t s = 0; s < grain_.size(); ++s) {
      if (w.top_on[s]) e += T(0.5) * kp_[s] * top_overlap(w, s) * top_overlap(w, s);
      if (w.bottom_on[s]) e += T(0.5) * kp_[s] * bottom_overlap(w, s) * bottom_overlap(w, s);
    }
    return e;
  }

  void fill_particles(const work& w, event_particles<T>& p) const {
    const std::size_t n = grain_.size();
    p.x0 = grain_.centres;
    p.radius = grain_.radii;
    p.u.resize(n);
    p.rotation.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      p.u[s] = translation(w.u, base_[s]);
      p.rotation[s] = phi(w.u, base_[s]) / grain_.radii[s];
    }
  }

  // ---- the initial state -----------------------------------------------------------------------

  void init_state() {
    const std::size_t n = grain_.size(), nb = grain_.bond_count();
    work& w = start_;
    w.ax.assign(w.factor.row_indices().size(), T(0));
    w.mode.assign(nb, static_cast<std::uint8_t>(failure_mode::intact));
    w.intact_mask.assign(nb, 1);
    w.pair_on.assign(nb, 0);
    w.pair_c.assign(nb, T(0));
    w.top_on.assign(n, 0);
    w.bottom_on.assign(n, 0);
    for (std::size_t s = 0; s < n; ++s) {  // the spheres touching a platen at the start
      w.top_on[s] = gap_top_[s] <= T(0);
      w.bottom_on[s] = gap_bottom_[s] <= T(0);
    }
    w.u.assign(unknowns(), T(0));
    w.u1.assign(unknowns(), T(0));
    w.intact = nb;
    const auto t0 = std::chrono::steady_clock::now();
    refactorize(w);
    factor_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    solve(w);
    k_start_ = stiffness(w);
    w.stats = event_stats{};
    w.stats.factorizations = 1;
    w.stats.pinned_max = w.factor.pinned_count();
  }

  // dF_top/dD of the current configuration (N/m).
  T stiffness(const work& w) const noexcept {
    T k = T(0);
    for (std::size_t s = 0; s < grain_.size(); ++s)
      if (w.top_on[s]) k += kp_[s] * (w.u1[static_cast<std::size_t>(dz_[s])] + T(1));
    return k;
  }

  // Overlap of the contact left by broken bond b (m; > 0 closed): its reference overlap minus the
  // separation of the two spheres since bonding.
  T pair_overlap(const work& w, std::size_t b, const std::vector<T>& x) const noexcept {
    return w.pair_c[b] - geo_[b].n.dot(bond_delta(geo_[b], x));
  }
  // YADE's new contact closes when the spheres touch: overlap u_n0 - delta_n, taken at the
  // bond's reference for pairs bonded while overlapping (u_n0 > 0), where stock YADE would start
  // it pre-compressed by kn u_n0.
  T contact_reference(std::size_t b) const noexcept {
    const bond_geo& g = geo_[b];
    const T un0 = grain_.radii[g.i] + grain_.radii[g.j] - (grain_.centres[g.j] - grain_.centres[g.i]).norm();
    return std::min(T(0), un0);
  }

  // ---- one run ---------------------------------------------------------------------------------

  enum class event_kind { cap, bond, top_join, top_leave, bottom_join, bottom_leave, pair_join, pair_leave };
  struct next_event {
    T D;
    event_kind kind = event_kind::cap;
    std::size_t which = 0;
    failure_mode mode = failure_mode::intact;
  };

  // The demands of bond g along u(x) = u0 + x h u1, x in [0, 1], from the relative displacements
  // d0 of u0 and d1 of u1. Parts below the resolution of the solve (tol0, tol1: m and m per unit)
  // are rounding, and taken as zero: a flaw must not break on a residue of a rigid motion.
  detail::demand_path<T> bond_path(const bond_geo& g, const vec3<T>& d0, const vec3<T>& d1, T h, T a_n, T a_s,
                                   T tol0, T tol1) const noexcept {
    T dn0 = g.n.dot(d0), dn1 = g.n.dot(d1);
    vec3<T> s0 = d0 - dn0 * g.n, s1 = d1 - dn1 * g.n;
    if (std::abs(dn0) <= tol0) dn0 = T(0);
    if (std::abs(dn1) <= tol1) dn1 = T(0);
    if (s0.norm() <= tol0) s0.setZero();
    if (s1.norm() <= tol1) s1.setZero();
    const T ks2 = g.ks * g.ks;
    detail::demand_path<T> p;
    p.t0 = g.kn * dn0;  // tension = -Fn = kn (separation)
    p.t1 = g.kn * dn1 * h;
    p.s0 = ks2 * s0.squaredNorm();
    p.s1 = ks2 * h * s0.dot(s1);
    p.s2 = ks2 * h * h * s1.squaredNorm();
    p.a_n = a_n;
    p.a_s = a_s;
    p.tan_phi = tan_phi_;
    return p;
  }

  template <class Observer>
  class runner {
   public:
    runner(const event_driven_test& t, const bond_strengths<T>& st, Observer& obs)
        : t_(t), st_(st), obs_(obs), w_(t.start_), view_(&t, &w_, &version_), ejected_(t.grain_.size(), 0) {
      fragments_ = fragment_statistics(t_.grain_, w_.intact_mask).first;
    }

    event_result<T> go() {
      const auto clock0 = std::chrono::steady_clock::now();
      res_.bonds_initial = t_.grain_.bond_count();
      res_.diameter = t_.diameter_;
      res_.dt = T(0);
      res_.stability_limit = T(0);
      detail::call_start(obs_, view_);
      stop_reason reason = stop_reason::displacement_cap;
      bool stopped = !report();
      if (stopped) reason = stop_reason::observer;
      else if (auto r = after_report()) {
        stopped = true;
        reason = *r;
      }
      std::uint64_t stall = 0;
      const std::uint64_t stall_limit = 8 * (2 * t_.grain_.size() + t_.grain_.bond_count()) + 64;
      while (!stopped) {
        const auto ts = std::chrono::steady_clock::now();
        const next_event ev = find_next();
        w_.stats.scan_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
        // Contacts that change right here first: the rates of the configuration are consistent
        // only once none does, and only then does a zero stiffness mean a mechanism.
        const bool contact_now = ev.kind != event_kind::cap && ev.kind != event_kind::bond && !(ev.D > w_.D);
        if (!contact_now)
          if (auto m = mechanism_check(ev)) {
            reason = *m;
            break;
          }
        if (ev.kind == event_kind::cap) {
          advance(t_.cap_);
          if (!report()) reason = stop_reason::observer;
          else reason = stop_reason::displacement_cap;
          break;
        }
        const bool moved = ev.D > w_.D;
        advance(ev.D);
        stall = moved ? 0 : stall + 1;
        if (stall > stall_limit)
          throw numerical_error(detail::cat("event-driven test: the contact active set cycles at a platen ",
                                            "displacement of ", w_.D, " m"));
        ++w_.stats.events;
        if (moved) {  // the state at the event (a vertex of the load path)
          if (!report()) {
            reason = stop_reason::observer;
            break;
          }
          if (auto r = after_report()) {
            reason = *r;
            break;
          }
        }
        if (ev.kind != event_kind::bond) {
          flip_contact(ev);
          t_.solve(w_);
          continue;
        }
        // A bond reached its criterion: break it, then the avalanche at this displacement.
        group_.assign(1, {ev.which, ev.mode});
        if (t_.ev_.avalanche == avalanche_rule::all_overloaded) group_ = ties_;
        std::optional<stop_reason> r;
        for (;;) {
          save_state();
          // Many breaks at once: a new factorisation is cheaper than their rank-1 downdates. The
          // choice changes the rounding of every later solve, so it is made from a cost model of
          // the pattern (a rank-1 modification touches at most nnz(L) entries; a factorisation
          // costs factorization_work()), never from measured times: a result must not depend
          // on the machine's load (campaigns are reproducible bit for bit, docs/campaign.md).
          if (group_.size() > 1) {
            const double terms = static_cast<double>(group_.size() * static_cast<std::size_t>(t_.bond_terms()));
            if (terms * static_cast<double>(t_.start_.factor.factor_nonzeros()) > t_.start_.factor.factorization_work())
              w_.dirty = true;
          }
          for (const auto& [b, mode] : group_) break_bond(b, mode);
          eject_loose();
          bool away = false, took_out = false;
          std::string failure;  // why the re-solve failed, if it did
          std::pair<std::size_t, T> first_runaway{};  // the runaway that led to the last ejection
          do {  // each round that ejects a squeezed piece takes out at least one sub-sphere
            try {
              t_.solve(w_);
              away = runaway();
              if (!away) {
                const int settled = settle_contacts();
                away = settled < 0;
                if (settled > 0) t_.solve(w_);  // the rate of the settled configuration
              }
            } catch (const numerical_error& e) {
              // After an ejection: what was taken out held the main body up, and the runaway
              // before stands. A re-solve that fails ends the test before these breaks, as a
              // mechanism, so that a campaign keeps the test's peak so far (docs/event-driven.md,
              // "Squeezed-out pieces"): with broken bonds as contacts any failure (a loaded soft
              // mode, contacts that do not settle), with bonds removed a loaded soft mode
              // (mechanism_error: the breaks left the network singular in a loaded direction;
              // paper's particle, SD/Av 2.03, seed 11328397237017711508, at 27.2 um). Otherwise,
              // or with throw_on_mechanism, the error is the caller's.
              const bool soft = !t_.ev_.throw_on_mechanism &&
                                (t_.ev_.broken == broken_bond_rule::contact ||
                                 dynamic_cast<const mechanism_error*>(&e) != nullptr);
              if (!took_out && !soft) throw;
              if (!took_out) failure = e.what();
              else std::tie(runaway_sphere_, runaway_jump_) = first_runaway;
              away = true;
              break;
            }
            if (away) first_runaway = {runaway_sphere_, runaway_jump_};
            took_out = away && eject_squeezed();
          } while (took_out);
          if (away) {  // the new equilibrium lies beyond the linear model: end before these breaks
            restore_state();
            w_.stats.mechanism = failure.empty() ? describe_runaway() : describe_failure(failure);
            if (t_.ev_.throw_on_mechanism) throw mechanism_error(w_.stats.mechanism);
            r = dropped() && t_.load_path_lost(w_) ? stop_reason::load_path_lost : stop_reason::mechanism;
            break;
          }
          if (!report()) {
            r = stop_reason::observer;
            break;
          }
          if ((r = after_report())) break;
          if (!overloaded()) break;
        }
        if (r) {
          reason = *r;
          break;
        }
      }
      finish(reason);
      res_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
      detail::call_end(obs_, view_, res_);
      return {res_, std::move(w_.stats)};
    }

   private:
    // u(D') = u(D) + (D' - D) u1 in the current configuration.
    void advance(T d) {
      const T h = d - w_.D;
      if (h != T(0))
        for (std::size_t k = 0; k < w_.u.size(); ++k) w_.u[k] += h * w_.u1[k];
      w_.D = d;
    }

    T time() const { return w_.D / t_.opts_.velocity; }

    // Reports the current state to the observers (breaks queued since the last report first);
    // false if an observer asked to stop.
    bool report() {
      ++version_;
      info_.step = steps_;
      info_.time = time();
      info_.displacement = w_.D;
      info_.force_top = t_.force_top(w_);
      info_.force_bottom = t_.force_bottom(w_);
      info_.bonds_intact = w_.intact;
      if (info_.force_top > peak_) {
        peak_ = info_.force_top;
        peak_disp_ = w_.D;
      }
      info_.peak_force = peak_;
      for (const auto& b : queued_) {
        break_info<T> bi = b;
        bi.step = steps_;
        detail::call_break(obs_, bi);
      }
      queued_.clear();
      ++steps_;
      return detail::call_step(obs_, view_, info_) != control::stop;
    }

    // The fixture's stop rules after a reported state (diametral_test's order).
    std::optional<stop_reason> after_report() {
      if (w_.D >= t_.cap_) return stop_reason::displacement_cap;
      if (t_.opts_.max_steps > 0 && steps_ >= t_.opts_.max_steps) return stop_reason::step_limit;
      if (dropped() && t_.load_path_lost(w_)) return stop_reason::load_path_lost;
      return std::nullopt;
    }
    bool dropped() const {
      return t_.opts_.stop_drop > T(0) && peak_ > T(0) && info_.force_top < t_.opts_.stop_drop * peak_ &&
             w_.intact < t_.grain_.bond_count();
    }

    // A configuration whose platen stiffness is zero while the top platen pushes a sub-sphere
    // moves spheres without deforming a spring (and, with F = dE/dD, carries no force). That is a
    // seating: the grain or a piece of it turns or slides until a sphere reaches a platen or a
    // broken bond's contact closes, as long as that happens within max_free_travel of platen
    // travel (by default the smallest radius: beyond it the rigid motion would run into spheres
    // the model has no contact with, and its linearised rotation would be off by more than a few
    // per cent of a radius). Otherwise the network has become a mechanism.
    std::optional<stop_reason> mechanism_check(const next_event& ev) {
      bool pushing = false;
      T kp_top = T(0);
      for (std::size_t s = 0; s < t_.grain_.size(); ++s)
        if (w_.top_on[s]) {
          pushing = true;
          kp_top = std::max(kp_top, t_.kp_[s]);
        }
      const T k = t_.stiffness(w_);
      if (!pushing || k > t_.stiff_tol_ * kp_top) {  // loaded, or the platen travels through empty space
        free_start_ = std::numeric_limits<T>::quiet_NaN();
        return std::nullopt;
      }
      if (std::isnan(free_start_)) free_start_ = w_.D;
      const bool closes = ev.kind == event_kind::top_join || ev.kind == event_kind::bottom_join ||
                          ev.kind == event_kind::pair_join;
      if (closes && ev.D - free_start_ <= t_.free_travel_) return std::nullopt;
      w_.stats.mechanism = describe_mechanism(k, kp_top, closes, ev);
      if (t_.ev_.throw_on_mechanism) throw mechanism_error(w_.stats.mechanism);
      if (dropped() && t_.load_path_lost(w_)) return stop_reason::load_path_lost;
      return stop_reason::mechanism;
    }

    std::string describe_mechanism(T k, T kp_top, bool closes, const next_event& ev) const {
      std::ostringstream os;
      std::size_t driven = 0;
      std::string list;
      for (std::size_t s = 0; s < t_.grain_.size(); ++s)
        if (t_.translation(w_.u1, t_.base_[s]).norm() >= T(0.5)) {
          if (driven < 8) list += detail::cat(driven ? ", " : "", s);
          ++driven;
        }
      if (driven > 8) list += ", ...";
      os << "event-driven test: the bonded network became a mechanism at a platen displacement of "
         << detail::format_value(w_.D) << " m: the top platen drives " << driven << " sub-sphere"
         << (driven == 1 ? "" : "s") << " (" << list << ") without deforming any spring (stiffness "
         << detail::format_value(k) << " N/m <= " << detail::format_value(t_.stiff_tol_) << " x "
         << detail::format_value(kp_top) << " N/m) since " << detail::format_value(free_start_) << " m, and ";
      if (closes)
        os << "nothing closes the motion before " << detail::format_value(ev.D) << " m, beyond the free travel "
           << detail::format_value(t_.free_travel_) << " m";
      else
        os << "nothing closes the motion before the displacement cap " << detail::format_value(t_.cap_) << " m";
      if (last_break_ < t_.geo_.size()) {
        const auto& g = t_.geo_[last_break_];
        os << "; last break: bond " << last_break_ << " (sub-spheres " << g.i << "-" << g.j << ", "
           << to_string(static_cast<failure_mode>(w_.mode[last_break_])) << ") at "
           << detail::format_value(last_break_d_) << " m";
      }
      return os.str();
    }

    T length_tolerance() const { return t_.length_tolerance(w_); }
    T rate_tolerance() const { return t_.rate_tolerance(w_); }

    // The next event from D along the current configuration: a contact joining or leaving, the
    // first bond failure, or the displacement cap. Ties go to contacts.
    next_event find_next() {
      next_event best{t_.cap_};
      std::pair<T, T> best_key{};
      const bool collect = t_.ev_.avalanche == avalanche_rule::all_overloaded;
      if (collect) candidates_.clear();
      const T D = w_.D;
      const T tol_l = length_tolerance(), tol_r = rate_tolerance();
      auto consider = [&](bool on, T o, T o1, event_kind join, event_kind leave, std::size_t which) {
        T at = std::numeric_limits<T>::infinity();
        if (on) {  // force k o >= 0; leaves when o reaches 0 going down
          if (o < -tol_l) at = D;
          else if (o1 < -tol_r) at = D + std::max(T(0), o) / (-o1);
        } else {  // gap -o >= 0; joins when o reaches 0 going up
          if (o > tol_l) at = D;
          else if (o1 > tol_r) at = D + std::max(T(0), -o) / o1;
        }
        if (at < best.D || (at == best.D && best.kind == event_kind::bond)) best = {at, on ? leave : join, which};
      };
      for (std::size_t s = 0; s < t_.grain_.size(); ++s) {
        if (ejected_[s]) continue;
        const std::size_t z = static_cast<std::size_t>(t_.dz_[s]);
        consider(w_.top_on[s] != 0, w_.u[z] + D - t_.gap_top_[s], w_.u1[z] + T(1), event_kind::top_join,
                 event_kind::top_leave, s);
        consider(w_.bottom_on[s] != 0, -w_.u[z] - t_.gap_bottom_[s], -w_.u1[z], event_kind::bottom_join,
                 event_kind::bottom_leave, s);
      }
      // One path for every bond, to the first platen event or the cap, so that bonds failing at
      // the same displacement (flaws at x = 0) are seen as ties.
      const T h = best.D - D;
      for (std::size_t b = 0; b < t_.geo_.size(); ++b) {
        const bond_geo& g = t_.geo_[b];
        if (w_.intact_mask[b]) {
          const detail::demand_path<T> p = t_.bond_path(g, t_.bond_delta(g, w_.u), t_.bond_delta(g, w_.u1), h,
                                                        st_.normal[b], st_.shear[b], tol_l, tol_r);
          const auto [x, mode] = detail::first_failure(t_.crit_, p);
          if (x <= T(1)) {
            const T at = D + x * h;
            if (collect) candidates_.push_back({at, b, mode});
            if (at < best.D) {
              best = {at, event_kind::bond, b, mode};
              best_key = tie_key(p, x, h, mode);
            } else if (at == best.D && best.kind == event_kind::bond) {
              // Ties (flaws with a positive demand rate fail together at x = 0): the bond whose
              // demand grows fastest relative to its capacity, then the fastest, first.
              const auto key = tie_key(p, x, h, mode);
              if (key > best_key) {
                best = {at, event_kind::bond, b, mode};
                best_key = key;
              }
            }
          }
        } else if (t_.ev_.broken == broken_bond_rule::contact && pair_live(b)) {
          consider(w_.pair_on[b] != 0, t_.pair_overlap(w_, b, w_.u), -g.n.dot(t_.bond_delta(g, w_.u1)),
                   event_kind::pair_join, event_kind::pair_leave, b);
        }
      }
      if (best.D >= t_.cap_ && best.kind != event_kind::cap) best = next_event{t_.cap_};
      if (collect && best.kind == event_kind::bond) {  // the bonds failing at the same displacement
        ties_.clear();
        const T slack = T(8) * std::numeric_limits<T>::epsilon() * std::abs(best.D);
        for (const auto& c : candidates_)
          if (c.at <= best.D + slack) ties_.emplace_back(c.which, c.mode);
      }
      return best;
    }

    // (rate / capacity, rate) of the failing demand at x of path p (per unit D; h: D per unit x).
    static std::pair<T, T> tie_key(const detail::demand_path<T>& p, T x, T h, failure_mode mode) {
      const bond_demand<T> d = p.at(x);
      T rate, cap;
      if (mode == failure_mode::tension) {
        rate = p.t1;
        cap = d.tension_capacity;
      } else {
        rate = d.shear > T(0) ? (p.s1 + x * p.s2) / d.shear : std::sqrt(p.s2);
        cap = d.shear_capacity;
      }
      if (h > T(0)) rate /= h;
      const T inf = std::numeric_limits<T>::infinity();
      return {cap > T(0) ? rate / cap : (rate > T(0) ? inf : T(0)), rate};
    }

    void flip_contact(const next_event& ev) {
      ++w_.stats.contact_changes;
      switch (ev.kind) {
        case event_kind::top_join:
          w_.top_on[ev.which] = 1;
          t_.change_platen(w_, ev.which, T(1));
          break;
        case event_kind::top_leave:
          w_.top_on[ev.which] = 0;
          t_.change_platen(w_, ev.which, T(-1));
          break;
        case event_kind::bottom_join:
          w_.bottom_on[ev.which] = 1;
          t_.change_platen(w_, ev.which, T(1));
          break;
        case event_kind::bottom_leave:
          w_.bottom_on[ev.which] = 0;
          t_.change_platen(w_, ev.which, T(-1));
          break;
        case event_kind::pair_join:
          ++w_.stats.pair_changes;
          w_.pair_on[ev.which] = 1;
          t_.change_bond(w_, ev.which, 0, 1, T(1));
          break;
        case event_kind::pair_leave:
          ++w_.stats.pair_changes;
          w_.pair_on[ev.which] = 0;
          w_.pair_c[ev.which] = t_.contact_reference(ev.which);  // open: YADE erases it
          t_.change_bond(w_, ev.which, 0, 1, T(-1));
          break;
        default: break;
      }
    }

    // After a jump at fixed D (a break), the contacts that went into tension leave and the
    // spheres that went into a platen or into a broken bond's neighbour join. The equilibrium is
    // the minimum of the convex, once differentiable energy
    //   E(u) = 1/2 u^T K_bonds u + sum_c 1/2 k_c max(0, o_c(u))^2
    // (o_c the overlap of contact c, affine in u), whose forces are unique. Found by Newton's
    // method on E with an exact line search (the semismooth Newton / primal-dual active set
    // method of Hintermueller, Ito & Kunisch, SIAM J. Optim. 13 (2002) 865, damped so that it
    // cannot cycle): the active set of the Newton step is the set of contacts that overlap at the
    // current point, the step is the solve with that set, the line search minimises E along it.
    struct contact_ref {
      event_kind join, leave;
      std::size_t which;
    };
    // Overlap of contact c at the unknowns x (m), its stiffness, whether it is closed.
    T overlap_of(const contact_ref& c, const std::vector<T>& x) const {
      const std::size_t s = c.which;
      switch (c.join) {
        case event_kind::top_join: return x[static_cast<std::size_t>(t_.dz_[s])] + w_.D - t_.gap_top_[s];
        case event_kind::bottom_join: return -x[static_cast<std::size_t>(t_.dz_[s])] - t_.gap_bottom_[s];
        default: return t_.pair_overlap(w_, s, x);
      }
    }
    T stiffness_of(const contact_ref& c) const {
      return c.join == event_kind::pair_join ? t_.geo_[c.which].kn : t_.kp_[c.which];
    }
    bool closed(const contact_ref& c) const {
      switch (c.join) {
        case event_kind::top_join: return w_.top_on[c.which] != 0;
        case event_kind::bottom_join: return w_.bottom_on[c.which] != 0;
        default: return w_.pair_on[c.which] != 0;
      }
    }
    void candidates(std::vector<contact_ref>& out) const {
      out.clear();
      for (std::size_t s = 0; s < t_.grain_.size(); ++s) {
        if (ejected_[s]) continue;
        out.push_back({event_kind::top_join, event_kind::top_leave, s});
        out.push_back({event_kind::bottom_join, event_kind::bottom_leave, s});
      }
      if (t_.ev_.broken == broken_bond_rule::contact)
        for (std::size_t b = 0; b < t_.geo_.size(); ++b)
          if (!w_.intact_mask[b] && pair_live(b)) out.push_back({event_kind::pair_join, event_kind::pair_leave, b});
    }

    // Returns 1 if a contact changed (the rate w_.u1 is then stale), 0 if none did, -1 if the
    // iterates ran away beyond the free travel (see runaway()).
    int settle_contacts() {
      std::vector<contact_ref>& cs = contacts_;
      candidates(cs);
      last_d_.assign(cs.size(), T(0));
      const std::size_t limit = 4 * cs.size() + 64;
      // Past this many steps the boundary rule below is cycling at the resolution (two contacts
      // of one sub-sphere at zero overlap, each closing as the other opens, for thousands of steps:
      // docs/event-driven.md, "Contacts that do not settle"): from then on a contact on the boundary
      // keeps its state after a full Newton step, which solves the model within the resolution.
      const std::size_t cycle_guard = cs.size() + 64;
      std::vector<T>& u0 = old_u_;
      std::vector<T>& dir = dir_;
      std::vector<T>& y = ky_;
      bool at_solution = true;  // w_.u solves the quadratic model of the current active set
      for (std::size_t it = 0;; ++it) {
        // The active set of the Newton step: the contacts that overlap at the current point; one
        // on the boundary (|o| within the resolution, where a damped step stopped) follows the
        // direction of the last step, so that the next step does not run into it again.
        const bool follow = !at_solution || it < cycle_guard;
        const T tol_l = length_tolerance();
        std::size_t flips = 0;
        last_d_.resize(cs.size(), T(0));
        for (std::size_t q = 0; q < cs.size(); ++q) {
          const contact_ref& c = cs[q];
          const T o = overlap_of(c, w_.u);
          const bool on = closed(c);
          bool want = on;
          if (o > tol_l) want = true;
          else if (o < -tol_l) want = false;
          else if (follow && last_d_[q] > T(0)) want = true;
          else if (follow && last_d_[q] < T(0)) want = false;
          if (want != on) {
            flip_contact(next_event{w_.D, on ? c.leave : c.join, c.which});
            ++flips;
          }
        }
        w_.stats.settle_flips += flips;
        if (flips == 0 && at_solution) return it > 0 ? 1 : 0;
        if (it >= limit)
          throw numerical_error(detail::cat("event-driven test: the contacts do not settle at a platen displacement of ",
                                            w_.D, " m after ", it, " Newton steps"));
        u0 = w_.u;
        t_.solve(w_, false);  // the Newton point
        ++w_.stats.settle_rounds;
        if (runaway()) return -1;
        // Exact line search on E along u0 -> u_N: E'(s) = g0 + s h + sum_c k_c max(0, o_c + s d_c) d_c.
        const std::size_t nd = w_.u.size();
        dir.resize(nd);
        T dmax = T(0);
        for (std::size_t k = 0; k < nd; ++k) {
          dir[k] = w_.u[k] - u0[k];
          dmax = std::max(dmax, std::abs(dir[k]));
        }
        if (dmax <= tol_l) {  // the step is below the resolution: u0 was the solution already
          at_solution = true;
          continue;
        }
        y.resize(nd);
        t_.bond_product(w_, dir, y);  // K_bonds dir
        T g0 = T(0), h = T(0);
        for (std::size_t k = 0; k < nd; ++k) {
          g0 += y[k] * u0[k];
          h += y[k] * dir[k];
        }
        segs_.clear();
        for (std::size_t q = 0; q < cs.size(); ++q) {
          const contact_ref& c = cs[q];
          const T o0 = overlap_of(c, u0), o1 = overlap_of(c, w_.u);
          const T d = o1 - o0;
          last_d_[q] = d;
          if (d == T(0) && !(o0 > T(0))) continue;
          segs_.push_back({o0, d, stiffness_of(c)});
        }
        const T step = line_search(g0, h);
        if (step >= T(1)) {
          at_solution = true;
          continue;
        }
        for (std::size_t k = 0; k < nd; ++k) w_.u[k] = u0[k] + step * dir[k];
        at_solution = false;
      }
    }

    // The root in (0, 1] of the nondecreasing piecewise linear E'(s) (1 if E'(1) <= 0).
    struct segment {
      T o, d, k;
    };
    T line_search(T g0, T h) {
      auto slope = [&](T s) {
        T e = g0 + s * h;
        for (const segment& q : segs_) {
          const T o = q.o + s * q.d;
          if (o > T(0)) e += q.k * o * q.d;
        }
        return e;
      };
      if (!(slope(T(0)) < T(0))) return T(1);  // not a descent direction (rounding): take the step
      if (slope(T(1)) <= T(0)) return T(1);
      // Breakpoints where a contact opens or closes, then the root on the bracketing piece.
      std::vector<T>& bp = breaks_;
      bp.clear();
      for (const segment& q : segs_)
        if (q.d != T(0)) {
          const T sc = -q.o / q.d;
          if (sc > T(0) && sc < T(1)) bp.push_back(sc);
        }
      std::sort(bp.begin(), bp.end());
      bp.push_back(T(1));
      T lo = T(0), elo = slope(T(0));
      for (const T hi : bp) {
        const T ehi = slope(hi);
        if (ehi >= T(0)) {  // E' is linear on (lo, hi): its root
          return ehi > elo ? lo + (hi - lo) * (-elo) / (ehi - elo) : hi;
        }
        lo = hi;
        elo = ehi;
      }
      return T(1);
    }

    // The state before a group of breaks, to end the test there if their equilibrium lies beyond
    // the linear model.
    void save_state() {
      saved_u_ = w_.u;
      saved_u1_ = w_.u1;
      saved_top_ = w_.top_on;
      saved_bottom_ = w_.bottom_on;
      saved_pair_ = w_.pair_on;
      saved_c_ = w_.pair_c;
      saved_last_ = {last_break_, last_break_d_};
      saved_ejected_ = ejected_;
      saved_fragments_ = fragments_;
    }
    void restore_state() {
      w_.u = saved_u_;
      w_.u1 = saved_u1_;
      w_.top_on = saved_top_;
      w_.bottom_on = saved_bottom_;
      w_.pair_on = saved_pair_;
      w_.pair_c = saved_c_;
      for (const auto& [b, mode] : group_) {
        if (mode == failure_mode::tension) --res_.bonds_broken_tension;
        else --res_.bonds_broken_shear;
        w_.mode[b] = static_cast<std::uint8_t>(failure_mode::intact);
        w_.intact_mask[b] = 1;
        ++w_.intact;
        --w_.stats.breaks;
        queued_.pop_back();
      }
      std::tie(last_break_, last_break_d_) = saved_last_;
      if (saved_ejected_ != ejected_) {  // the ejection's flips are undone by the saved active set
        for (std::size_t s = 0; s < ejected_.size(); ++s)
          if (ejected_[s] && !saved_ejected_[s]) --w_.stats.ejected;
        ejected_ = saved_ejected_;
      }
      fragments_ = saved_fragments_;
      w_.dirty = true;  // the factor is that of the broken state; refactorise should anyone solve
    }
    // loose_piece_rule::eject. With broken bonds removed, a piece that breaks cut off from the main
    // body (the most massive fragment of intact bonds) touches it through no spring: unless the
    // bottom platen holds it, it carries no load, and a top platen it alone touches would drive
    // it without resistance (the test would end as a mechanism, or as a lost load path, at the
    // first chip). Each piece that does not rest on the bottom platen is taken out: its platen
    // contacts open and never join again, and the top platen passes on to the main body
    // (docs/event-driven.md, "Loose pieces"). Pieces on the bottom platen stay (a column the top
    // platen will load, or load already); so does everything once the grain has split (the main
    // body below split_fraction of the mass), where the stop rule takes over. Pieces are looked
    // at when a break adds a fragment (one that later leaves the bottom platen waits for the next).
    void eject_loose() {
      if (t_.ev_.broken != broken_bond_rule::removed || t_.ev_.loose != loose_piece_rule::eject) return;
      std::uint32_t main = 0;  // the main body's label
      const auto [count, largest] = fragment_statistics(t_.grain_, w_.intact_mask, &label_, &main);
      if (count == fragments_) return;  // no break since the last look cut anything off
      fragments_ = count;
      if (largest < t_.opts_.split_fraction) return;
      const std::size_t n = t_.grain_.size();
      piece_touch_.assign(n, 0);
      for (std::size_t s = 0; s < n; ++s) piece_touch_[label_[s]] |= w_.bottom_on[s];
      for (std::size_t s = 0; s < n; ++s) {
        if (ejected_[s] || label_[s] == main || piece_touch_[label_[s]]) continue;
        ejected_[s] = 1;
        ++w_.stats.ejected;
        if (w_.top_on[s]) flip_contact(next_event{w_.D, event_kind::top_leave, s});
        if (w_.bottom_on[s]) flip_contact(next_event{w_.D, event_kind::bottom_leave, s});
      }
    }

    // loose_piece_rule::eject with broken bonds as contacts. A piece cut off from the main body
    // keeps its contacts and may carry load through them, so it stays at the cut; but held by
    // frictionless contacts alone it can be squeezed out: the re-solve after a break moves it by
    // more than the free travel (seated paper's particle, seed 2866207269471624992: the
    // two-sphere piece 112-322 under the top platen, by 0.37 mm, at 18 % of FIRE's peak). That
    // motion takes it out of the grain, as a chip flies off; the main body, unless it runs away
    // too, carries on. If every sub-sphere beyond the free travel belongs to such a piece, and
    // none of those pieces rests on the bottom platen, they are taken out (their contacts open
    // and never close again) and the equilibrium is solved again from the displacements before
    // the breaks (the other contacts keep the states the settle left them in, as in any settle);
    // otherwise nothing is. Returns whether anything was taken out.
    bool eject_squeezed() {
      if (t_.ev_.broken != broken_bond_rule::contact || t_.ev_.loose != loose_piece_rule::eject) return false;
      std::uint32_t main = 0;
      const auto [count, largest] = fragment_statistics(t_.grain_, w_.intact_mask, &label_, &main);
      if (count < 2 || largest < t_.opts_.split_fraction) return false;
      const std::size_t n = t_.grain_.size();
      piece_touch_.assign(n, 0);  // 1: rests on the bottom platen; 2: runs away (and does not)
      for (std::size_t s = 0; s < n; ++s)
        if (w_.bottom_on[s] || saved_bottom_[s]) piece_touch_[label_[s]] = 1;
      bool any = false;
      for (std::size_t s = 0; s < n; ++s) {
        if (ejected_[s] || !(jump(s) > t_.free_travel_)) continue;
        // The main body running away is a mechanism. A piece on the bottom platen may hold the
        // main body up, so it stays, as eject_loose leaves it (taking out such a piece, 7 spheres,
        // seated, seed 3972301537467247044, left the stiffness singular in a loaded direction).
        if (label_[s] == main || piece_touch_[label_[s]] == 1) return false;
        piece_touch_[label_[s]] = 2;
        any = true;
      }
      if (!any) return false;
      for (std::size_t s = 0; s < n; ++s) {
        if (ejected_[s] || piece_touch_[label_[s]] != 2) continue;
        ejected_[s] = 1;
        ++w_.stats.ejected;
        if (w_.top_on[s]) flip_contact(next_event{w_.D, event_kind::top_leave, s});
        if (w_.bottom_on[s]) flip_contact(next_event{w_.D, event_kind::bottom_leave, s});
      }
      for (std::size_t b = 0; b < t_.geo_.size(); ++b)
        if (w_.pair_on[b] && !pair_live(b)) flip_contact(next_event{w_.D, event_kind::pair_leave, b});
      w_.u = saved_u_;  // the pieces left float (pinned) where they were before the breaks
      return true;
    }
    // A broken bond can be a contact unless one of its sub-spheres was taken out.
    bool pair_live(std::size_t b) const { return !ejected_[t_.geo_[b].i] && !ejected_[t_.geo_[b].j]; }
    // How far sub-sphere s has moved since the state before the current breaks.
    T jump(std::size_t s) const {
      return (t_.translation(w_.u, t_.base_[s]) - t_.translation(saved_u_, t_.base_[s])).norm();
    }

    // A re-solve at fixed D that moves a sub-sphere by more than the free travel (the smallest
    // radius by default) is a snap-through the linear model cannot follow: a near-mechanism whose
    // motion would bring spheres into contacts the model does not have, with rotations no longer
    // small.
    bool runaway() {
      T far = T(0);
      for (std::size_t s = 0; s < t_.grain_.size(); ++s) {
        if (ejected_[s]) continue;
        const T d = jump(s);
        if (d > far) {
          far = d;
          runaway_sphere_ = s;
        }
      }
      runaway_jump_ = far;
      return far > t_.free_travel_;
    }
    // The start both mechanism messages share: where it happened and which break group caused it.
    std::string describe_break_group(const char* lead) const {
      const auto& g = t_.geo_[group_.front().first];
      return detail::cat("event-driven test: the bonded network became a mechanism at a platen displacement of ",
                         w_.D, " m: ", lead, "breaking bond ", group_.front().first, " (sub-spheres ", g.i, "-", g.j,
                         ")", group_.size() > 1 ? detail::cat(" and ", group_.size() - 1, " more") : std::string());
    }
    std::string describe_failure(const std::string& why) const {
      return detail::cat(describe_break_group("the re-solve after "), " failed (", why,
                         "); the test ends before that break");
    }
    std::string describe_runaway() const {
      return detail::cat(describe_break_group(""), " would move sub-sphere ", runaway_sphere_, " by ", runaway_jump_,
                         " m at fixed displacement, more than the free travel ", t_.free_travel_,
                         " m (a snap-through beyond the linear model); the test ends before that break");
    }

    void break_bond(std::size_t b, failure_mode mode) {
      const bond_geo& g = t_.geo_[b];
      ++w_.stats.breaks;
      w_.mode[b] = static_cast<std::uint8_t>(mode);
      w_.intact_mask[b] = 0;
      --w_.intact;
      if (mode == failure_mode::tension) ++res_.bonds_broken_tension;
      else ++res_.bonds_broken_shear;
      last_break_ = b;
      last_break_d_ = w_.D;
      const vec3<T> mid = T(0.5) * (t_.grain_.centres[g.i] + t_.translation(w_.u, g.di) + t_.grain_.centres[g.j] +
                                    t_.translation(w_.u, g.dj));
      break_info<T> bi;
      bi.bond = static_cast<std::uint32_t>(b);
      bi.time = time();
      bi.displacement = w_.D;
      bi.mode = mode;
      bi.position = mid;
      queued_.push_back(bi);
      // What is left (broken_bond_rule::contact): after a shear break in compression the pair stays
      // a closed contact with the bond's reference (YADE keeps unp); otherwise an open contact that
      // closes when the spheres touch again.
      const T dn = g.n.dot(t_.bond_delta(g, w_.u));
      const bool keep = mode == failure_mode::shear && t_.ev_.broken == broken_bond_rule::contact && dn <= T(0);
      w_.pair_on[b] = keep ? 1 : 0;
      w_.pair_c[b] = keep ? T(0) : t_.contact_reference(b);
      t_.change_bond(w_, b, keep ? 1 : 0, t_.bond_terms(), T(-1));
    }

    // The bonds to break next at the current D (false if none is overloaded): the most
    // overloaded, with the smallest factor lambda by which its forces would have to be scaled to
    // reach its criterion (Rots et al. 2008; flaws, lambda = 0, by the larger demand, then by
    // index), or with avalanche_rule::all_overloaded every overloaded bond.
    bool overloaded() {
      group_.clear();
      T best_l = T(0), best_d = T(0);
      const T tol_l = length_tolerance();
      const bool all = t_.ev_.avalanche == avalanche_rule::all_overloaded;
      for (std::size_t b = 0; b < t_.geo_.size(); ++b) {
        if (!w_.intact_mask[b]) continue;
        const bond_geo& g = t_.geo_[b];
        const vec3<T> d = t_.bond_delta(g, w_.u);
        const detail::demand_path<T> p =
            t_.bond_path(g, vec3<T>::Zero(), d, T(1), st_.normal[b], st_.shear[b], tol_l, tol_l);
        const bond_demand<T> now = p.at(T(1));
        const failure_mode m = t_.crit_(now);
        if (m == failure_mode::intact) continue;
        if (all) {
          group_.emplace_back(b, m);
          continue;
        }
        const T l = detail::first_failure(t_.crit_, p).first;
        const T dem = std::max(now.tension, now.shear);
        if (group_.empty() || l < best_l || (l == best_l && dem > best_d)) {
          best_l = l;
          best_d = dem;
          group_.assign(1, {b, m});
        }
      }
      return !group_.empty();
    }

    void finish(stop_reason reason) {
      res_.peak_force = peak_;
      res_.sigma = peak_ / (t_.diameter_ * t_.diameter_);
      res_.displacement_at_peak = peak_disp_;
      res_.bonds_broken = res_.bonds_initial - w_.intact;
      const auto [frags, largest] = fragment_statistics(t_.grain_, w_.intact_mask);
      res_.fragments = frags;
      res_.largest_fragment_fraction = largest;
      res_.steps = steps_;
      res_.reason = reason;
      if (reason == stop_reason::mechanism) res_.stop_detail = w_.stats.mechanism;
      res_.final_time = time();
      res_.final_displacement = w_.D;
      res_.final_force_top = t_.force_top(w_);
      res_.final_force_bottom = t_.force_bottom(w_);
    }

    const event_driven_test& t_;
    const bond_strengths<T>& st_;
    Observer& obs_;
    work w_;
    std::uint64_t version_ = 0;
    state_view view_;
    test_result<T> res_;
    step_info<T> info_;
    std::vector<break_info<T>> queued_;
    std::vector<contact_ref> contacts_;
    std::vector<T> old_u_, dir_, ky_, breaks_, last_d_;
    std::vector<segment> segs_;
    struct candidate {
      T at;
      std::size_t which;
      failure_mode mode;
    };
    std::vector<candidate> candidates_;
    std::vector<std::pair<std::size_t, failure_mode>> group_, ties_;
    std::vector<T> saved_u_, saved_u1_, saved_c_;
    std::vector<std::uint8_t> saved_top_, saved_bottom_, saved_pair_;
    std::pair<std::size_t, T> saved_last_{};
    std::vector<std::uint8_t> ejected_, saved_ejected_;  // sub-spheres of loose pieces taken out
    std::vector<std::uint32_t> label_;
    std::vector<std::uint8_t> piece_touch_;  // per fragment label: 1 on the bottom platen (eject_squeezed: 2 runs away)
    std::size_t fragments_ = 1, saved_fragments_ = 1;  // fragments when eject_loose last looked
    std::size_t runaway_sphere_ = 0;
    T runaway_jump_ = T(0);
    std::uint64_t steps_ = 0;
    T peak_ = T(0), peak_disp_ = T(0);
    std::size_t last_break_ = ~std::size_t{0};
    T last_break_d_ = T(0);
    T free_start_ = std::numeric_limits<T>::quiet_NaN();  // start of a zero-stiffness phase
  };

  // diametral_test's rule (crush::load_path_lost), with the active set's platen contacts; but a top
  // platen that presses on nothing (no overlap above the resolution of the solve) above a grain
  // that has not split is on its way down to it, or has just met it (after a loose piece was
  // ejected, say): quasi-static, it will load it, and the path is not lost.
  bool load_path_lost(const work& w) const {
    const T tol = length_tolerance(w);
    bool pressed = false;
    for (std::size_t s = 0; s < grain_.size() && !pressed; ++s) pressed = w.top_on[s] && top_overlap(w, s) > tol;
    if (!pressed) return fragment_statistics(grain_, w.intact_mask).second < opts_.split_fraction;
    return crush::load_path_lost(
        grain_, w.intact_mask, opts_.split_fraction,
        [&](std::size_t s) { return w.top_on[s] && top_overlap(w, s) > T(0); },
        [&](std::size_t s) { return w.bottom_on[s] && bottom_overlap(w, s) > T(0); });
  }

  agglomerate<T> grain_;
  material<T> spheres_;
  T platen_young_;
  test_options<T> opts_;
  [[no_unique_address]] Criterion crit_;
  event_options<T> ev_;
  T pivot_tol_ = 0, stiff_tol_ = 0, resid_tol_ = 0, tan_phi_ = 0;
  std::vector<index> base_, dz_;  // first unknown of each sphere; its u_z
  std::vector<T> gap_top_, gap_bottom_, kp_;
  std::vector<bond_geo> geo_;
  std::vector<T> scale_;
  T k_scale_ = 0, diameter_ = 0, cap_ = 0, k_start_ = 0, free_travel_ = 0;
  work start_;
  double analysis_seconds_ = 0, factor_seconds_ = 0;
};

}  // namespace crush
