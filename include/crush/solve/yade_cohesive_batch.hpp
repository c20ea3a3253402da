// crush/solve/yade_cohesive_batch.hpp: the batched bond set of YADE's cohesive law (with or
// without moments): structure of arrays and one branch-free loop over all bonds (the same formulas as
// yade_cohesive::step, docs/yade-reference.md section 6) that compilers vectorise; a bond that
// breaks or opens this step is redone by the scalar step(), so both paths give the same physics.
#pragma once

#include <crush/contact/failure.hpp>
#include <crush/contact/yade_cohesive.hpp>
#include <crush/solve/bond_set.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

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
    spheres_ = std::max<std::size_t>(spheres_, std::size_t{std::max(i, j)} + 1);
    d0x_.push_back(d0.x()), d0y_.push_back(d0.y()), d0z_.push_back(d0.z());
    r1_.push_back(r1), r2_.push_back(r2);
    kn_.push_back(0), ks_.push_back(0), an_.push_back(0), as_.push_back(0), unp_.push_back(0), broken_.push_back(0);
    kr_.push_back(0), ktw_.push_back(0);
    nx_.push_back(0), ny_.push_back(0), nz_.push_back(0), fx_.push_back(0), fy_.push_back(0), fz_.push_back(0);
    store(size() - 1, c, s);
    resize_outputs();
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
    resize_outputs();
  }

  /// Steps every bond: the elastic and sliding ones add their forces to `out` directly; the
  /// others (breaking, opening) go through the scalar step and `sink`, as in the generic set.
  template <class Criterion, class Sink>
  void step_all(const typename law::params_type& p, const sphere_view<T>& sv, T dt, const Criterion& crit,
                const force_view<T>& out, Sink&& sink) {
    kernel(p, sv, dt, detail::holds_below_capacity(crit));
    const std::size_t nb = size();
    T* __restrict f = out.f;
    T* __restrict tq = out.t;
    // Bonds are sorted by i: sphere i's share is summed in registers and written once per i.
    std::uint32_t cur = std::numeric_limits<std::uint32_t>::max();
    T fi[3] = {T(0), T(0), T(0)}, ti[3] = {T(0), T(0), T(0)};
    auto flush = [&] {
      if (cur == std::numeric_limits<std::uint32_t>::max()) return;
      const std::size_t i = 3 * std::size_t{cur};
      f[i] += fi[0], f[i + 1] += fi[1], f[i + 2] += fi[2];
      if (tq) tq[i] += ti[0], tq[i + 1] += ti[1], tq[i + 2] += ti[2];
      fi[0] = fi[1] = fi[2] = ti[0] = ti[1] = ti[2] = T(0);
    };
    for (std::size_t b = 0; b < nb; ++b) {
      if (i_[b] != cur) {
        flush();
        cur = i_[b];
      }
      if (flag_[b]) {  // breaking, opening or under a criterion without the shortcut: exact scalar step
        bond_type c = constants(b);
        state_type s = state(b);
        const pair_response<T> r =
            law::step(p, c, s, generic_bond_set<law>::make_kinematics(sv, i_[b], j_[b], d0(b)), dt, crit);
        store(b, c, s);
        sink(b, r);
        continue;
      }
      const std::size_t j = 3 * std::size_t{j_[b]};
      fi[0] += ox_[b], fi[1] += oy_[b], fi[2] += oz_[b];
      f[j] -= ox_[b], f[j + 1] -= oy_[b], f[j + 2] -= oz_[b];
      if (tq) {
        T t1x = a1_[b] * tx_[b], t1y = a1_[b] * ty_[b], t1z = a1_[b] * tz_[b];
        T t2x = a2_[b] * tx_[b], t2y = a2_[b] * ty_[b], t2z = a2_[b] * tz_[b];
        if constexpr (Moments) {  // YADE: T1 -= Mt + Mb, T2 += Mt + Mb
          t1x -= mx_[b], t1y -= my_[b], t1z -= mz_[b];
          t2x += mx_[b], t2y += my_[b], t2z += mz_[b];
        }
        ti[0] += t1x, ti[1] += t1y, ti[2] += t1z;
        tq[j] += t2x, tq[j + 1] += t2y, tq[j + 2] += t2z;
      }
    }
    flush();
  }

 private:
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
  void resize_outputs() {
    const std::size_t n = size();
    for (auto* v : {&ox_, &oy_, &oz_, &tx_, &ty_, &tz_, &a1_, &a2_, &mx_, &my_, &mz_}) v->resize(n);
    flag_.resize(n);
  }

  // One branch-free pass over all bonds. Bonds whose step is not "elastic or sliding" are
  // flagged and left untouched for the scalar step. Vectorised by GCC at -O3 with
  // -fno-math-errno (sqrt must not set errno) on targets with gathers (AVX2, AVX-512).
  void kernel(const typename law::params_type& p, const sphere_view<T>& sv, T dt, bool holds) {
    const std::size_t nb = size();
    const std::uint32_t* __restrict bi = i_.data();
    const std::uint32_t* __restrict bj = j_.data();
    const T* __restrict u = sv.u;
    const T* __restrict v = sv.v;
    if (!sv.w) zero_spin_.assign(sv_count(sv), T(0));  // no rotations: read zeros, branch-free
    const T* __restrict w = sv.w ? sv.w : zero_spin_.data();
    const T* __restrict d0x = d0x_.data();
    const T* __restrict d0y = d0y_.data();
    const T* __restrict d0z = d0z_.data();
    const T* __restrict r1 = r1_.data();
    const T* __restrict r2 = r2_.data();
    const T* __restrict kn = kn_.data();
    const T* __restrict ks = ks_.data();
    const T* __restrict an = an_.data();
    const T* __restrict as = as_.data();
    const T* __restrict unp = unp_.data();
    const T* __restrict broken = broken_.data();
    T* __restrict nx = nx_.data();
    T* __restrict ny = ny_.data();
    T* __restrict nz = nz_.data();
    T* __restrict fx = fx_.data();
    T* __restrict fy = fy_.data();
    T* __restrict fz = fz_.data();
    T* __restrict ox = ox_.data();
    T* __restrict oy = oy_.data();
    T* __restrict oz = oz_.data();
    T* __restrict tx = tx_.data();
    T* __restrict ty = ty_.data();
    T* __restrict tz = tz_.data();
    T* __restrict a1o = a1_.data();
    T* __restrict a2o = a2_.data();
    std::uint8_t* __restrict flag = flag_.data();
    // Moments: orientations (Eigen stores x, y, z, w), spring constants and the moment output.
    const T* __restrict q = nullptr;
    if constexpr (Moments) q = sv.q[0].coeffs().data();
    const T* __restrict kr = kr_.data();
    const T* __restrict ktw = ktw_.data();
    T* __restrict mxo = mx_.data();
    T* __restrict myo = my_.data();
    T* __restrict mzo = mz_.data();
    const T tanphi = p.tan_friction;
    const bool no_cdf = !p.cohesion_disables_friction;
    const T half_dt = T(0.5) * dt;
#pragma GCC ivdep
    for (std::size_t b = 0; b < nb; ++b) {
      const std::size_t i = 3 * std::size_t{bi[b]}, j = 3 * std::size_t{bj[b]};
      const T dx = d0x[b] + (u[j] - u[i]), dy = d0y[b] + (u[j + 1] - u[i + 1]), dz = d0z[b] + (u[j + 2] - u[i + 2]);
      const T dist = std::sqrt(dx * dx + dy * dy + dz * dz);
      const T inv = T(1) / dist;
      const T mx = dx * inv, my = dy * inv, mz = dz * inv;
      const T ov = r1[b] + r2[b] - dist;
      const T px = nx[b], py = ny[b], pz = nz[b];
      // ScGeom::precompute: orthonormal_axis = n_old x n, twist_axis = dt/2 (n_old.(w1+w2)) n_old
      const T oax = py * mz - pz * my, oay = pz * mx - px * mz, oaz = px * my - py * mx;
      const T w1x = w[i], w1y = w[i + 1], w1z = w[i + 2];
      const T w2x = w[j], w2y = w[j + 1], w2z = w[j + 2];
      const T ang = half_dt * (px * (w1x + w2x) + py * (w1y + w2y) + pz * (w1z + w2z));
      const T tax = ang * px, tay = ang * py, taz = ang * pz;
      // getIncidentVel (avoidGranularRatcheting): alpha (v2 - v1) - (R1 w1 + R2 w2) x n
      const T alpha = (r1[b] + r2[b]) * inv;
      const T cx = r1[b] * w1x + r2[b] * w2x, cy = r1[b] * w1y + r2[b] * w2y, cz = r1[b] * w1z + r2[b] * w2z;
      T rx = alpha * (v[j] - v[i]) - (cy * mz - cz * my);
      T ry = alpha * (v[j + 1] - v[i + 1]) - (cz * mx - cx * mz);
      T rz = alpha * (v[j + 2] - v[i + 2]) - (cx * my - cy * mx);
      const T rn = rx * mx + ry * my + rz * mz;
      const T ix = dt * (rx - rn * mx), iy = dt * (ry - rn * my), iz = dt * (rz - rn * mz);
      // ScGeom::rotate, then the incremental spring
      T sx = fx[b], sy = fy[b], sz = fz[b];
      {
        const T qx = sy * oaz - sz * oay, qy = sz * oax - sx * oaz, qz = sx * oay - sy * oax;
        sx -= qx, sy -= qy, sz -= qz;
      }
      {
        const T qx = sy * taz - sz * tay, qy = sz * tax - sx * taz, qz = sx * tay - sy * tax;
        sx -= qx, sy -= qy, sz -= qz;
      }
      sx -= ks[b] * ix, sy -= ks[b] * iy, sz -= ks[b] * iz;
      const T fn = kn[b] * (ov - unp[b]);
      const T fs2 = sx * sx + sy * sy + sz * sz;
      // Bitwise, not short-circuit, logic below: branches would stop the vectoriser.
      const T friction = (no_cdf | (as[b] == T(0))) ? fn * tanphi : T(0);
      const T max_fs = std::max(T(0), as[b] + friction);
      const bool is_broken = broken[b] != T(0);
      const bool over = fs2 > max_fs * max_fs;
      // Flag what the scalar step must do: an intact bond beyond a capacity (it may break), any
      // intact bond when the criterion can break below capacity, a broken contact that opens.
      const bool intact = !is_broken;
      const bool shortcut_off = !holds;
      bool f = (is_broken & (-fn > T(0))) | (intact & (shortcut_off | (-fn > an[b]) | over));
      if constexpr (Moments) {
        // ScGeom6D total form: delta = normalise(q1 conj(q2)); rotation vector theta a of Eigen's
        // AngleAxis = (2 atan2(|v|, |w|) / |v|) sign(w) v. For t = |v|/|w| <= 1e-2 the series
        // atan(t)/t = 1 - t^2/3 + t^4/5 - t^6/7 + t^8/9 is exact to ~t^10/11 < 1e-20; larger
        // relative rotations go to the scalar step (flagged).
        const std::size_t qi = 4 * std::size_t{bi[b]}, qj = 4 * std::size_t{bj[b]};
        const T x1 = q[qi], y1 = q[qi + 1], z1 = q[qi + 2], w1 = q[qi + 3];
        const T x2 = -q[qj], y2 = -q[qj + 1], z2 = -q[qj + 2], w2 = q[qj + 3];  // conjugate
        T dw = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2;
        T dxq = w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2;
        T dyq = w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2;
        T dzq = w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2;
        const T qn = T(1) / std::sqrt(dw * dw + dxq * dxq + dyq * dyq + dzq * dzq);
        dw *= qn, dxq *= qn, dyq *= qn, dzq *= qn;
        const T vn2 = dxq * dxq + dyq * dyq + dzq * dzq;
        const T aw = std::abs(dw);
        const T t2 = vn2 / (aw * aw);
        const T series = T(1) - t2 * (T(1) / T(3) - t2 * (T(1) / T(5) - t2 * (T(1) / T(7) - t2 * (T(1) / T(9)))));
        const T factor = (T(2) / aw) * series * (dw < T(0) ? T(-1) : T(1));
        const T ax = factor * dxq, ay = factor * dyq, az = factor * dzq;  // theta a
        const T twist = ax * mx + ay * my + az * mz;
        const T bx = ax - twist * mx, by = ay - twist * my, bz = az - twist * mz;
        const bool live = intact;  // moments only while bonded
        mxo[b] = live ? ktw[b] * twist * mx + kr[b] * bx : T(0);
        myo[b] = live ? ktw[b] * twist * my + kr[b] * by : T(0);
        mzo[b] = live ? ktw[b] * twist * mz + kr[b] * bz : T(0);
        f = f | (intact & (t2 > T(1e-4)));
      }
      // A broken (frictional) contact slides on Coulomb's limit.
      const T scale = (is_broken & over) ? max_fs / std::sqrt(std::max(fs2, std::numeric_limits<T>::min())) : T(1);
      sx *= scale, sy *= scale, sz *= scale;
      flag[b] = f;
      nx[b] = f ? px : mx, ny[b] = f ? py : my, nz[b] = f ? pz : mz;
      fx[b] = f ? fx[b] : sx, fy[b] = f ? fy[b] : sy, fz[b] = f ? fz[b] : sz;
      ox[b] = -fn * mx - sx, oy[b] = -fn * my - sy, oz[b] = -fn * mz - sz;
      tx[b] = -(my * sz - mz * sy), ty[b] = -(mz * sx - mx * sz), tz[b] = -(mx * sy - my * sx);
      a1o[b] = r1[b] - T(0.5) * ov, a2o[b] = r2[b] - T(0.5) * ov;
    }
  }

  std::vector<std::uint32_t> i_, j_, id_;
  std::vector<T> d0x_, d0y_, d0z_, r1_, r2_, kn_, ks_, an_, as_, unp_, broken_;
  std::vector<T> nx_, ny_, nz_, fx_, fy_, fz_;
  std::vector<T> ox_, oy_, oz_, tx_, ty_, tz_, a1_, a2_;
  std::vector<T> kr_, ktw_, mx_, my_, mz_;  // moments only (empty work otherwise)
  std::vector<std::uint8_t> flag_;
  std::vector<T> zero_spin_;
  std::size_t spheres_ = 0;  // 1 + the largest sphere index of any bond

  std::size_t sv_count(const sphere_view<T>&) const noexcept { return 3 * spheres_; }
};

namespace detail {
template <std::floating_point T, bool Moments>
struct bond_set_of<yade_cohesive<T, Moments>> {
  using type = yade_cohesive_batch_set<T, Moments>;
};
}  // namespace detail

}  // namespace crush
