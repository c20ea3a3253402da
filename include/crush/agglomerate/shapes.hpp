// crush/agglomerate/shapes.hpp: analytic grain shapes, a sphere (the paper's grain) and an ellipsoid.
// Point-to-ellipsoid distance: D. Eberly, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid" (2013).
#pragma once

#include <crush/agglomerate/concepts.hpp>
#include <crush/core/error.hpp>
#include <crush/core/vec3.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <concepts>
#include <numbers>

namespace crush {

/// A sphere of diameter d centred at the origin.
template <std::floating_point T>
class sphere_shape {
 public:
  using value_type = T;  ///< the floating-point type of the geometry

  /// Throws invalid_argument unless `diameter` (m) is finite and > 0.
  explicit sphere_shape(T diameter) : radius_(diameter / T(2)) {
    require_positive("sphere diameter", diameter, "m");
  }

  /// Signed distance R - |p| (m, > 0 inside) and outward normal p/|p| (+z at the centre).
  boundary_query<T> query(const vec3<T>& p) const {
    const T n = p.norm();
    // At the centre every direction is nearest; any unit vector is a valid normal.
    const vec3<T> dir = n > T(0) ? vec3<T>(p / n) : vec3<T>(T(0), T(0), T(1));
    return {radius_ - n, dir};
  }
  /// True if p is inside or on the sphere.
  bool contains(const vec3<T>& p) const { return p.squaredNorm() <= radius_ * radius_; }
  /// m^3, 4/3 pi R^3.
  T volume() const { return T(4) / T(3) * std::numbers::pi_v<T> * radius_ * radius_ * radius_; }
  /// m: the radius (exact).
  T inradius() const { return radius_; }
  /// m: the diameter.
  T nominal_diameter() const { return T(2) * radius_; }
  /// m: the radius.
  T radius() const { return radius_; }
  /// m: the lower corner (-R, -R, -R) of the bounding box.
  vec3<T> lower_corner() const { return vec3<T>::Constant(-radius_); }
  /// m: the upper corner (R, R, R) of the bounding box.
  vec3<T> upper_corner() const { return vec3<T>::Constant(radius_); }

 private:
  T radius_;  // m
};

/// An ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 <= 1 centred at the origin, axes along x, y, z.
/// Its nominal diameter is the volume-equivalent diameter 2 (abc)^(1/3) (ISO 9276-6), so that an
/// ellipsoid and a sphere of the same nominal diameter hold the same volume of material.
template <std::floating_point T>
class ellipsoid_shape {
 public:
  using value_type = T;  ///< the floating-point type of the geometry

  /// The ellipsoid of semi-axes a, b, c (m) along x, y, z; throws invalid_argument unless all are
  /// finite and > 0.
  ellipsoid_shape(T a, T b, T c) : axes_{a, b, c} {
    require_positive("ellipsoid semi-axis a", a, "m");
    require_positive("ellipsoid semi-axis b", b, "m");
    require_positive("ellipsoid semi-axis c", c, "m");
    // Eberly's algorithm wants e0 >= e1 >= e2: keep the permutation that sorts the axes.
    order_ = {0, 1, 2};
    std::sort(order_.begin(), order_.end(), [this](int i, int j) { return axes_[i] > axes_[j]; });
    for (int k = 0; k < 3; ++k) e_[k] = axes_[order_[k]];
  }

  /// The ellipsoid with axis ratios a : b : c and volume-equivalent diameter d.
  static ellipsoid_shape from_ratios(T diameter, T a, T b, T c) {
    require_positive("ellipsoid diameter", diameter, "m");
    require_positive("ellipsoid axis ratio a", a);
    require_positive("ellipsoid axis ratio b", b);
    require_positive("ellipsoid axis ratio c", c);
    const T s = diameter / T(2) / std::cbrt(a * b * c);
    return ellipsoid_shape(s * a, s * b, s * c);
  }

  /// Exact signed distance to the surface (m, > 0 inside; Eberly 2013) and the outward normal at
  /// the nearest surface point.
  boundary_query<T> query(const vec3<T>& p) const {
    // Work in the first octant of the sorted frame, then restore signs and axis order.
    std::array<T, 3> y{};
    for (int k = 0; k < 3; ++k) y[k] = std::abs(p[order_[k]]);
    std::array<T, 3> x{};
    const T dist = distance_sorted(y, x);
    const bool inside = contains(p);
    vec3<T> closest;
    for (int k = 0; k < 3; ++k) closest[order_[k]] = std::copysign(x[k], p[order_[k]]);
    // Outward normal: the gradient of sum x_i^2 / a_i^2 at the nearest boundary point.
    vec3<T> g;
    for (int k = 0; k < 3; ++k) g[k] = closest[k] / (axes_[k] * axes_[k]);
    const T gn = g.norm();
    const vec3<T> n = gn > T(0) ? vec3<T>(g / gn) : vec3<T>(T(0), T(0), T(1));
    return {inside ? dist : -dist, n};
  }

  /// True if p is inside or on the ellipsoid.
  bool contains(const vec3<T>& p) const {
    T s = T(0);
    for (int k = 0; k < 3; ++k) s += (p[k] / axes_[k]) * (p[k] / axes_[k]);
    return s <= T(1);
  }
  /// m^3, 4/3 pi a b c.
  T volume() const { return T(4) / T(3) * std::numbers::pi_v<T> * axes_[0] * axes_[1] * axes_[2]; }
  T inradius() const { return e_[2]; }  ///< m: the smallest semi-axis (exact)
  /// m: the volume-equivalent diameter 2 (abc)^(1/3).
  T nominal_diameter() const { return T(2) * std::cbrt(axes_[0] * axes_[1] * axes_[2]); }
  /// m: the semi-axes a, b, c along x, y, z.
  const std::array<T, 3>& semi_axes() const { return axes_; }
  /// m: the lower corner (-a, -b, -c) of the bounding box.
  vec3<T> lower_corner() const { return -upper_corner(); }
  /// m: the upper corner (a, b, c) of the bounding box.
  vec3<T> upper_corner() const { return vec3<T>(axes_[0], axes_[1], axes_[2]); }

 private:
  static T robust_length(T a, T b, T c = T(0)) {
    const T m = std::max({std::abs(a), std::abs(b), std::abs(c)});
    if (m == T(0)) return T(0);
    const T x = a / m, y = b / m, z = c / m;
    return m * std::sqrt(x * x + y * y + z * z);
  }

  // The root of the convex, decreasing G(s) = sum_i (n_i / (s + r_i))^2 - 1 on [s0, s1] (Eberly
  // 2013). Newton from the left end, where G >= 0, never overshoots a convex decreasing function,
  // so it converges monotonically, in a few steps instead of Eberly's ~digits bisection steps; a
  // bisection finishes the job if Newton stalls.
  template <int K>
  static T newton_root(const std::array<T, K>& n, const std::array<T, K>& r, T s0, T s1) {
    auto g = [&](T s, T& dg) {
      T v = T(-1);
      dg = T(0);
      for (std::size_t k = 0; k < K; ++k) {
        const T q = n[k] / (s + r[k]);
        v += q * q;
        dg -= T(2) * q * q / (s + r[k]);
      }
      return v;
    };
    T s = s0;
    for (int it = 0; it < 100; ++it) {
      T dg;
      const T v = g(s, dg);
      if (!(v > T(0)) || dg == T(0)) return s;
      const T next = std::min(s1, s - v / dg);
      if (!(next > s)) return s;
      if (next - s <= T(4) * std::numeric_limits<T>::epsilon() * std::max(T(1), std::abs(s))) return next;
      s = next;
    }
    for (int i = 0; i < 4 * std::numeric_limits<T>::digits; ++i) {  // safeguard: bisection
      const T m = (s0 + s1) / T(2);
      if (m == s0 || m == s1) break;
      T dg;
      const T v = g(m, dg);
      if (v > T(0)) s0 = m;
      else if (v < T(0)) s1 = m;
      else return m;
    }
    return (s0 + s1) / T(2);
  }

  // Eberly (2013), GetRoot for the ellipse: the root of G(s) = (r0 z0/(s+r0))^2 + (z1/(s+1))^2 - 1.
  static T root2(T r0, T z0, T z1, T g) {
    const T n0 = r0 * z0;
    const T s0 = z1 - T(1);
    const T s1 = g < T(0) ? T(0) : robust_length(n0, z1) - T(1);
    return newton_root<2>({n0, z1}, {r0, T(1)}, s0, s1);
  }

  // Eberly (2013), GetRoot for the ellipsoid.
  static T root3(T r0, T r1, T z0, T z1, T z2, T g) {
    const T n0 = r0 * z0, n1 = r1 * z1;
    const T s0 = z2 - T(1);
    const T s1 = g < T(0) ? T(0) : robust_length(n0, n1, z2) - T(1);
    return newton_root<3>({n0, n1, z2}, {r0, r1, T(1)}, s0, s1);
  }

  // Distance from (y0, y1) >= 0 to the ellipse with semi-axes e0 >= e1; writes the nearest point.
  static T distance_ellipse(T e0, T e1, T y0, T y1, T& x0, T& x1) {
    if (y1 > T(0)) {
      if (y0 > T(0)) {
        const T z0 = y0 / e0, z1 = y1 / e1, g = z0 * z0 + z1 * z1 - T(1);
        if (g != T(0)) {
          const T r0 = (e0 / e1) * (e0 / e1);
          const T sbar = root2(r0, z0, z1, g);
          x0 = r0 * y0 / (sbar + r0);
          x1 = y1 / (sbar + T(1));
        } else {
          x0 = y0;
          x1 = y1;
        }
        return std::hypot(x0 - y0, x1 - y1);
      }
      x0 = T(0);
      x1 = e1;
      return std::abs(y1 - e1);
    }
    const T numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
    if (numer0 < denom0) {
      const T xde0 = numer0 / denom0;
      x0 = e0 * xde0;
      x1 = e1 * std::sqrt(std::max(T(0), T(1) - xde0 * xde0));
      return std::hypot(x0 - y0, x1);
    }
    x0 = e0;
    x1 = T(0);
    return std::abs(y0 - e0);
  }

  // Distance from y >= 0 (sorted frame) to the ellipsoid e_; writes the nearest point x.
  T distance_sorted(const std::array<T, 3>& y, std::array<T, 3>& x) const {
    const T e0 = e_[0], e1 = e_[1], e2 = e_[2];
    if (y[2] > T(0)) {
      if (y[1] > T(0)) {
        if (y[0] > T(0)) {
          const T z0 = y[0] / e0, z1 = y[1] / e1, z2 = y[2] / e2;
          const T g = z0 * z0 + z1 * z1 + z2 * z2 - T(1);
          if (g != T(0)) {
            const T r0 = (e0 / e2) * (e0 / e2), r1 = (e1 / e2) * (e1 / e2);
            const T sbar = root3(r0, r1, z0, z1, z2, g);
            x[0] = r0 * y[0] / (sbar + r0);
            x[1] = r1 * y[1] / (sbar + r1);
            x[2] = y[2] / (sbar + T(1));
          } else {
            x = y;
          }
        } else {
          x[0] = T(0);
          distance_ellipse(e1, e2, y[1], y[2], x[1], x[2]);
        }
      } else {
        x[1] = T(0);
        if (y[0] > T(0)) {
          distance_ellipse(e0, e2, y[0], y[2], x[0], x[2]);
        } else {
          x[0] = T(0);
          x[2] = e2;
        }
      }
    } else {
      const T denom0 = e0 * e0 - e2 * e2, denom1 = e1 * e1 - e2 * e2;
      const T numer0 = e0 * y[0], numer1 = e1 * y[1];
      bool done = false;
      if (numer0 < denom0 && numer1 < denom1) {
        const T xde0 = numer0 / denom0, xde1 = numer1 / denom1;
        const T discr = T(1) - xde0 * xde0 - xde1 * xde1;
        if (discr > T(0)) {
          x[0] = e0 * xde0;
          x[1] = e1 * xde1;
          x[2] = e2 * std::sqrt(discr);
          done = true;
        }
      }
      if (!done) {
        x[2] = T(0);
        distance_ellipse(e0, e1, y[0], y[1], x[0], x[1]);
      }
    }
    return robust_length(x[0] - y[0], x[1] - y[1], x[2] - y[2]);
  }

  std::array<T, 3> axes_;   // m: semi-axes along x, y, z
  std::array<T, 3> e_{};    // m: the same, sorted decreasing
  std::array<int, 3> order_{};
};

}  // namespace crush
