// crush/solve/event_driven_load_factor.hpp: where a bond whose forces vary linearly along a path
// first fails under a failure criterion, exactly: the criterion's switching polynomials, their roots.
// Capacities as YADE's Law2_ScGeom6D_CohFrictPhys_CohesionMoment (tension a_n; shear max(0, a_s + Fn
// tan(phi))); the linear sum of LAMMPS BPM; sequentially linear analysis after Rots et al. (2008).
#pragma once

#include <crush/contact/failure.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <utility>

namespace crush::detail {

/// p(x) = c[0] + c[1] x + ... + c[deg] x^deg by Horner's rule.
template <std::floating_point T>
constexpr T polynomial_value(const std::array<T, 5>& c, int deg, T x) noexcept {
  T v = c[static_cast<std::size_t>(deg)];
  for (int k = deg - 1; k >= 0; --k) v = v * x + c[static_cast<std::size_t>(k)];
  return v;
}

/// The real roots of the polynomial c (degree <= 4) in the open interval (lo, hi), ascending;
/// returns their number. Degree <= 2 in closed form (the stable quadratic formula); degrees 3 and
/// 4 by bisection on the intervals where the polynomial is monotone, found from the roots of its
/// derivative (a root of even multiplicity, which does not change the sign, may be missed: it
/// does not switch a criterion either).
template <std::floating_point T>
int polynomial_roots(std::array<T, 5> c, int deg, T lo, T hi, T* out) {
  while (deg > 0 && c[static_cast<std::size_t>(deg)] == T(0)) --deg;
  int n = 0;
  auto keep = [&](T x) {
    if (x > lo && x < hi && std::isfinite(x)) out[n++] = x;
  };
  if (deg <= 0) return 0;
  if (deg == 1) {
    keep(-c[0] / c[1]);
    return n;
  }
  if (deg == 2) {
    const T a = c[2], b = c[1], k = c[0];
    const T disc = b * b - T(4) * a * k;
    if (disc < T(0)) return 0;
    const T q = T(-0.5) * (b + std::copysign(std::sqrt(disc), b));
    if (q != T(0)) {
      keep(q / a);
      keep(k / q);
    } else {
      keep(T(0));  // b = 0 and a k = 0 with a != 0: k = 0, a double root at 0
    }
    std::sort(out, out + n);
    return n;
  }
  // Degrees 3 and 4: split at the derivative's roots, bisect where the sign changes.
  std::array<T, 5> dc{};
  for (int k = 1; k <= deg; ++k) dc[static_cast<std::size_t>(k - 1)] = static_cast<T>(k) * c[static_cast<std::size_t>(k)];
  std::array<T, 6> pts{};
  int m = 0;
  pts[static_cast<std::size_t>(m++)] = lo;
  T crit[4];
  const int nc = polynomial_roots(dc, deg - 1, lo, hi, crit);
  for (int k = 0; k < nc; ++k) pts[static_cast<std::size_t>(m++)] = crit[k];
  pts[static_cast<std::size_t>(m++)] = hi;
  for (int k = 0; k + 1 < m; ++k) {
    T a = pts[static_cast<std::size_t>(k)], b = pts[static_cast<std::size_t>(k + 1)];
    T fa = polynomial_value(c, deg, a), fb = polynomial_value(c, deg, b);
    if (fb == T(0) && b < hi) {  // a root exactly at a critical point
      if (n == 0 || out[n - 1] < b) out[n++] = b;
      continue;
    }
    if (fa == T(0) || (fa < T(0)) == (fb < T(0))) continue;
    for (int it = 0; it < 400; ++it) {
      const T mid = a + T(0.5) * (b - a);
      if (!(mid > a && mid < b)) break;
      const T fm = polynomial_value(c, deg, mid);
      if (fm == T(0)) {
        a = b = mid;
        break;
      }
      if ((fm < T(0)) == (fa < T(0))) {
        a = mid;
        fa = fm;
      } else {
        b = mid;
      }
    }
    keep(T(0.5) * (a + b));
  }
  std::sort(out, out + n);
  return n;
}

/// The demands of one bond along a path x in [0, 1] on which its forces vary linearly:
/// tension t(x) = t0 + x t1 (N, -Fn), squared shear force s(x)^2 = s0 + 2 x s1 + x^2 s2 (N^2),
/// tension capacity a_n, shear adhesion a_s (N), and tan(phi) of YADE's shear capacity.
template <std::floating_point T>
struct demand_path {
  T t0 = 0, t1 = 0;
  T s0 = 0, s1 = 0, s2 = 0;
  T a_n = 0, a_s = 0, tan_phi = 0;

  /// The criterion's input at x (YADE: maxFs = max(0, a_s + Fn tan(phi)), Fn = -t).
  bond_demand<T> at(T x) const noexcept {
    const T t = t0 + x * t1;
    const T s2x = std::max(T(0), s0 + x * (T(2) * s1 + x * s2));
    return {t, a_n, std::sqrt(s2x), std::max(T(0), a_s - t * tan_phi)};
  }
};

/// The first point x in [0, 1] of the path at which `crit` no longer holds the bond, and how it
/// fails there; {+inf, intact} if it holds on the whole path. Exact up to rounding: the criteria's
/// boundaries along the path are the roots of t - a_n, of c = a_s - t tan(phi), of s^2 - c^2 and,
/// for a criterion that can break a bond below both capacities (the linear sum), of t and of
/// s^2 a_n^2 - c^2 (a_n - t)^2 (degree 4). Between consecutive roots no demand crosses a boundary,
/// so the criterion is evaluated once per piece, at its middle; the failure point is the start of
/// the first piece that fails (criteria break at strict inequalities: the bond holds at the root
/// itself and fails just beyond it). A user criterion whose boundary is not among these surfaces
/// is sampled only at those midpoints.
template <std::floating_point T, class Criterion>
std::pair<T, failure_mode> first_failure(const Criterion& crit, const demand_path<T>& p) {
  T roots[16];
  int n = 0;
  auto add = [&](const std::array<T, 5>& c, int deg) { n += polynomial_roots(c, deg, T(0), T(1), roots + n); };
  // t - a_n
  add({p.t0 - p.a_n, p.t1, T(0), T(0), T(0)}, 1);
  // c(x) = a_s - tan(phi) t(x)
  const T c0 = p.a_s - p.tan_phi * p.t0, c1 = -p.tan_phi * p.t1;
  add({c0, c1, T(0), T(0), T(0)}, 1);
  // s^2 - c^2
  add({p.s0 - c0 * c0, T(2) * (p.s1 - c0 * c1), p.s2 - c1 * c1, T(0), T(0)}, 2);
  if (!holds_below_capacity(crit)) {
    add({p.t0, p.t1, T(0), T(0), T(0)}, 1);
    // s^2 a_n^2 - c^2 (a_n - t)^2: the linear sum's boundary t/a_n + s/c = 1, squared
    const T e0 = p.a_n - p.t0, e1 = -p.t1;
    const T q0 = c0 * e0, q1 = c0 * e1 + c1 * e0, q2 = c1 * e1;  // c (a_n - t)
    const T an2 = p.a_n * p.a_n;
    add({p.s0 * an2 - q0 * q0, T(2) * (p.s1 * an2 - q0 * q1), p.s2 * an2 - (q1 * q1 + T(2) * q0 * q2),
         -T(2) * q1 * q2, -q2 * q2},
        4);
  }
  std::sort(roots, roots + n);
  T left = T(0);
  for (int k = 0; k <= n; ++k) {
    const T right = k < n ? roots[k] : T(1);
    if (right > left) {
      const failure_mode m = crit(p.at(left + T(0.5) * (right - left)));
      if (m != failure_mode::intact) {
        // The mode at the onset, just beyond `left` (a criterion that names the mode by the
        // larger demand ratio may switch modes inside the piece).
        const T eps = std::numeric_limits<T>::epsilon();
        const T just = left + std::min(T(0.5) * (right - left), std::max(T(1e-6) * (right - left), T(16) * eps));
        const failure_mode onset = crit(p.at(just));
        return {left, onset != failure_mode::intact ? onset : m};
      }
    }
    left = std::max(left, right);
  }
  return {std::numeric_limits<T>::infinity(), failure_mode::intact};
}

}  // namespace crush::detail
