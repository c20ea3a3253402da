// crush/solve/yade_cohesive_batch.hpp: the batched bond set of YADE's cohesive law (with or
// without moments): structure of arrays, stepped in blocks (gather, one branch-free unit-stride loop
// with the same formulas as yade_cohesive::step, docs/yade-reference.md section 6, scatter) that
// compilers vectorise; a bond that breaks, opens or slides this step is redone by the scalar
// step(), so both paths give the same physics.
#pragma once

#include <crush/contact/failure.hpp>
#include <crush/contact/yade_cohesive.hpp>
#include <crush/solve/bond_set.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#if (defined(__AVX2__) && defined(__FMA__)) || defined(__AVX512VL__)
#include <immintrin.h>
#endif

namespace crush {

/// The bond set of yade_cohesive<T, Moments> (chosen by bond_set_for): the interface of
/// generic_bond_set, with each constant and history component in its own array.
template <std::floating_point T, bool Moments = false>
class yade_cohesive_batch_set {
 public:
  using law = yade_cohesive<T, Moments>;         ///< the bond law this set steps
  using bond_type = typename law::bond_type;    ///< the law's per-bond constants
  using state_type = typename law::state_type;  ///< the law's per-bond history

  /// Number of bonds in the set (active bonds; `b` below is a position in 0..size()-1).
  std::size_t size() const noexcept { return i_.size(); }
  /// Index of bond b's first sphere.
  std::uint32_t i(std::size_t b) const noexcept { return i_[b]; }
  /// Index of bond b's second sphere.
  std::uint32_t j(std::size_t b) const noexcept { return j_[b]; }
  /// Bond b's index into agglomerate::bonds (stable across compact()).
  std::uint32_t id(std::size_t b) const noexcept { return id_[b]; }
  /// Bond b's reference separation x0[j] - x0[i] (m).
  vec3<T> d0(std::size_t b) const noexcept { return {d0x_[b], d0y_[b], d0z_[b]}; }

  /// The pair kinematics of bond b from the spheres' current state.
  pair_kinematics<T> kinematics(const sphere_view<T>& sv, std::size_t b) const noexcept {
    return generic_bond_set<law>::make_kinematics(sv, i_[b], j_[b], d0(b));
  }

  /// Bond b's constants, gathered from the arrays.
  bond_type constants(std::size_t b) const noexcept {
    bond_type c;
    c.kn = kn_[b], c.ks = ks_[b], c.normal_adhesion = an_[b], c.shear_adhesion = as_[b];
    if constexpr (Moments) c.kr = kr_[b], c.ktw = ktw_[b];
    return c;
  }
  /// Bond b's history, gathered from the arrays.
  state_type state(std::size_t b) const noexcept {
    state_type s;
    s.normal = vec3<T>(nx_[b], ny_[b], nz_[b]);
    s.shear_force = vec3<T>(fx_[b], fy_[b], fz_[b]);
    s.unp = unp_[b];
    s.cohesion_broken = broken_[b] != T(0);
    return s;
  }

  /// Replaces bond b's constants and history.
  void set(std::size_t b, const bond_type& c, const state_type& s) noexcept { store(b, c, s); }

  /// Whether step_all may scatter four bonds at a time with AVX-512VL (double, where compiled in;
  /// on by default). Off forces the scalar scatter, the vector one's reference: the two give the
  /// same forces to the bit (tests/unit/engine/test_batch.cpp).
  void set_vector_scatter(bool on) noexcept { vector_scatter_ = on; }

  /// Reserves room for n bonds.
  void reserve(std::size_t n) {
    for (auto* v : {&i_, &j_, &id_}) v->reserve(n);
    for (auto* v : columns()) v->reserve(n);
  }

  /// Appends a bond between spheres i and j with agglomerate index `id`, reference separation d0
  /// (m), constants, history and the radii r1, r2 of the two spheres (m; kept, not re-read per step).
  void push(std::uint32_t i, std::uint32_t j, std::uint32_t id, const vec3<T>& d0, const bond_type& c,
            const state_type& s, T r1, T r2) {
    i_.push_back(i), j_.push_back(j), id_.push_back(id);
    d0x_.push_back(d0.x()), d0y_.push_back(d0.y()), d0z_.push_back(d0.z());
    r1_.push_back(r1), r2_.push_back(r2);
    kn_.push_back(0), ks_.push_back(0), an_.push_back(0), as_.push_back(0), unp_.push_back(0), broken_.push_back(0);
    kr_.push_back(0), ktw_.push_back(0);
    nx_.push_back(0), ny_.push_back(0), nz_.push_back(0), fx_.push_back(0), fy_.push_back(0), fz_.push_back(0);
    store(size() - 1, c, s);
  }

  /// Removes the bonds at the sorted positions `gone`, keeping the order of the others.
  void compact(const std::vector<std::uint32_t>& gone) {
    std::size_t out = 0, next = 0;
    const auto cols = columns();
    for (std::size_t b = 0; b < i_.size(); ++b) {
      if (next < gone.size() && gone[next] == b) {
        ++next;
        continue;
      }
      if (out != b) {
        i_[out] = i_[b], j_[out] = j_[b], id_[out] = id_[b];
        for (auto* v : cols) (*v)[out] = (*v)[b];
      }
      ++out;
    }
    i_.resize(out), j_.resize(out), id_.resize(out);
    for (auto* v : cols) v->resize(out);
  }

  /// Steps every bond: the elastic ones add their forces to `out` directly; the others (breaking,
  /// opening, sliding on Coulomb's limit) go through the scalar step and `sink`, as in the generic set.
  ///
  /// The bonds are taken in blocks of `block` (64): a gather loop reads the two spheres' state of
  /// each bond into contiguous block arrays, the arithmetic runs over them with unit stride (so
  /// it vectorises without gathers and with fewer live registers), and a scatter loop adds the
  /// block's forces to the spheres. The block arrays (33 columns of 64, 17 kB in double) stay in L1; the
  /// unblocked loop wrote every output to memory and read it back (docs/performance.md).
  template <class Criterion, class Sink>
  void step_all(const typename law::params_type& p, const sphere_view<T>& sv, T dt, const Criterion& crit,
                const force_view<T>& out, Sink&& sink) {
    const bool holds = detail::holds_below_capacity(crit);
    const std::size_t nb = size();
    scratch_.resize(columns_per_block * block);
    // Bonds are sorted by i: sphere i's share is summed in registers and written once per i.
    scatter_state acc;
    for (std::size_t s0 = 0; s0 < nb; s0 += block) {
      const std::size_t n = std::min(block, nb - s0);
      gather(sv, s0, n);
      kernel(p, dt, holds, s0, n);
      scatter(p, sv, dt, crit, out, sink, s0, n, acc);
    }
    add_share(out, acc.cur, acc.f, acc.t);
  }

 private:
  static constexpr std::size_t block = 64;  // bonds per block
  // Block columns (each `block` long) in scratch_: gathered inputs, then the kernel's outputs.
  enum column : std::size_t {
    c_dux, c_duy, c_duz,  // u_j - u_i
    c_dvx, c_dvy, c_dvz,  // v_j - v_i
    c_cx, c_cy, c_cz,     // r1 w_i + r2 w_j
    c_sx, c_sy, c_sz,     // w_i + w_j
    c_qw, c_qx, c_qy, c_qz,  // q_i conj(q_j), unnormalised (moments only)
    c_ox, c_oy, c_oz,     // force on sphere i
    c_t1x, c_t1y, c_t1z,  // torque on sphere i
    c_t2x, c_t2y, c_t2z,  // torque on sphere j
    c_px, c_py, c_pz,     // the normal before this step
    c_fx, c_fy, c_fz,     // the shear force before this step
    c_flag,               // 1: the scalar step redoes the bond
    columns_per_block
  };
  T* col(column c) noexcept { return scratch_.data() + std::size_t{c} * block; }

  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  // The scatter's running sum of sphere `cur`'s share, carried from one block to the next.
  struct scatter_state {
    std::uint32_t cur = none;
    T f[3] = {T(0), T(0), T(0)}, t[3] = {T(0), T(0), T(0)};
  };
  // Adds a running sum to sphere s (none: nothing to add).
  static void add_share(const force_view<T>& out, std::uint32_t s, const T (&f)[3], const T (&t)[3]) noexcept {
    if (s == none) return;
    const std::size_t i = 3 * std::size_t{s};
    out.f[i] += f[0], out.f[i + 1] += f[1], out.f[i + 2] += f[2];
    if (out.t) out.t[i] += t[0], out.t[i + 1] += t[1], out.t[i + 2] += t[2];
  }

  void store(std::size_t b, const bond_type& c, const state_type& s) {
    kn_[b] = c.kn, ks_[b] = c.ks, an_[b] = c.normal_adhesion, as_[b] = c.shear_adhesion;
    if constexpr (Moments) kr_[b] = c.kr, ktw_[b] = c.ktw;
    nx_[b] = s.normal.x(), ny_[b] = s.normal.y(), nz_[b] = s.normal.z();
    fx_[b] = s.shear_force.x(), fy_[b] = s.shear_force.y(), fz_[b] = s.shear_force.z();
    unp_[b] = s.unp;
    broken_[b] = s.cohesion_broken ? T(1) : T(0);
  }

  std::vector<std::vector<T>*> columns() {
    return {&d0x_, &d0y_, &d0z_, &r1_, &r2_, &kn_, &ks_, &an_, &as_, &unp_, &broken_,
            &nx_, &ny_, &nz_, &fx_, &fy_, &fz_, &kr_, &ktw_};
  }

  // The spheres' state of bonds s0 .. s0+n-1, into the block columns.
  void gather(const sphere_view<T>& sv, std::size_t s0, std::size_t n) {
    std::size_t k0 = 0;  // bonds before k0 are gathered by the vector path
#if defined(__AVX2__) && defined(__FMA__)
    if constexpr (std::is_same_v<T, double>)
      if (sv.w) k0 = gather4(sv, s0, n);
#endif
    const std::uint32_t* __restrict bi = i_.data() + s0;
    const std::uint32_t* __restrict bj = j_.data() + s0;
    const T* __restrict u = sv.u;
    const T* __restrict v = sv.v;
    const T* __restrict r1 = r1_.data() + s0;
    const T* __restrict r2 = r2_.data() + s0;
    T* __restrict dux = col(c_dux);
    T* __restrict duy = col(c_duy);
    T* __restrict duz = col(c_duz);
    T* __restrict dvx = col(c_dvx);
    T* __restrict dvy = col(c_dvy);
    T* __restrict dvz = col(c_dvz);
    T* __restrict cx = col(c_cx);
    T* __restrict cy = col(c_cy);
    T* __restrict cz = col(c_cz);
    T* __restrict wx = col(c_sx);
    T* __restrict wy = col(c_sy);
    T* __restrict wz = col(c_sz);
    if (!sv.w) {  // no rotations: zero spins
#pragma GCC ivdep
      for (std::size_t k = k0; k < n; ++k) {
        const std::size_t i = 3 * std::size_t{bi[k]}, j = 3 * std::size_t{bj[k]};
        dux[k] = u[j] - u[i], duy[k] = u[j + 1] - u[i + 1], duz[k] = u[j + 2] - u[i + 2];
        dvx[k] = v[j] - v[i], dvy[k] = v[j + 1] - v[i + 1], dvz[k] = v[j + 2] - v[i + 2];
        cx[k] = cy[k] = cz[k] = wx[k] = wy[k] = wz[k] = T(0);
      }
    } else {
      const T* __restrict w = sv.w;
#pragma GCC ivdep
      for (std::size_t k = k0; k < n; ++k) {
        const std::size_t i = 3 * std::size_t{bi[k]}, j = 3 * std::size_t{bj[k]};
        dux[k] = u[j] - u[i], duy[k] = u[j + 1] - u[i + 1], duz[k] = u[j + 2] - u[i + 2];
        dvx[k] = v[j] - v[i], dvy[k] = v[j + 1] - v[i + 1], dvz[k] = v[j + 2] - v[i + 2];
        const T w1x = w[i], w1y = w[i + 1], w1z = w[i + 2];
        const T w2x = w[j], w2y = w[j + 1], w2z = w[j + 2];
        cx[k] = r1[k] * w1x + r2[k] * w2x, cy[k] = r1[k] * w1y + r2[k] * w2y, cz[k] = r1[k] * w1z + r2[k] * w2z;
        wx[k] = w1x + w2x, wy[k] = w1y + w2y, wz[k] = w1z + w2z;
      }
    }
    if constexpr (Moments) {
      // delta = q1 conj(q2) (Eigen stores x, y, z, w), normalised in the kernel
      const T* __restrict q = sv.q[0].coeffs().data();
      T* __restrict ow = col(c_qw);
      T* __restrict ox = col(c_qx);
      T* __restrict oy = col(c_qy);
      T* __restrict oz = col(c_qz);
#pragma GCC ivdep
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t qi = 4 * std::size_t{bi[k]}, qj = 4 * std::size_t{bj[k]};
        const T x1 = q[qi], y1 = q[qi + 1], z1 = q[qi + 2], w1 = q[qi + 3];
        const T x2 = -q[qj], y2 = -q[qj + 1], z2 = -q[qj + 2], w2 = q[qj + 3];  // conjugate
        ow[k] = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2;
        ox[k] = w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2;
        oy[k] = w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2;
        oz[k] = w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2;
      }
    }
  }

#if defined(__AVX2__) && defined(__FMA__)
  // The gather of u, v and w for four bonds at a time (double, rotations): each sphere's three
  // components come in one masked load (no fault past the last sphere), and a 4 x 4 transpose
  // turns four bonds' differences into the block's columns. A compiler's gathers need one
  // instruction per component and cost as much as the kernel (docs/performance.md).
  // Returns the number of bonds gathered (a multiple of four); the scalar loop does the rest.
  std::size_t gather4(const sphere_view<T>& sv, std::size_t s0, std::size_t n)
    requires std::is_same_v<T, double>
  {
    const std::uint32_t* bi = i_.data() + s0;
    const std::uint32_t* bj = j_.data() + s0;
    const double* r1 = r1_.data() + s0;
    const double* r2 = r2_.data() + s0;
    const __m256i xyz = _mm256_set_epi64x(0, -1, -1, -1);
    auto row = [&](const double* a, std::uint32_t s) { return _mm256_maskload_pd(a + 3 * std::size_t{s}, xyz); };
    // rows a, b, c, d (x, y, z, -) into columns x, y, z at k
    auto put = [](__m256d a, __m256d b, __m256d c, __m256d d, double* x, double* y, double* z) {
      const __m256d t0 = _mm256_unpacklo_pd(a, b);  // a.x b.x a.z b.z
      const __m256d t1 = _mm256_unpackhi_pd(a, b);  // a.y b.y - -
      const __m256d t2 = _mm256_unpacklo_pd(c, d);
      const __m256d t3 = _mm256_unpackhi_pd(c, d);
      _mm256_storeu_pd(x, _mm256_permute2f128_pd(t0, t2, 0x20));
      _mm256_storeu_pd(y, _mm256_permute2f128_pd(t1, t3, 0x20));
      _mm256_storeu_pd(z, _mm256_permute2f128_pd(t0, t2, 0x31));
    };
    const std::size_t n4 = n & ~std::size_t{3};
    for (std::size_t k = 0; k < n4; k += 4) {
      __m256d du[4], dv[4], c[4], ws[4];
      for (std::size_t q = 0; q < 4; ++q) {
        const std::uint32_t i = bi[k + q], j = bj[k + q];
        du[q] = _mm256_sub_pd(row(sv.u, j), row(sv.u, i));
        dv[q] = _mm256_sub_pd(row(sv.v, j), row(sv.v, i));
        const __m256d w1 = row(sv.w, i), w2 = row(sv.w, j);
        // r1 w1 + r2 w2, contracted as GCC contracts the scalar expression
        c[q] = _mm256_fmadd_pd(_mm256_set1_pd(r2[k + q]), w2, _mm256_mul_pd(_mm256_set1_pd(r1[k + q]), w1));
        ws[q] = _mm256_add_pd(w1, w2);
      }
      put(du[0], du[1], du[2], du[3], col(c_dux) + k, col(c_duy) + k, col(c_duz) + k);
      put(dv[0], dv[1], dv[2], dv[3], col(c_dvx) + k, col(c_dvy) + k, col(c_dvz) + k);
      put(c[0], c[1], c[2], c[3], col(c_cx) + k, col(c_cy) + k, col(c_cz) + k);
      put(ws[0], ws[1], ws[2], ws[3], col(c_sx) + k, col(c_sy) + k, col(c_sz) + k);
    }
    return n4;
  }
#endif

  // One branch-free pass over the block, unit stride only. Bonds whose step is not "elastic" are
  // flagged and left untouched for the scalar step. Vectorised by GCC at -O3 with
  // -fno-math-errno (sqrt must not set errno).
  void kernel(const typename law::params_type& p, T dt, bool holds, std::size_t s0, std::size_t n) {
    const T* __restrict dux = col(c_dux);
    const T* __restrict duy = col(c_duy);
    const T* __restrict duz = col(c_duz);
    const T* __restrict dvx = col(c_dvx);
    const T* __restrict dvy = col(c_dvy);
    const T* __restrict dvz = col(c_dvz);
    const T* __restrict ccx = col(c_cx);
    const T* __restrict ccy = col(c_cy);
    const T* __restrict ccz = col(c_cz);
    const T* __restrict wsx = col(c_sx);
    const T* __restrict wsy = col(c_sy);
    const T* __restrict wsz = col(c_sz);
    const T* __restrict d0x = d0x_.data() + s0;
    const T* __restrict d0y = d0y_.data() + s0;
    const T* __restrict d0z = d0z_.data() + s0;
    const T* __restrict r1 = r1_.data() + s0;
    const T* __restrict r2 = r2_.data() + s0;
    const T* __restrict kn = kn_.data() + s0;
    const T* __restrict ks = ks_.data() + s0;
    const T* __restrict an = an_.data() + s0;
    const T* __restrict as = as_.data() + s0;
    const T* __restrict unp = unp_.data() + s0;
    const T* __restrict broken = broken_.data() + s0;
    T* __restrict nx = nx_.data() + s0;
    T* __restrict ny = ny_.data() + s0;
    T* __restrict nz = nz_.data() + s0;
    T* __restrict fx = fx_.data() + s0;
    T* __restrict fy = fy_.data() + s0;
    T* __restrict fz = fz_.data() + s0;
    T* __restrict ox = col(c_ox);
    T* __restrict oy = col(c_oy);
    T* __restrict oz = col(c_oz);
    T* __restrict t1x = col(c_t1x);
    T* __restrict t1y = col(c_t1y);
    T* __restrict t1z = col(c_t1z);
    T* __restrict t2x = col(c_t2x);
    T* __restrict t2y = col(c_t2y);
    T* __restrict t2z = col(c_t2z);
    T* __restrict flag = col(c_flag);
    T* __restrict opx = col(c_px);
    T* __restrict opy = col(c_py);
    T* __restrict opz = col(c_pz);
    T* __restrict ofx = col(c_fx);
    T* __restrict ofy = col(c_fy);
    T* __restrict ofz = col(c_fz);
    const T* __restrict qw = col(c_qw);
    const T* __restrict qx = col(c_qx);
    const T* __restrict qy = col(c_qy);
    const T* __restrict qz = col(c_qz);
    const T* __restrict kr = kr_.data() + s0;
    const T* __restrict ktw = ktw_.data() + s0;
    const T tanphi = p.tan_friction;
    const bool no_cdf = !p.cohesion_disables_friction;
    const T half_dt = T(0.5) * dt;
#pragma GCC ivdep
    for (std::size_t b = 0; b < n; ++b) {
      const T dx = d0x[b] + dux[b], dy = d0y[b] + duy[b], dz = d0z[b] + duz[b];
      const T dist = std::sqrt(dx * dx + dy * dy + dz * dz);
      const T inv = T(1) / dist;
      const T mx = dx * inv, my = dy * inv, mz = dz * inv;
      const T ov = r1[b] + r2[b] - dist;
      const T px = nx[b], py = ny[b], pz = nz[b];
      // ScGeom::precompute: orthonormal_axis = n_old x n, twist_axis = dt/2 (n_old.(w1+w2)) n_old
      const T oax = py * mz - pz * my, oay = pz * mx - px * mz, oaz = px * my - py * mx;
      const T ang = half_dt * (px * wsx[b] + py * wsy[b] + pz * wsz[b]);
      const T tax = ang * px, tay = ang * py, taz = ang * pz;
      // getIncidentVel (avoidGranularRatcheting): alpha (v2 - v1) - (R1 w1 + R2 w2) x n
      const T alpha = (r1[b] + r2[b]) * inv;
      const T cx = ccx[b], cy = ccy[b], cz = ccz[b];
      const T rx = alpha * dvx[b] - (cy * mz - cz * my);
      const T ry = alpha * dvy[b] - (cz * mx - cx * mz);
      const T rz = alpha * dvz[b] - (cx * my - cy * mx);
      const T rn = rx * mx + ry * my + rz * mz;
      const T ix = dt * (rx - rn * mx), iy = dt * (ry - rn * my), iz = dt * (rz - rn * mz);
      // ScGeom::rotate, then the incremental spring
      T sx = fx[b], sy = fy[b], sz = fz[b];
      {
        const T qx_ = sy * oaz - sz * oay, qy_ = sz * oax - sx * oaz, qz_ = sx * oay - sy * oax;
        sx -= qx_, sy -= qy_, sz -= qz_;
      }
      {
        const T qx_ = sy * taz - sz * tay, qy_ = sz * tax - sx * taz, qz_ = sx * tay - sy * tax;
        sx -= qx_, sy -= qy_, sz -= qz_;
      }
      sx -= ks[b] * ix, sy -= ks[b] * iy, sz -= ks[b] * iz;
      const T fn = kn[b] * (ov - unp[b]);
      const T fs2 = sx * sx + sy * sy + sz * sz;
      // Bitwise, not short-circuit, logic below: branches would stop the vectoriser.
      // The select is on the factor, not on fn tan(phi): a multiplication under a condition may
      // trap (-ftrapping-math), which keeps targets without masked arithmetic (SSE2) from
      // if-converting, and so from vectorising, the loop. fn is finite, so fn 0 = 0 (or -0, which
      // as + friction below turns into the same sum).
      const T friction = fn * ((no_cdf | (as[b] == T(0))) ? tanphi : T(0));
      // over = |fs| > max(0, as + friction), without a square under a condition (as above)
      const T cap = as[b] + friction;
      const T cap2 = cap * cap;
      const bool positive = cap > T(0);
      const bool over = (positive & (fs2 > cap2)) | (!positive & (fs2 > T(0)));
      const bool is_broken = broken[b] != T(0);
      // Flag what the scalar step must do: any bond beyond its shear capacity (an intact one may
      // break, a broken contact slides on Coulomb's limit), an intact bond beyond its tension
      // capacity, any intact bond when the criterion can break below capacity, a broken contact
      // that opens.
      const bool intact = !is_broken;
      const bool shortcut_off = !holds;
      bool f = over | (is_broken & (-fn > T(0))) | (intact & (shortcut_off | (-fn > an[b])));
      T mbx = T(0), mby = T(0), mbz = T(0);  // bending + twisting moment (YADE: T1 -= Mt + Mb)
      if constexpr (Moments) {
        // ScGeom6D total form: delta = normalise(q1 conj(q2)); rotation vector theta a of Eigen's
        // AngleAxis = (2 atan2(|v|, |w|) / |v|) sign(w) v. For t = |v|/|w| <= 1e-2 the series
        // atan(t)/t = 1 - t^2/3 + t^4/5 - t^6/7 + t^8/9 is exact to ~t^10/11 < 1e-20; larger
        // relative rotations go to the scalar step (flagged).
        T dw = qw[b], dxq = qx[b], dyq = qy[b], dzq = qz[b];
        const T qn = T(1) / std::sqrt(dw * dw + dxq * dxq + dyq * dyq + dzq * dzq);
        dw *= qn, dxq *= qn, dyq *= qn, dzq *= qn;
        const T vn2 = dxq * dxq + dyq * dyq + dzq * dzq;
        const T aw = std::abs(dw);
        const T t2 = vn2 / (aw * aw);
        const T series = T(1) - t2 * (T(1) / T(3) - t2 * (T(1) / T(5) - t2 * (T(1) / T(7) - t2 * (T(1) / T(9)))));
        // sign(w) as copysign (dw = -0 would differ, but then aw = 0 and the bond is flagged):
        // written as a select, GCC moved the products below under the condition (see friction)
        const T factor = std::copysign(T(2) / aw, dw) * series;
        const T ax = factor * dxq, ay = factor * dyq, az = factor * dzq;  // theta a
        const T twist = ax * mx + ay * my + az * mz;
        const T bx = ax - twist * mx, by = ay - twist * my, bz = az - twist * mz;
        const T live = intact ? T(1) : T(0);  // moments only while bonded (a factor, as above)
        mbx = live * (ktw[b] * twist * mx + kr[b] * bx);
        mby = live * (ktw[b] * twist * my + kr[b] * by);
        mbz = live * (ktw[b] * twist * mz + kr[b] * bz);
        f = f | (intact & (t2 > T(1e-4)));
      }
      flag[b] = f;
      // Every bond's history is overwritten; the old one is kept in the block for the scalar step
      // of a flagged bond. (Stores written as f ? old : new become conditional stores, which
      // targets without masked stores, SSE2, cannot vectorise.)
      flag[b] = f ? T(1) : T(0);
      opx[b] = px, opy[b] = py, opz[b] = pz;
      ofx[b] = fx[b], ofy[b] = fy[b], ofz[b] = fz[b];
      nx[b] = mx, ny[b] = my, nz[b] = mz;
      fx[b] = sx, fy[b] = sy, fz[b] = sz;
      ox[b] = -fn * mx - sx, oy[b] = -fn * my - sy, oz[b] = -fn * mz - sz;
      // torque arms R - ov/2 times the contact force's moment, n x (-fs)
      const T tx = -(my * sz - mz * sy), ty = -(mz * sx - mx * sz), tz = -(mx * sy - my * sx);
      const T a1 = r1[b] - T(0.5) * ov, a2 = r2[b] - T(0.5) * ov;
      t1x[b] = a1 * tx - mbx, t1y[b] = a1 * ty - mby, t1z[b] = a1 * tz - mbz;
      t2x[b] = a2 * tx + mbx, t2y[b] = a2 * ty + mby, t2z[b] = a2 * tz + mbz;
    }
  }

  // Adds the block's forces to the spheres; flagged bonds take the exact scalar step.
  template <class Criterion, class Sink>
  void scatter(const typename law::params_type& p, const sphere_view<T>& sv, T dt, const Criterion& crit,
               const force_view<T>& out, Sink& sink, std::size_t s0, std::size_t n, scatter_state& acc) {
    // The running sums live in registers within the block (through memory, each addition waited
    // for the previous one's store).
    std::uint32_t cur = acc.cur;
    T fi[3] = {acc.f[0], acc.f[1], acc.f[2]}, ti[3] = {acc.t[0], acc.t[1], acc.t[2]};
    std::size_t k = 0;
    while (k < n) {
      std::size_t stop = n;  // the scalar loop's end: the block's, or one group of four
#if defined(__AVX512VL__)
      if constexpr (std::is_same_v<T, double>) {
        if (vector_scatter_) {
          k = scatter4(i_.data() + s0, j_.data() + s0, k, n, out.f, out.t, cur, fi, ti);
          stop = std::min(n, k + 4);  // a group with a flagged bond, or the block's tail
        }
      }
#endif
      for (; k < stop; ++k) scatter1(p, sv, dt, crit, out, sink, s0, k, cur, fi, ti);
    }
    acc.cur = cur;
    std::copy_n(fi, 3, acc.f), std::copy_n(ti, 3, acc.t);
  }

  // Scatter of bond s0 + k (the scalar path; a flagged bond takes the exact scalar step).
  template <class Criterion, class Sink>
  [[gnu::always_inline]] void scatter1(const typename law::params_type& p, const sphere_view<T>& sv, T dt,
                                       const Criterion& crit, const force_view<T>& out, Sink& sink, std::size_t s0,
                                       std::size_t k, std::uint32_t& cur, T (&fi)[3], T (&ti)[3]) {
    const std::uint32_t* __restrict bi = i_.data() + s0;
    const std::uint32_t* __restrict bj = j_.data() + s0;
    const T* __restrict flag = col(c_flag);
    const T* __restrict ox = col(c_ox);
    const T* __restrict oy = col(c_oy);
    const T* __restrict oz = col(c_oz);
    const T* __restrict t1x = col(c_t1x);
    const T* __restrict t1y = col(c_t1y);
    const T* __restrict t1z = col(c_t1z);
    const T* __restrict t2x = col(c_t2x);
    const T* __restrict t2y = col(c_t2y);
    const T* __restrict t2z = col(c_t2z);
    T* __restrict f = out.f;
    T* __restrict tq = out.t;
    if (bi[k] != cur) {
      add_share(out, cur, fi, ti);
      fi[0] = fi[1] = fi[2] = ti[0] = ti[1] = ti[2] = T(0);
      cur = bi[k];
    }
    if (flag[k] != T(0)) {  // breaking, opening, sliding or under a criterion without the shortcut
      const std::size_t b = s0 + k;
      bond_type c = constants(b);
      state_type s = state(b);
      s.normal = vec3<T>(col(c_px)[k], col(c_py)[k], col(c_pz)[k]);  // the history before the kernel
      s.shear_force = vec3<T>(col(c_fx)[k], col(c_fy)[k], col(c_fz)[k]);
      const pair_response<T> r =
          law::step(p, c, s, generic_bond_set<law>::make_kinematics(sv, i_[b], j_[b], d0(b)), dt, crit);
      store(b, c, s);
      sink(b, r);
      return;
    }
    const std::size_t j = 3 * std::size_t{bj[k]};
    fi[0] += ox[k], fi[1] += oy[k], fi[2] += oz[k];
    f[j] -= ox[k], f[j + 1] -= oy[k], f[j + 2] -= oz[k];
    if (tq) {
      ti[0] += t1x[k], ti[1] += t1y[k], ti[2] += t1z[k];
      tq[j] += t2x[k], tq[j + 1] += t2y[k], tq[j + 2] += t2z[k];
    }
  }

#if defined(__AVX512VL__)
  // The scatter of four bonds at a time from k (double; tq = nullptr without rotations), while no
  // bond of a group is flagged: the block's columns are transposed back into rows (x, y, z, 0)
  // and each sphere's three force or torque components are read, updated and written in one
  // masked access (the fourth element is neither read nor written, so no fault past the last
  // sphere). The additions are the scalar path's, in its order, so the sums are the same to the
  // bit. Returns where it stopped: a group with a flagged bond, or fewer than four bonds left.
  // (AVX2 alone keeps the scalar scatter: its masked store, vmaskmovpd, is reported slow on AMD
  // cores, e.g. Agner Fog's instruction tables; not measured here. The gain was measured on AMD
  // Zen 5 only: docs/performance.md.)
  std::size_t scatter4(const std::uint32_t* bi, const std::uint32_t* bj, std::size_t k, std::size_t n, double* f,
                       double* tq, std::uint32_t& cur, double (&fi)[3], double (&ti)[3])
    requires std::is_same_v<T, double>
  {
    const __mmask8 xyz = 0x7;
    const __m256d zero = _mm256_setzero_pd();
    // columns x, y, z at k into rows r[0..3] (x, y, z, 0) of bonds k .. k+3
    auto rows = [&](column cx, std::size_t pos, __m256d(&r)[4]) {
      const __m256d x = _mm256_loadu_pd(col(cx) + pos), y = _mm256_loadu_pd(col(column(cx + 1)) + pos);
      const __m256d z = _mm256_loadu_pd(col(column(cx + 2)) + pos);
      const __m256d t0 = _mm256_unpacklo_pd(x, y), t1 = _mm256_unpackhi_pd(x, y);  // x0 y0 x2 y2, x1 y1 x3 y3
      const __m256d t2 = _mm256_unpacklo_pd(z, zero), t3 = _mm256_unpackhi_pd(z, zero);
      r[0] = _mm256_permute2f128_pd(t0, t2, 0x20), r[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
      r[2] = _mm256_permute2f128_pd(t0, t2, 0x31), r[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
    };
    auto add = [&](double* a, __m256d v) {  // a[0..2] += v
      _mm256_mask_storeu_pd(a, xyz, _mm256_add_pd(_mm256_maskz_loadu_pd(xyz, a), v));
    };
    __m256d af = _mm256_setr_pd(fi[0], fi[1], fi[2], 0.0), at = _mm256_setr_pd(ti[0], ti[1], ti[2], 0.0);
    const double* flag = col(c_flag);
    for (; k + 4 <= n; k += 4) {
      if (_mm256_movemask_pd(_mm256_cmp_pd(_mm256_loadu_pd(flag + k), zero, _CMP_NEQ_UQ)) != 0) break;
      __m256d o[4], t1[4] = {zero, zero, zero, zero}, t2[4] = {zero, zero, zero, zero};
      rows(c_ox, k, o);
      if (tq) rows(c_t1x, k, t1), rows(c_t2x, k, t2);
      for (std::size_t q = 0; q < 4; ++q) {
        if (bi[k + q] != cur) {
          if (cur != none) {
            add(f + 3 * std::size_t{cur}, af);
            if (tq) add(tq + 3 * std::size_t{cur}, at);
          }
          af = at = zero;
          cur = bi[k + q];
        }
        const std::size_t j = 3 * std::size_t{bj[k + q]};
        af = _mm256_add_pd(af, o[q]);
        _mm256_mask_storeu_pd(f + j, xyz, _mm256_sub_pd(_mm256_maskz_loadu_pd(xyz, f + j), o[q]));
        if (tq) at = _mm256_add_pd(at, t1[q]), add(tq + j, t2[q]);
      }
    }
    alignas(32) double buf[4];
    _mm256_store_pd(buf, af), fi[0] = buf[0], fi[1] = buf[1], fi[2] = buf[2];
    _mm256_store_pd(buf, at), ti[0] = buf[0], ti[1] = buf[1], ti[2] = buf[2];
    return k;
  }
#endif

  std::vector<std::uint32_t> i_, j_, id_;
  std::vector<T> d0x_, d0y_, d0z_, r1_, r2_, kn_, ks_, an_, as_, unp_, broken_;
  std::vector<T> nx_, ny_, nz_, fx_, fy_, fz_;
  std::vector<T> kr_, ktw_;  // moments only (empty work otherwise)
  std::vector<T> scratch_;  // the block columns
  bool vector_scatter_ = true;  // see set_vector_scatter
};

namespace detail {
template <std::floating_point T, bool Moments>
struct bond_set_of<yade_cohesive<T, Moments>> {
  using type = yade_cohesive_batch_set<T, Moments>;
};
}  // namespace detail

}  // namespace crush
