// crush/agglomerate/packing.hpp: dense random packings of sub-spheres inside a grain shape.
// Soft-sphere energy minimisation (O'Hern, Silbert, Liu & Nagel 2003) by FIRE (Bitzek et al. 2006).
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/agglomerate/cell_list.hpp>
#include <crush/agglomerate/concepts.hpp>
#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/core/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

namespace crush {

/// What to pack. Give `radius` and `count` (the paper's particles), or one of them: with the
/// radius alone the packer fits as many sub-spheres as it can, with the count alone it finds the
/// largest radius at which they fit.
template <std::floating_point T>
struct packing_options {
  std::size_t count = 0;       ///< number of sub-spheres (0: as many as fit)
  T radius = T(0);             ///< m: mean sub-sphere radius (0: the largest for `count`)
  T polydispersity = T(0);     ///< radii uniform in [R(1-p), R(1+p)] (YADE's rRelFuzz), 0 <= p < 1
  std::uint64_t seed = 1;      ///< the packing is a pure function of (shape, options)
  /// Relative inflation delta of the radii while relaxing: the relaxation stops when every overlap
  /// of the inflated spheres is below 0.9 delta of the radius sum, so that the true spheres are
  /// separated by gaps of at least 0.1 delta (r_i + r_j) and lie at least 0.1 delta r_i inside.
  T inflation = T(2e-3);
  std::size_t max_iterations = 0;  ///< FIRE steps per relaxation (0: automatic)
  /// After packing at the requested radius, compress to jamming (radii grown until the spheres
  /// lock, s_J) and scale the radii back: the structure is then the jammed one, every jammed
  /// contact a gap of the same relative size 1 - 1/s_J (reported as jamming_scale).
  bool jam = false;
};

/// Measured properties of a packing (all from the final, verified configuration).
template <std::floating_point T>
struct packing_report {
  std::size_t n_spheres = 0;  ///< number of sub-spheres packed
  T mean_radius = T(0);     ///< m
  T solid_fraction = T(0);  ///< volume of the sub-spheres / volume of the shape
  T max_overlap = T(0);     ///< m: max over pairs of r_i + r_j - |x_i - x_j| (< 0: the smallest gap)
  T min_clearance = T(0);   ///< m: min over sub-spheres of (distance of the centre inside the boundary - r)
  std::size_t iterations = 0;   ///< FIRE steps over all relaxations
  std::size_t relaxations = 0;  ///< energy minimisations run (1 when radius and count are given)
  T jamming_scale = T(0);       ///< s_J when options.jam (0 otherwise): radii could grow by s_J
};

/// A packing: the sub-spheres (as an agglomerate without bonds, diameter set) and its report.
template <std::floating_point T>
struct packing_result {
  agglomerate<T> grain;       ///< the sub-spheres, no bonds yet (detect_bonds), diameter set
  packing_report<T> report;   ///< what was measured on it
};

/// A packing request that cannot be met. The message and the members say what can be reached.
class packing_error : public invalid_argument {
 public:
  /// The error `what`, with what can be reached instead (see the accessors).
  packing_error(const std::string& what, double reachable_radius, std::size_t reachable_count)
      : invalid_argument(what), reachable_radius_(reachable_radius), reachable_count_(reachable_count) {}
  /// m: a radius at which the requested count was packed (0 if none was tried)
  double reachable_radius() const noexcept { return reachable_radius_; }
  /// how many sub-spheres of the requested radius can be expected to fit (an estimate)
  std::size_t reachable_count() const noexcept { return reachable_count_; }

 private:
  double reachable_radius_;
  std::size_t reachable_count_;
};

namespace detail {

// Densest packing of equal spheres in space, pi / sqrt(18) (Kepler's conjecture; Hales 2005).
inline constexpr double kepler_density = 0.74048048969306104;

template <class W, class S>
class fire_packer {
  using T = typename S::value_type;
  using V = vec3<W>;

 public:
  fire_packer(const S& shape, W scale) : shape_(shape), scale_(scale) {}

  struct relax_result {
    W max_overlap;        // relative: max of pair overlap / (r_i + r_j) and wall overlap / r_i
    bool converged;       // max_overlap <= target
    std::size_t iterations;
  };

  std::vector<V> x;       // centres in units of the mean radius
  std::vector<W> base;    // radii in units of the mean radius (mean 1)

  boundary_query<W> query(const V& p) const {
    const boundary_query<T> q = shape_.query(vec3<T>((p * scale_).template cast<T>()));
    return {static_cast<W>(q.depth) / scale_, q.normal.template cast<W>()};
  }

  // Minimises the harmonic overlap energy of spheres of radii s (1 + delta) base_i until every
  // overlap (relative to the radii s base_i) is below `target`, or the system is jammed.
  relax_result relax(W s, W delta, W target, std::size_t max_iterations) {
    const std::size_t n = x.size();
    rho_.resize(n);
    W rho_max = W(0);
    for (std::size_t i = 0; i < n; ++i) {
      rho_[i] = s * (W(1) + delta) * base[i];
      rho_max = std::max(rho_max, rho_[i]);
    }
    s_ = s;
    skin_ = W(0.3) * s;
    v_.assign(n, V::Zero());
    f_.assign(n, V::Zero());
    wall_ref_.assign(n, V::Constant(std::numeric_limits<W>::infinity()));
    wall_depth_.assign(n, W(0));
    wall_normal_.assign(n, V::Zero());
    rho_max_ = rho_max;
    build_neighbours();
    W max_ov = forces();

    // FIRE parameters (Bitzek et al. 2006, as in DESIGN.md): N_min 5, f_inc 1.1, f_dec 0.5,
    // alpha 0.1, f_alpha 0.99, dt_max 10 dt0. Unit stiffness and mass, lengths in radii: the
    // stiffest mode of a sphere in a cage of 12 has omega^2 ~ 12 x 2, so dt0 = 0.02 is stable.
    const W dt0 = W(0.02) * s, dt_max = W(10) * dt0;
    W dt = dt0, alpha = W(0.1);
    std::size_t since_negative = 0;
    W energy_checkpoint = std::numeric_limits<W>::infinity();
    W overlap_checkpoint = std::numeric_limits<W>::infinity();
    std::size_t it = 0;
    for (; it < max_iterations; ++it) {
      if (max_ov <= target) return {max_ov, true, it};
      if (it % 1000 == 999) {
        // Jammed: the energy no longer falls (a local minimum with overlaps, O'Hern et al. 2003),
        // or the overlaps stay several times the target while shrinking by < 2 % per 1000 steps
        // (a slow creep near jamming; calling it jammed only makes the radius search conservative).
        if (energy_ > W(0.9999) * energy_checkpoint) break;
        if (max_ov > W(4) * target && max_ov > W(0.98) * overlap_checkpoint) break;
        energy_checkpoint = energy_;
        overlap_checkpoint = max_ov;
      }
      W power = W(0), vv = W(0), ff = W(0);
      for (std::size_t i = 0; i < n; ++i) {
        power += f_[i].dot(v_[i]);
        vv += v_[i].squaredNorm();
        ff += f_[i].squaredNorm();
      }
      if (power > W(0)) {
        const W mix = ff > W(0) ? alpha * std::sqrt(vv / ff) : W(0);
        for (std::size_t i = 0; i < n; ++i) v_[i] = (W(1) - alpha) * v_[i] + mix * f_[i];
        if (++since_negative > 5) {
          dt = std::min(dt * W(1.1), dt_max);
          alpha *= W(0.99);
        }
      } else {
        // FIRE 2.0 (Guenole et al. 2020): step back half a step before stopping.
        for (std::size_t i = 0; i < n; ++i) x[i] -= W(0.5) * dt * v_[i];
        for (auto& vi : v_) vi.setZero();
        dt *= W(0.5);
        alpha = W(0.1);
        since_negative = 0;
      }
      W disp2 = W(0);
      for (std::size_t i = 0; i < n; ++i) {
        v_[i] += dt * f_[i];
        x[i] += dt * v_[i];
        disp2 = std::max(disp2, (x[i] - x_built_[i]).squaredNorm());
      }
      if (W(4) * disp2 > skin_ * skin_) build_neighbours();
      max_ov = forces();
    }
    return {max_ov, max_ov <= target, it};
  }

  // The largest factor by which all radii s base_i can be scaled with no overlap and every
  // sphere inside: a packing certificate for a jammed configuration.
  W feasible_scale(W s) {
    const std::size_t n = x.size();
    W best = std::numeric_limits<W>::infinity();
    cell_list<W> cl;
    W rmax = W(0);
    for (W b : base) rmax = std::max(rmax, b);
    cl.build(x, W(2) * rmax * s);
    cl.for_each_candidate_pair([&](std::uint32_t i, std::uint32_t j) {
      const W d = (x[i] - x[j]).norm();
      best = std::min(best, d / (s * (base[i] + base[j])));
    });
    for (std::size_t i = 0; i < n; ++i) best = std::min(best, query(x[i]).depth / (s * base[i]));
    return best;
  }

 private:
  void build_neighbours() {
    cells_.build(x, W(2) * rho_max_ + skin_);
    nb_i_.clear();
    nb_j_.clear();
    cells_.for_each_candidate_pair([&](std::uint32_t i, std::uint32_t j) {
      const W cut = rho_[i] + rho_[j] + skin_;
      if ((x[i] - x[j]).squaredNorm() < cut * cut) {
        nb_i_.push_back(i);
        nb_j_.push_back(j);
      }
    });
    x_built_ = x;
  }

  // Harmonic repulsion (unit stiffness) between overlapping spheres and against the boundary;
  // returns the largest relative overlap and sets energy_.
  W forces() {
    const std::size_t n = x.size();
    for (auto& fi : f_) fi.setZero();
    W max_ov = W(0), energy = W(0);
    for (std::size_t k = 0; k < nb_i_.size(); ++k) {
      const std::uint32_t i = nb_i_[k], j = nb_j_[k];
      const V d = x[i] - x[j];
      const W sum = rho_[i] + rho_[j];
      const W d2 = d.squaredNorm();
      if (d2 >= sum * sum) continue;
      const W dist = std::sqrt(d2);
      const W ov = sum - dist;
      energy += W(0.5) * ov * ov;
      // Coincident centres: push apart along a fixed axis (any direction lowers the energy).
      const V dir = dist > W(0) ? V(d / dist) : V(W(1), W(0), W(0));
      f_[i] += ov * dir;
      f_[j] -= ov * dir;
      // Relative to the true radii s base: an inflated overlap ov means a true gap of
      // (sum/(1+delta)) - dist; the stop rule in relax() accounts for delta through `target`.
      max_ov = std::max(max_ov, ov / (s_ * (base[i] + base[j])));
    }
    for (std::size_t i = 0; i < n; ++i) {
      // depth is 1-Lipschitz: depth(x) >= depth(ref) - |x - ref|; skip exact queries while that
      // bound already keeps the sphere clear of the boundary.
      const W moved = (x[i] - wall_ref_[i]).norm();
      if (!(wall_depth_[i] - moved >= rho_[i])) {
        const boundary_query<W> q = query(x[i]);
        wall_ref_[i] = x[i];
        wall_depth_[i] = q.depth;
        wall_normal_[i] = q.normal;
        if (q.depth < rho_[i]) {
          const W pen = rho_[i] - q.depth;
          energy += W(0.5) * pen * pen;
          f_[i] -= pen * q.normal;
          max_ov = std::max(max_ov, pen / (s_ * base[i]));
        }
      }
    }
    energy_ = energy;
    return max_ov;
  }

  const S& shape_;
  W scale_;
  W s_ = W(1), skin_ = W(0.3), rho_max_ = W(1), energy_ = W(0);
  std::vector<W> rho_;
  std::vector<V> v_, f_, x_built_, wall_ref_, wall_normal_;
  std::vector<W> wall_depth_;
  std::vector<std::uint32_t> nb_i_, nb_j_;
  cell_list<W> cells_;
};

}  // namespace detail

/// Fills `shape` with a dense random packing of sub-spheres (see packing_options).
///
/// Algorithm: the centres start uniformly at random in the shape; the spheres, inflated by
/// 1 + delta, repel each other and the boundary with a harmonic overlap energy, which FIRE
/// minimises (a quench, the jamming protocol of O'Hern et al. 2003). A relaxation succeeds when
/// every inflated overlap is below 0.9 delta, which leaves the true spheres disjoint and inside.
/// With the count alone the radius is found by bisection on the jamming threshold; with the
/// radius alone the count by fixed-point iteration on the jammed solid fraction.
/// Throws packing_error (an invalid_argument) when the request cannot be met, saying what can.
template <Shape S>
packing_result<typename S::value_type> pack(const S& shape, const packing_options<typename S::value_type>& opt) {
  using T = typename S::value_type;
  using W = std::conditional_t<(sizeof(T) < sizeof(double)), double, T>;
  using detail::cat;

  if (opt.count == 0 && !(opt.radius > T(0)))
    throw invalid_argument("packing: give the sub-sphere radius, the count, or both (both are 0)");
  require_non_negative("sub-sphere radius", opt.radius, "m");
  require_in_range("polydispersity", opt.polydispersity, T(0), T(0.9));
  require_in_range("packing inflation", opt.inflation, T(1e-6), T(0.1));
  if (opt.count > 50'000'000)
    throw invalid_argument(cat("sub-sphere count must be <= 50000000, got ", opt.count));

  const W volume = static_cast<W>(shape.volume());
  const W inradius = static_cast<W>(shape.inradius());
  // A grain so large or small that its volume overflows or underflows: every derived number
  // (solid fraction, radii) would be inf, NaN or 0.
  if (!(std::isfinite(volume) && volume >= std::numeric_limits<W>::min() && inradius > W(0)))
    throw invalid_argument(cat("packing: the grain volume ", volume, " m^3 (inradius ", inradius,
                               " m) is not representable in the scalar type"));
  const W p = static_cast<W>(opt.polydispersity);
  const W delta = static_cast<W>(opt.inflation);
  const W target = W(0.9) * delta;
  const W sphere_volume = W(4) / W(3) * std::numbers::pi_v<W>;

  // Radii in units of the mean: uniform in [1 - p, 1 + p], then rescaled to mean exactly 1.
  auto make_radii = [&](std::size_t n, random_engine& g) {
    std::vector<W> r(n, W(1));
    if (p > W(0)) {
      W sum = W(0);
      for (auto& ri : r) {
        ri = W(1) + p * (W(2) * uniform01<W>(g) - W(1));
        sum += ri;
      }
      for (auto& ri : r) ri *= static_cast<W>(n) / sum;
    }
    return r;
  };
  auto cube_sum = [](const std::vector<W>& r) {
    W s = W(0);
    for (W ri : r) s += ri * ri * ri;
    return s;
  };

  const W R_req = static_cast<W>(opt.radius);
  // The packer keeps every sphere 0.1 delta r inside the boundary (see packing_options::inflation).
  if (R_req > W(0) && R_req * (W(1) + p) * (W(1) + W(0.1) * delta) > inradius)
    throw packing_error(cat("sub-sphere radius ", R_req, " m", p > W(0) ? " (largest, with polydispersity, " : "",
                            p > W(0) ? detail::format_value(R_req * (W(1) + p)) + " m)" : std::string(),
                            " does not fit in the grain: the largest ball inside it has radius ", inradius, " m"),
                        static_cast<double>(inradius / ((W(1) + p) * (W(1) + W(0.1) * delta))), opt.count > 0 ? 0 : 1);

  // The unit of length of the relaxation: the requested radius, or an estimate for the count.
  const W n_estimate = opt.count > 0 ? W(0) : W(0.5) * volume / (sphere_volume * R_req * R_req * R_req);
  if (!(n_estimate <= W(50'000'000)))  // the radius alone: the count it implies obeys the count limit
    throw invalid_argument(cat("sub-sphere radius ", R_req, " m is too small for this grain: about ", n_estimate,
                               " sub-spheres would be packed, more than 50000000"));
  const std::size_t n_guess = opt.count > 0 ? opt.count : static_cast<std::size_t>(std::max<W>(1, n_estimate));
  std::size_t iterations = 0, relaxations = 0;
  const auto max_it = [&](std::size_t n) {
    return opt.max_iterations > 0 ? opt.max_iterations : std::size_t(60000) + 20 * n;
  };

  random_engine g = make_stream(opt.seed, 0);
  struct trial {
    std::vector<vec3<W>> x;
    std::vector<W> base;
    W s = W(0);  // the radii are s base in units of `unit`
  };

  // Packs n spheres at the scale s (radii s base, in units of `unit`) from a random start.
  auto start = [&](detail::fire_packer<W, S>& pk, std::size_t n, W unit) {
    pk.base = make_radii(n, g);
    pk.x.resize(n);
    const vec3<W> lo = shape.lower_corner().template cast<W>() / unit;
    const vec3<W> hi = shape.upper_corner().template cast<W>() / unit;
    for (std::size_t i = 0; i < n; ++i) {
      // Rejection from the bounding box is only the initial random cloud, not the packing.
      for (int tries = 0;; ++tries) {
        vec3<W> c;
        for (int k = 0; k < 3; ++k) c[k] = lo[k] + (hi[k] - lo[k]) * uniform01<W>(g);
        if (pk.query(c).depth > W(0) || tries > 10000) {
          pk.x[i] = c;
          break;
        }
      }
    }
  };

  // The largest scale at which the n spheres of pk fit, by bisection on jamming; leaves pk at
  // the best feasible configuration and returns its scale.
  auto find_scale = [&](detail::fire_packer<W, S>& pk, W s_guess) {
    const std::size_t n = pk.x.size();
    W best = W(0), hi = std::numeric_limits<W>::infinity();
    std::vector<vec3<W>> best_x;
    W s = s_guess;
    for (int step = 0; step < 40; ++step) {
      if (!best_x.empty()) pk.x = best_x;  // compress from the last feasible packing
      const auto r = pk.relax(s, delta, target, max_it(n));
      iterations += r.iterations;
      ++relaxations;
      if (r.converged) {
        best = s;
        best_x = pk.x;
      } else {
        hi = std::min(hi, s);
      }
      if (!best_x.empty() && std::isfinite(hi) && hi / best - W(1) < W(2e-3)) break;
      if (best_x.empty()) {
        // Nothing feasible yet: the jammed configuration shrunk until nothing overlaps is, so
        // aim just below that certificate.
        s = std::min(W(0.97) * s, W(0.999) * s * pk.feasible_scale(s));
      } else {
        s = std::isfinite(hi) ? W(0.5) * (best + hi) : s * W(1.03);
      }
    }
    if (best_x.empty()) throw numerical_error("packing: no feasible configuration found while searching the radius");
    pk.x = best_x;
    return best;
  };

  trial result;
  W unit = W(0);
  W jam_scale = W(0);
  if (opt.count > 0 && R_req > W(0)) {
    // The paper's case: count and radius given.
    const std::size_t n = opt.count;
    unit = R_req;
    detail::fire_packer<W, S> pk(shape, unit);
    start(pk, n, unit);
    const W phi = sphere_volume * cube_sum(pk.base) * unit * unit * unit / volume;
    if (p == W(0) && n >= 2 && phi > W(detail::kepler_density)) {
      // Hopeless (Kepler-Hales): say what can be reached, measured when affordable.
      W r_reach = R_req * std::cbrt(W(0.58) / phi);
      const char* how = " (estimated at solid fraction 0.58)";
      if (n <= 20000) {
        packing_options<T> alone = opt;
        alone.radius = T(0);
        alone.jam = false;
        r_reach = static_cast<W>(pack(shape, alone).report.mean_radius);
        how = "";
      }
      const W phi_reach = phi * std::pow(r_reach / R_req, W(3));
      const auto n_reach = static_cast<std::size_t>(std::floor(static_cast<W>(n) * phi_reach / phi));
      throw packing_error(cat(n, " sub-spheres of radius ", R_req, " m would fill ", phi,
                              " of the grain, more than any packing of equal spheres can (0.7405, Kepler-Hales); reached",
                              how, ": ", n, " sub-spheres of radius ", r_reach, " m (solid fraction ", phi_reach,
                              "), or about ", n_reach, " of radius ", R_req, " m"),
                          static_cast<double>(r_reach), n_reach);
    }
    const auto r = pk.relax(W(1), delta, target, max_it(n));
    iterations += r.iterations;
    ++relaxations;
    if (!r.converged) {
      W cert = pk.feasible_scale(W(1));
      if (n <= 20000) {
        // What can be reached: the largest radius for this count, by the search of count-only.
        cert = std::max(cert, find_scale(pk, W(0.98) * cert));
      }
      const W phi_cert = phi * cert * cert * cert;
      throw packing_error(cat(n, " sub-spheres of radius ", R_req, " m (solid fraction ", phi,
                              ") do not fit (the relaxation jammed); reached: ", n, " sub-spheres of radius ", R_req * cert,
                              " m (solid fraction ", phi_cert, "), or about ",
                              static_cast<std::size_t>(std::floor(static_cast<W>(n) * cert * cert * cert)),
                              " of radius ", R_req, " m"),
                          static_cast<double>(R_req * cert), static_cast<std::size_t>(std::floor(static_cast<W>(n) * cert * cert * cert)));
    }
    if (opt.jam) {
      const W sj = find_scale(pk, W(1.01));
      jam_scale = sj;
    }
    result.x = std::move(pk.x);
    result.base = std::move(pk.base);
    result.s = W(1);
  } else if (opt.count > 0) {
    // Count alone: the largest radius at which it fits.
    const std::size_t n = opt.count;
    unit = std::cbrt(W(0.5) * volume / (sphere_volume * static_cast<W>(n)));
    detail::fire_packer<W, S> pk(shape, unit);
    start(pk, n, unit);
    const W rmax = *std::max_element(pk.base.begin(), pk.base.end());
    const W s_in = inradius / unit / rmax;  // a single sphere of the largest radius must fit
    W s = std::min(W(1), W(0.95) * s_in);
    s = find_scale(pk, s);
    s = std::min(s, s_in);
    result.x = std::move(pk.x);
    result.base = std::move(pk.base);
    result.s = s;
  } else {
    // Radius alone: as many as fit. Fixed point n <- n s^3 on the jammed solid fraction.
    unit = R_req;
    std::size_t n = n_guess;
    trial best;
    std::size_t best_n = 0;
    for (int round = 0; round < 6; ++round) {
      detail::fire_packer<W, S> pk(shape, unit);
      start(pk, n, unit);
      const W s = find_scale(pk, W(1));
      if (s >= W(1) && n > best_n) {
        best_n = n;
        best.x = pk.x;
        best.base = pk.base;
        best.s = W(1);
      }
      const std::size_t next = static_cast<std::size_t>(std::floor(static_cast<W>(n) * s * s * s));
      if (next == n || (s >= W(1) && next <= best_n + std::max<std::size_t>(1, n / 500))) break;
      n = std::max<std::size_t>(1, next);
    }
    if (best_n == 0) throw numerical_error(cat("packing: no count of radius ", R_req, " m could be packed"));
    result = std::move(best);
  }

  // Output in T, then verify in T what the algorithm guarantees: no overlap, all inside.
  packing_result<T> out;
  const std::size_t n = result.x.size();
  out.grain.centres.resize(n);
  out.grain.radii.resize(n);
  W rsum = W(0), vsum = W(0);
  for (std::size_t i = 0; i < n; ++i) {
    out.grain.centres[i] = (result.x[i] * unit).template cast<T>();
    out.grain.radii[i] = static_cast<T>(result.s * result.base[i] * unit);
    rsum += result.s * result.base[i] * unit;
    vsum += sphere_volume * std::pow(result.s * result.base[i] * unit, 3);
  }
  out.grain.diameter = shape.nominal_diameter();
  auto& rep = out.report;
  rep.n_spheres = n;
  rep.mean_radius = static_cast<T>(rsum / static_cast<W>(n));
  rep.solid_fraction = static_cast<T>(vsum / volume);
  rep.iterations = iterations;
  rep.relaxations = relaxations;
  rep.jamming_scale = static_cast<T>(jam_scale);
  T max_ov = -std::numeric_limits<T>::infinity();
  {
    cell_list<T> cl;
    const T rmax = *std::max_element(out.grain.radii.begin(), out.grain.radii.end());
    cl.build(out.grain.centres, T(2) * rmax);
    const auto& c = out.grain.centres;
    const auto& r = out.grain.radii;
    cl.for_each_candidate_pair([&](std::uint32_t i, std::uint32_t j) {
      max_ov = std::max(max_ov, r[i] + r[j] - (c[i] - c[j]).norm());
    });
    if (n < 2) max_ov = T(0);
  }
  T min_cl = std::numeric_limits<T>::infinity();
  for (std::size_t i = 0; i < n; ++i)
    min_cl = std::min(min_cl, shape.query(out.grain.centres[i]).depth - out.grain.radii[i]);
  rep.max_overlap = max_ov;
  rep.min_clearance = min_cl;
  const T tol = T(1e-6) * rep.mean_radius;
  if (max_ov > tol || min_cl < -tol)
    throw numerical_error(cat("packing: verification failed (max overlap ", max_ov, " m, min clearance ",
                              min_cl, " m); please report this"));
  return out;
}

}  // namespace crush
