// crush/solve/fire.hpp: quasi-static loading by FIRE relaxation (Bitzek, Koskinen, Gähler,
// Moseler & Gumbsch 2006, "Structural relaxation made simple", PRL 97:170201): move the platen by
// an increment, relax to a force tolerance without breaking bonds, break every overloaded bond at
// that equilibrium, relax again at the same displacement until none is overloaded (the
// avalanche), next increment. Rate-free; keeps the full nonlinear scene (contacts, friction).
#pragma once

#include <crush/core/error.hpp>
#include <crush/core/vec3.hpp>
#include <crush/solve/integrators.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <any>
#include <utility>
#include <vector>

namespace crush {

/// Settings of FIRE loading. Defaults: Bitzek et al.'s FIRE constants; increment and tolerance
/// from the convergence study of docs/speed-accuracy.md.
struct fire_options {
  double increment_strain = 2e-5;   ///< platen increment per load step, as a fraction of d
  double force_tolerance = 1e-3;    ///< equilibrium: max sphere residual <= tol x force scale
  std::size_t n_min = 5;            ///< FIRE N_min
  double f_inc = 1.1;               ///< FIRE f_inc: time-step growth after n_min downhill steps
  double f_dec = 0.5;               ///< FIRE f_dec: time-step cut when going uphill
  double alpha_start = 0.1;         ///< FIRE alpha_start: initial velocity-mixing weight
  double f_alpha = 0.99;            ///< FIRE f_alpha: decay of the mixing weight
  double dt_max_factor = 0.9;       ///< dt_max = this x the stability limit of undamped leapfrog
  bool extrapolate = true;          ///< start each load step from the last step's displacement field
  /// Every force evaluation of a relaxation starts from the history of the last equilibrium
  /// (one incremental step by the whole motion since), so the relaxation's path does not enter
  /// the incremental springs (shear); false: every FIRE iteration updates the history.
  bool committed_history = true;
  /// Avalanches: true lets the bonds that break at an equilibrium release their load through the
  /// explicit damped dynamics at fixed platen (leapfrog, Cundall damping, breakage on), as an
  /// explicit run does in the limit of zero platen speed; false (quasi-static) relaxes between
  /// breaks. Default true: on the 60-sphere grain (20 seeds) it gives the explicit reference's
  /// sigma_0 to +3 %, the quasi-static avalanche +32 % (docs/speed-accuracy.md).
  bool dynamic_avalanche = true;
  double avalanche_damping = 0.2;       ///< the explicit solver's damping, for the same dynamics
  /// A dynamic avalanche ends after this many steps without a break (about 50 P-wave crossings
  /// of the paper's particle). 1000 or 500 are 1.3-1.4x faster but, on 72 seeds of that particle,
  /// raise sigma_0 by 1.5-2.6 % and lower m by 9-17 % (docs/speed-accuracy.md, "The chaos floor").
  std::size_t avalanche_quiet_steps = 2000;
  std::size_t avalanche_max_steps = 2000000;  ///< a dynamic avalanche longer than this throws
  /// Iterations per relaxation. A relaxation that does not converge in this many is counted
  /// (fire_counters::unconverged, reported in the result) and the load step goes on: once the grain
  /// has fallen apart its pieces are mechanisms without an equilibrium, and the stop rule ends the
  /// test soon after.
  std::size_t max_iterations = 20000;
  std::size_t max_avalanche = 100000;   ///< relaxations at one displacement

  /// Throws crush::invalid_argument if a setting is out of range.
  void validate() const {
    require_positive("FIRE increment (strain)", increment_strain);
    require_positive("FIRE force tolerance", force_tolerance);
    require_in_range("FIRE f_inc", f_inc, 1.0, 10.0);
    require_in_range("FIRE f_dec", f_dec, 0.01, 0.999);
    require_in_range("FIRE alpha_start", alpha_start, 1e-6, 1.0);
    require_in_range("FIRE f_alpha", f_alpha, 0.5, 1.0);
    require_in_range("FIRE dt_max factor", dt_max_factor, 0.01, 1.0);
    require_in_range("FIRE avalanche damping", avalanche_damping, 0.0, 0.99);
    if (avalanche_quiet_steps == 0) throw invalid_argument("FIRE avalanche_quiet_steps must be >= 1, got 0");
    if (max_iterations == 0) throw invalid_argument("FIRE max_iterations must be >= 1, got 0");
  }
};

/// Counters of a FIRE test (for the speed-accuracy study).
struct fire_counters {
  std::uint64_t load_steps = 0;       ///< platen increments (load_step calls)
  std::uint64_t relaxations = 0;      ///< FIRE relaxations to equilibrium
  std::uint64_t iterations = 0;       ///< force evaluations (FIRE and dynamic steps)
  std::uint64_t dynamic_steps = 0;    ///< of them, explicit steps of dynamic avalanches
  std::uint64_t unconverged = 0;      ///< relaxations stopped at max_iterations
};

/// The FIRE quasi-static solver, a policy of diametral_test (it is "quasi-static": the fixture
/// drives it by load_step instead of time steps).
struct fire_relaxation {
  static constexpr const char* name = "fire";  ///< solver name, for messages
  static constexpr bool quasi_static = true;   ///< driven by load_step, not by time steps
  fire_options options{};                      ///< settings
  fire_counters counters{};                    ///< work done so far

 private:
  // The last load step's increments of displacement and rotation of every sphere (m, rad), for
  // the extrapolated start of the next one. Type-erased to double: the solver is not a template.
  std::vector<double> du_, dtheta_, theta_, theta_base_;
  // Committed history: the scene at the last equilibrium and the trial scene of an evaluation,
  // kept from one load step to the next (type-erased: the solver is not a template) so that
  // their copies reuse their storage instead of allocating a scene per load step.
  template <class Scene>
  struct committed_scenes {
    Scene base, trial;
  };
  std::any committed_;

  template <class Scene>
  committed_scenes<Scene>& committed_from(const Scene& scene) {
    if (auto* c = std::any_cast<committed_scenes<Scene>>(&committed_)) {
      c->base = scene;
      return *c;
    }
    return committed_.emplace<committed_scenes<Scene>>(committed_scenes<Scene>{scene, scene});
  }

 public:

  /// The stability factor of the MD steps FIRE takes (undamped: 1).
  double stability_factor() const noexcept { return 1.0; }

  /// One load step: the top platen at `offset` (m, < 0 compresses), then relax and break until
  /// no bond is overloaded. `dt0` is the explicit time step and `limit` its stability limit; the
  /// force scale of the tolerance is `force_scale` (N).
  template <class Scene>
  void load_step(Scene& scene, typename Scene::value_type offset, typename Scene::value_type dt0,
                 typename Scene::value_type limit, typename Scene::value_type force_scale) {
    using T = typename Scene::value_type;
    auto& p = scene.particles();
    const std::size_t n = p.size();
    scene.set_top_velocity(T(0));
    scene.set_top_offset(offset);
    ++counters.load_steps;
    std::vector<vec3<T>> u_start = p.u;
    const bool committed = options.committed_history;
    // Committed history: the state of the last equilibrium (positions, orientations, every
    // spring's history); each force evaluation starts from it (trial = base, one incremental
    // step by the whole motion since), as an implicit solver's return mapping does.
    committed_scenes<Scene>* c = nullptr;
    if (committed) {
      scene.update_neighbors();  // a clean candidate list in the committed state
      c = &committed_from(scene);
      theta_base_.assign(Scene::features.rotations ? 3 * n : 0, 0.0);
    }
    if (options.extrapolate && du_.size() == 3 * n) {
      // Predictor: move every sphere by the last step's increment, as one pseudo time step of
      // length dt0 (the incremental bond law sees the motion through v dt and w dt).
      for (std::size_t s = 0; s < n; ++s) {
        const vec3<T> du(static_cast<T>(du_[3 * s]), static_cast<T>(du_[3 * s + 1]), static_cast<T>(du_[3 * s + 2]));
        p.v[s] = du / dt0;
        p.u[s] += du;
        if constexpr (Scene::features.rotations)
          p.w[s] = vec3<T>(static_cast<T>(dtheta_[3 * s]), static_cast<T>(dtheta_[3 * s + 1]),
                           static_cast<T>(dtheta_[3 * s + 2])) / dt0;
      }
      detail::rotate_orientations(p, dt0);
      if (committed) {
        if constexpr (Scene::features.rotations) theta_base_ = dtheta_;
      } else {
        scene.update_neighbors();
        scene.compute_forces(dt0);
        ++counters.iterations;
      }
    }
    // theta_ collects this load step's whole rotation, the predictor's included (as du_ does
    // for the translation), so that the next predictor extrapolates the whole increment.
    if constexpr (Scene::features.rotations) {
      if (options.extrapolate && dtheta_.size() == 3 * n) theta_ = dtheta_;
      else theta_.assign(3 * n, 0.0);
    }
    bool any_broke = false;
    for (std::size_t round = 0;; ++round) {
      if (round >= options.max_avalanche)
        throw numerical_error(detail::cat("FIRE: the avalanche at platen displacement ", -offset,
                                          " m did not end after ", round, " relaxations"));
      if (committed) {
        relax(scene, dt0, limit, force_scale, [&](T) -> const Scene& {
          evaluate_from(c->base, c->trial, scene, dt0);
          return c->trial;
        });
        // Commit the equilibrium's history: the scene takes the last evaluation's state (same
        // positions); what the trial gets back is overwritten by the next evaluation.
        std::swap(scene, c->trial);
      } else {
        relax(scene, dt0, limit, force_scale, [&](T dt_used) -> const Scene& {
          scene.update_neighbors();
          scene.compute_forces(dt_used);  // shear increments: v dt of the last position update
          return scene;
        });
      }
      // At equilibrium and at rest, test every bond once: all overloaded ones break together.
      stop(scene);
      const std::size_t before = scene.new_breaks().size();
      scene.set_breakage(true);
      scene.compute_forces(dt0);
      const bool broke = scene.new_breaks().size() != before;
      if (broke && options.dynamic_avalanche) avalanche(scene, dt0, offset);
      scene.set_breakage(false);
      if (committed) {
        scene.update_neighbors();
        c->base = scene;
        std::fill(theta_base_.begin(), theta_base_.end(), 0.0);
      }
      any_broke = any_broke || broke;
      if (!broke) break;
    }
    if (any_broke) {
      // The motion of a load step with breaks is no prediction of the next one: it holds the
      // release of the broken bonds (and, after a dynamic avalanche, the flight of fragments,
      // which an extrapolation would carry on step after step).
      du_.clear();
      dtheta_.clear();
    } else {
      du_.resize(3 * n);
      for (std::size_t s = 0; s < n; ++s)
        for (int k = 0; k < 3; ++k) du_[3 * s + static_cast<std::size_t>(k)] = static_cast<double>(p.u[s][k] - u_start[s][k]);
      if constexpr (Scene::features.rotations) dtheta_ = theta_;
    }
    scene.advance_step_counter();
  }

  /// Called once before the first load step: validates the options and turns breakage off (the
  /// solver turns it on only to test the bonds at equilibrium and during dynamic avalanches).
  template <class Scene>
  void start(Scene& scene, typename Scene::value_type) {
    options.validate();
    scene.set_breakage(false);
  }

 private:
  // The explicit damped dynamics at fixed platen, breakage on, until no bond has broken for
  // avalanche_quiet_steps steps: the avalanche as an explicit run lives it.
  template <class Scene>
  void avalanche(Scene& scene, typename Scene::value_type dt0, typename Scene::value_type offset) {
    leapfrog<cundall_damping> lf{cundall_damping{options.avalanche_damping}};
    std::size_t quiet = 0, count = scene.new_breaks().size();
    for (std::size_t k = 0; quiet < options.avalanche_quiet_steps; ++k) {
      if (k >= options.avalanche_max_steps)
        throw numerical_error(detail::cat("FIRE: the dynamic avalanche at platen displacement ", -offset,
                                          " m was still breaking bonds after ", k, " steps"));
      lf.step(scene, dt0);
      ++counters.dynamic_steps;
      ++counters.iterations;
      const std::size_t now = scene.new_breaks().size();
      quiet = now == count ? quiet + 1 : 0;
      count = now;
    }
  }

  template <class Scene>
  static void stop(Scene& scene) {
    auto& p = scene.particles();
    for (auto& v : p.v) v.setZero();
    if constexpr (Scene::features.rotations)
      for (auto& w : p.w) w.setZero();
  }

  // The state of the last equilibrium `base`, moved to the current positions and orientations
  // of `scene` in one pseudo step of length dt0, gives the forces (into `trial`, then `scene`).
  // The candidate list of unbonded contacts is made valid in `base` (update_neighbors_for), not
  // in the trial: a trial's rebuild would be lost with the next copy, and once the spheres have
  // moved half the skin from the last equilibrium every later evaluation would rebuild it again.
  template <class Scene>
  void evaluate_from(Scene& base, Scene& trial, Scene& scene, typename Scene::value_type dt0) {
    base.update_neighbors_for(scene.particles().u);
    trial = base;
    auto& tp = trial.particles();
    auto& p = scene.particles();
    const auto& bp = base.particles();
    const std::size_t n = p.size();
    for (std::size_t s = 0; s < n; ++s) {
      tp.u[s] = p.u[s];
      tp.v[s] = (p.u[s] - bp.u[s]) / dt0;
    }
    if constexpr (Scene::features.rotations)
      for (std::size_t s = 0; s < n; ++s)
        for (int k = 0; k < 3; ++k)
          tp.w[s][k] = static_cast<typename Scene::value_type>(theta_base_[3 * s + static_cast<std::size_t>(k)]) / dt0;
    if constexpr (Scene::particles_type::has_orientations) tp.q = p.q;
    trial.compute_forces(dt0);  // its candidate list is valid at these positions (above)
    p.f = tp.f;
    if constexpr (Scene::features.rotations) p.torque = tp.torque;
  }

  template <class Scene, class Evaluate>
  void relax(Scene& scene, typename Scene::value_type dt0, typename Scene::value_type limit,
             typename Scene::value_type force_scale, Evaluate&& evaluate) {
    using T = typename Scene::value_type;
    auto& p = scene.particles();
    const std::size_t n = p.size();
    const T dt_max = static_cast<T>(options.dt_max_factor) * limit;
    T dt = std::min(dt0, dt_max), alpha = static_cast<T>(options.alpha_start), dt_used = dt;
    std::size_t positive = 0;
    stop(scene);
    ++counters.relaxations;
    for (std::size_t it = 0;; ++it) {
      const Scene& forces = evaluate(dt_used);
      ++counters.iterations;
      // Equilibrium: every sphere's net force (and torque over its radius) below the tolerance.
      const T tol = static_cast<T>(options.force_tolerance) *
                    std::max({force_scale, forces.force_top(), forces.force_bottom()});
      T worst2 = T(0), power = T(0), v2 = T(0), f2 = T(0), w2 = T(0), t2 = T(0);
      for (std::size_t s = 0; s < n; ++s) {
        worst2 = std::max(worst2, p.f[s].squaredNorm());
        power += p.f[s].dot(p.v[s]);
        v2 += p.v[s].squaredNorm();
        f2 += p.f[s].squaredNorm();
        if constexpr (Scene::features.rotations) {
          worst2 = std::max(worst2, p.torque[s].squaredNorm() / (p.radius[s] * p.radius[s]));
          power += p.torque[s].dot(p.w[s]);
          w2 += p.w[s].squaredNorm();
          t2 += p.torque[s].squaredNorm();
        }
      }
      if (worst2 <= tol * tol) return;
      if (it >= options.max_iterations) {
        ++counters.unconverged;
        return;
      }
      if (power > T(0)) {  // FIRE mixing: v <- (1 - alpha) v + alpha |v| F/|F|
        const T cv = T(1) - alpha;
        const T cf = f2 > T(0) ? alpha * std::sqrt(v2 / f2) : T(0);
        for (std::size_t s = 0; s < n; ++s) p.v[s] = cv * p.v[s] + cf * p.f[s];
        if constexpr (Scene::features.rotations) {
          const T cw = t2 > T(0) ? alpha * std::sqrt(w2 / t2) : T(0);
          for (std::size_t s = 0; s < n; ++s) p.w[s] = cv * p.w[s] + cw * p.torque[s];
        }
        if (++positive > options.n_min) {
          dt = std::min(dt * static_cast<T>(options.f_inc), dt_max);
          alpha *= static_cast<T>(options.f_alpha);
        }
      } else {  // uphill: stop, shorten the step, restart the mixing
        dt *= static_cast<T>(options.f_dec);
        alpha = static_cast<T>(options.alpha_start);
        positive = 0;
        stop(scene);
      }
      // Semi-implicit Euler MD step.
      for (std::size_t s = 0; s < n; ++s) {
        p.v[s] += dt * p.inv_mass[s] * p.f[s];
        p.u[s] += dt * p.v[s];
      }
      if constexpr (Scene::features.rotations)
        for (std::size_t s = 0; s < n; ++s) {
          p.w[s] += dt * p.inv_inertia[s] * p.torque[s];
          for (int k = 0; k < 3; ++k) {
            const double dth = static_cast<double>(dt * p.w[s][k]);
            theta_[3 * s + static_cast<std::size_t>(k)] += dth;
            if (!theta_base_.empty()) theta_base_[3 * s + static_cast<std::size_t>(k)] += dth;
          }
        }
      detail::rotate_orientations(p, dt);
      dt_used = dt;
    }
  }
};

}  // namespace crush
