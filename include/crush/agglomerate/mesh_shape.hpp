// crush/agglomerate/mesh_shape.hpp: a grain bounded by a closed triangle mesh (from STL or OBJ).
// Inside: generalised winding number (Jacobson et al. 2013); sign: pseudonormals (Baerentzen & Aanaes 2005); point-triangle: Ericson (2005) 5.1.5.
#pragma once

#include <crush/agglomerate/concepts.hpp>
#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/core/vec3.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

namespace crush {

/// A triangle soup with shared vertices: what the STL and OBJ readers return.
template <std::floating_point T>
struct triangle_mesh {
  std::vector<vec3<T>> vertices;                      ///< m
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< vertex indices, counter-clockwise seen from outside

  /// Volume by the divergence theorem, sum v0 . (v1 x v2) / 6: negative when the triangles face
  /// inward. Summed in long double (a float mesh of extent 1e13 m has a volume above float's range;
  /// found by fuzz_stl), so the result overflows to +-inf only when T cannot hold it.
  T signed_volume() const { return static_cast<T>(signed_volume_wide()); }
  /// signed_volume() in long double, before the conversion to T.
  long double signed_volume_wide() const {
    long double v = 0;
    for (const auto& t : triangles) v += triple(t);
    return v / 6;
  }
  /// Centre of the enclosed volume (tetrahedra from the origin, each weighted by its signed volume),
  /// accumulated in long double like signed_volume().
  vec3<T> centroid() const {
    Eigen::Matrix<long double, 3, 1> c = Eigen::Matrix<long double, 3, 1>::Zero();
    long double v = 0;
    for (const auto& t : triangles) {
      const long double w = triple(t);
      c += w * (vertices[t[0]].template cast<long double>() + vertices[t[1]].template cast<long double>() +
                vertices[t[2]].template cast<long double>()) / 4;
      v += w;
    }
    return v != 0 ? vec3<T>((c / v).template cast<T>()) : vec3<T>(c.template cast<T>());
  }
  /// Moves every vertex by d (m).
  void translate(const vec3<T>& d) {
    for (auto& p : vertices) p += d;
  }
  /// Scales every vertex by s about the origin.
  void scale(T s) {
    for (auto& p : vertices) p *= s;
  }
  /// Throws invalid_argument unless the indices are in range and the vertices finite.
  void validate() const {
    if (triangles.size() < 4) throw invalid_argument(detail::cat("triangle mesh: a closed surface needs at least 4 triangles, got ", triangles.size()));
    for (std::size_t k = 0; k < vertices.size(); ++k)
      if (!vertices[k].allFinite()) throw invalid_argument(detail::cat("triangle mesh: vertex ", k, " is not finite"));
    for (std::size_t k = 0; k < triangles.size(); ++k)
      for (auto i : triangles[k])
        if (i >= vertices.size())
          throw invalid_argument(detail::cat("triangle mesh: triangle ", k, " refers to vertex ", i, " of ", vertices.size()));
  }

 private:
  // v0 . (v1 x v2) of triangle t, in long double.
  long double triple(const std::array<std::uint32_t, 3>& t) const {
    const auto a = vertices[t[0]].template cast<long double>();
    const auto b = vertices[t[1]].template cast<long double>();
    const auto c = vertices[t[2]].template cast<long double>();
    return a.dot(b.cross(c));
  }
};

/// Merges vertices that coincide exactly (STL repeats every vertex per facet), drops triangles
/// with a repeated vertex.
template <std::floating_point T>
triangle_mesh<T> weld_vertices(const triangle_mesh<T>& m) {
  // Checked first: an index out of range is read out of bounds below, and a NaN key breaks the
  // ordering of the map (both were reachable from mesh_shape's constructor).
  for (std::size_t k = 0; k < m.vertices.size(); ++k)
    if (!m.vertices[k].allFinite()) throw invalid_argument(detail::cat("triangle mesh: vertex ", k, " is not finite"));
  for (std::size_t k = 0; k < m.triangles.size(); ++k)
    for (auto i : m.triangles[k])
      if (i >= m.vertices.size())
        throw invalid_argument(detail::cat("triangle mesh: triangle ", k, " refers to vertex ", i, " of ", m.vertices.size()));
  triangle_mesh<T> out;
  std::map<std::array<T, 3>, std::uint32_t> index;
  std::vector<std::uint32_t> remap(m.vertices.size());
  for (std::size_t k = 0; k < m.vertices.size(); ++k) {
    const std::array<T, 3> key{m.vertices[k][0], m.vertices[k][1], m.vertices[k][2]};
    auto [it, inserted] = index.emplace(key, static_cast<std::uint32_t>(out.vertices.size()));
    if (inserted) out.vertices.push_back(m.vertices[k]);
    remap[k] = it->second;
  }
  for (const auto& t : m.triangles) {
    const std::array<std::uint32_t, 3> u{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (u[0] != u[1] && u[1] != u[2] && u[0] != u[2]) out.triangles.push_back(u);
  }
  return out;
}

/// A shape bounded by a triangle mesh. The mesh is oriented outward on construction (flipped if
/// its signed volume is negative). On a closed, edge-manifold mesh the sign of the distance comes
/// from pseudonormals, O(log n) per query with a bounding-volume hierarchy; otherwise from the
/// generalised winding number, which stays meaningful for meshes with holes or overlaps.
template <std::floating_point T>
class mesh_shape {
 public:
  using value_type = T;  ///< the floating-point type of the geometry
  using V = vec3<T>;     ///< a point or vector, m

  /// The shape of `mesh` (welded, then oriented outward); throws invalid_argument for a mesh with
  /// out-of-range indices, non-finite vertices, fewer than 4 triangles or no enclosed volume.
  /// `nominal_diameter` 0: the volume-equivalent diameter (6 V / pi)^(1/3).
  explicit mesh_shape(triangle_mesh<T> mesh, T nominal_diameter = T(0)) : m_(weld_vertices(mesh)) {
    m_.validate();
    if (m_.signed_volume() < T(0))
      for (auto& t : m_.triangles) std::swap(t[1], t[2]);
    volume_ = m_.signed_volume();
    if (!(volume_ > T(0))) throw invalid_argument("triangle mesh: the enclosed volume is zero");
    if (!std::isfinite(volume_))
      throw invalid_argument(detail::cat("triangle mesh: the enclosed volume ",
                                         static_cast<double>(m_.signed_volume_wide()),
                                         " m^3 overflows the scalar type (an open mesh, or one to "
                                         "rescale: with_volume_diameter)"));
    diameter_ = nominal_diameter > T(0) ? nominal_diameter : std::cbrt(T(6) * volume_ / std::numbers::pi_v<T>);
    lo_ = m_.vertices[0];
    hi_ = m_.vertices[0];
    for (const auto& p : m_.vertices) {
      lo_ = lo_.cwiseMin(p);
      hi_ = hi_.cwiseMax(p);
    }
    build_topology();
    std::vector<std::uint32_t> order(m_.triangles.size());
    for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = k;
    nodes_.reserve(2 * order.size());
    build_bvh(order, 0, order.size());
    tri_order_ = std::move(order);
    inradius_ = estimate_inradius();
  }

  /// The mesh scaled about its centroid so that its volume-equivalent diameter is d, and moved so
  /// that the centroid is at the origin.
  static mesh_shape with_volume_diameter(triangle_mesh<T> mesh, T d) {
    require_positive("mesh grain diameter", d, "m");
    mesh.validate();  // before the volume and the centroid read the triangles' vertices
    const long double v = mesh.signed_volume_wide();  // finite for any finite float or double mesh
    if (v == 0) throw invalid_argument("triangle mesh: the enclosed volume is zero");
    mesh.translate(-mesh.centroid());
    const long double dl = d;
    mesh.scale(static_cast<T>(std::cbrt(std::numbers::pi_v<long double> * dl * dl * dl / (6 * std::abs(v)))));
    return mesh_shape(std::move(mesh), d);
  }

  /// The welded, outward-oriented mesh.
  const triangle_mesh<T>& mesh() const noexcept { return m_; }
  /// Every edge shared by exactly two triangles with opposite directions.
  bool is_closed_manifold() const noexcept { return closed_; }

  /// Generalised winding number of the surface about p: 1 inside, 0 outside a closed surface.
  T winding_number(const V& p) const {
    T w = T(0);
    for (const auto& t : m_.triangles) {
      const V a = m_.vertices[t[0]] - p, b = m_.vertices[t[1]] - p, c = m_.vertices[t[2]] - p;
      const T la = a.norm(), lb = b.norm(), lc = c.norm();
      const T num = a.dot(b.cross(c));
      const T den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
      w += T(2) * std::atan2(num, den);
    }
    return w / (T(4) * std::numbers::pi_v<T>);
  }
  /// True if the winding number about p exceeds 1/2 (O(n) in the triangles).
  bool contains(const V& p) const { return winding_number(p) > T(0.5); }

  /// Distance to the nearest surface point (m, > 0 inside) and the outward normal there; the sign
  /// from pseudonormals on a closed manifold, else from contains().
  boundary_query<T> query(const V& p) const {
    const closest c = nearest(p);
    const V d = p - c.point;
    const T dist = d.norm();
    bool outside;
    if (closed_) {
      outside = d.dot(pseudonormal(c)) > T(0);
    } else {
      outside = !contains(p);
    }
    V n;
    if (dist > T(64) * std::numeric_limits<T>::epsilon() * extent()) n = outside ? V(d / dist) : V(-d / dist);
    else n = pseudonormal(c).normalized();
    return {outside ? -dist : dist, n};
  }
  /// m^3, the enclosed volume.
  T volume() const { return volume_; }
  /// The largest depth found on a grid of 20^3 points (10^3 for an open mesh) refined by pattern
  /// search: a lower bound of the true inradius (within 0.1 % on the icosphere, see the tests).
  T inradius() const { return inradius_; }
  /// m: the grain diameter given on construction, or the volume-equivalent one.
  T nominal_diameter() const { return diameter_; }
  /// m: the lower corner of the vertices' bounding box.
  V lower_corner() const { return lo_; }
  /// m: the upper corner of the vertices' bounding box.
  V upper_corner() const { return hi_; }

 private:
  struct closest {
    V point;
    std::uint32_t tri;
    int feature;  // 0 face, 1..3 vertex 0..2, 4..6 edge (0,1), (1,2), (2,0)
  };
  struct node {
    V lo = V::Zero(), hi = V::Zero();
    std::uint32_t left = 0, right = 0;   // children (internal node)
    std::uint32_t begin = 0, end = 0;    // range in tri_order_ (leaf when end > begin)
  };

  T extent() const { return (hi_ - lo_).norm(); }

  void build_topology() {
    const std::size_t nt = m_.triangles.size();
    face_n_.resize(nt);
    for (std::size_t k = 0; k < nt; ++k) {
      const auto& t = m_.triangles[k];
      const V e = (m_.vertices[t[1]] - m_.vertices[t[0]]).cross(m_.vertices[t[2]] - m_.vertices[t[0]]);
      const T len = e.norm();
      face_n_[k] = len > T(0) ? V(e / len) : V::Zero();
    }
    // Vertex pseudonormals: face normals weighted by the incident angle.
    vert_n_.assign(m_.vertices.size(), V::Zero());
    for (std::size_t k = 0; k < nt; ++k) {
      const auto& t = m_.triangles[k];
      for (int c = 0; c < 3; ++c) {
        const V u = m_.vertices[t[(c + 1) % 3]] - m_.vertices[t[c]];
        const V w = m_.vertices[t[(c + 2) % 3]] - m_.vertices[t[c]];
        const T nu = u.norm(), nw = w.norm();
        if (nu > T(0) && nw > T(0)) {
          const T ang = std::acos(std::clamp(u.dot(w) / (nu * nw), T(-1), T(1)));
          vert_n_[t[c]] += ang * face_n_[k];
        }
      }
    }
    // Edge pseudonormals: the sum of the two adjacent face normals; manifold check on the way.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::pair<std::uint32_t, int>>> edges;
    for (std::uint32_t k = 0; k < nt; ++k)
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t a = m_.triangles[k][e], b = m_.triangles[k][(e + 1) % 3];
        edges[{std::min(a, b), std::max(a, b)}].push_back({k, e});
      }
    closed_ = true;
    edge_n_.assign(nt, {V::Zero(), V::Zero(), V::Zero()});
    for (const auto& [key, uses] : edges) {
      if (uses.size() != 2) {
        closed_ = false;
        for (const auto& [k, e] : uses) edge_n_[k][e] = face_n_[k];
        continue;
      }
      const auto [k0, e0] = uses[0];
      const auto [k1, e1] = uses[1];
      if (m_.triangles[k0][e0] == m_.triangles[k1][e1]) closed_ = false;  // same direction: inconsistent
      const V s = face_n_[k0] + face_n_[k1];
      edge_n_[k0][e0] = s;
      edge_n_[k1][e1] = s;
    }
  }

  V pseudonormal(const closest& c) const {
    const auto& t = m_.triangles[c.tri];
    if (c.feature == 0) return face_n_[c.tri];
    if (c.feature <= 3) return vert_n_[t[c.feature - 1]];
    return edge_n_[c.tri][c.feature - 4];
  }

  std::uint32_t build_bvh(std::vector<std::uint32_t>& order, std::size_t begin, std::size_t end) {
    const std::uint32_t id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    V lo = V::Constant(std::numeric_limits<T>::infinity()), hi = -lo;
    for (std::size_t k = begin; k < end; ++k)
      for (auto v : m_.triangles[order[k]]) {
        lo = lo.cwiseMin(m_.vertices[v]);
        hi = hi.cwiseMax(m_.vertices[v]);
      }
    nodes_[id].lo = lo;
    nodes_[id].hi = hi;
    if (end - begin <= 4) {
      nodes_[id].begin = static_cast<std::uint32_t>(begin);
      nodes_[id].end = static_cast<std::uint32_t>(end);
      return id;
    }
    int axis = 0;
    const V ext = hi - lo;
    if (ext[1] > ext[axis]) axis = 1;
    if (ext[2] > ext[axis]) axis = 2;
    const std::size_t mid = (begin + end) / 2;
    auto centre = [&](std::uint32_t k) {
      const auto& t = m_.triangles[k];
      return m_.vertices[t[0]][axis] + m_.vertices[t[1]][axis] + m_.vertices[t[2]][axis];
    };
    std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(begin), order.begin() + static_cast<std::ptrdiff_t>(mid),
                     order.begin() + static_cast<std::ptrdiff_t>(end),
                     [&](std::uint32_t a, std::uint32_t b) { return centre(a) < centre(b) || (centre(a) == centre(b) && a < b); });
    const std::uint32_t l = build_bvh(order, begin, mid);
    const std::uint32_t r = build_bvh(order, mid, end);
    nodes_[id].left = l;
    nodes_[id].right = r;
    return id;
  }

  static T box_distance2(const node& nd, const V& p) {
    T d2 = T(0);
    for (int k = 0; k < 3; ++k) {
      const T e = std::max({nd.lo[k] - p[k], T(0), p[k] - nd.hi[k]});
      d2 += e * e;
    }
    return d2;
  }

  // Ericson (2005) 5.1.5, with the Voronoi region of the answer kept as the feature.
  static closest closest_on_triangle(const V& p, const V& a, const V& b, const V& c, std::uint32_t tri) {
    const V ab = b - a, ac = c - a, ap = p - a;
    const T d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= T(0) && d2 <= T(0)) return {a, tri, 1};
    const V bp = p - b;
    const T d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= T(0) && d4 <= d3) return {b, tri, 2};
    const T vc = d1 * d4 - d3 * d2;
    if (vc <= T(0) && d1 >= T(0) && d3 <= T(0)) {
      const T v = d1 / (d1 - d3);
      return {a + v * ab, tri, 4};
    }
    const V cp = p - c;
    const T d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= T(0) && d5 <= d6) return {c, tri, 3};
    const T vb = d5 * d2 - d1 * d6;
    if (vb <= T(0) && d2 >= T(0) && d6 <= T(0)) {
      const T w = d2 / (d2 - d6);
      return {a + w * ac, tri, 6};
    }
    const T va = d3 * d6 - d5 * d4;
    if (va <= T(0) && (d4 - d3) >= T(0) && (d5 - d6) >= T(0)) {
      const T w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      return {b + w * (c - b), tri, 5};
    }
    const T denom = T(1) / (va + vb + vc);
    const T v = vb * denom, w = vc * denom;
    return {a + ab * v + ac * w, tri, 0};
  }

  closest nearest(const V& p) const {
    closest best{V::Zero(), 0, 0};
    T best2 = std::numeric_limits<T>::infinity();
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const node& nd = nodes_[stack[--top]];
      if (box_distance2(nd, p) >= best2) continue;
      if (nd.end > nd.begin) {
        for (std::uint32_t k = nd.begin; k < nd.end; ++k) {
          const std::uint32_t tri = tri_order_[k];
          const auto& t = m_.triangles[tri];
          const closest c = closest_on_triangle(p, m_.vertices[t[0]], m_.vertices[t[1]], m_.vertices[t[2]], tri);
          const T d2 = (p - c.point).squaredNorm();
          if (d2 < best2) {
            best2 = d2;
            best = c;
          }
        }
        continue;
      }
      const T dl = box_distance2(nodes_[nd.left], p), dr = box_distance2(nodes_[nd.right], p);
      // Nearer child last, so that it is popped first and prunes the other.
      if (dl < dr) {
        stack[top++] = nd.right;
        stack[top++] = nd.left;
      } else {
        stack[top++] = nd.left;
        stack[top++] = nd.right;
      }
    }
    return best;
  }

  T estimate_inradius() const {
    // Without pseudonormals every query costs a winding number over all triangles: coarser grid.
    const int g = closed_ ? 20 : 10;
    V best_p = (lo_ + hi_) / T(2);
    T best = query(best_p).depth;
    for (int i = 0; i < g; ++i)
      for (int j = 0; j < g; ++j)
        for (int k = 0; k < g; ++k) {
          const V p = lo_ + (hi_ - lo_).cwiseProduct(V((T(i) + T(0.5)) / T(g), (T(j) + T(0.5)) / T(g), (T(k) + T(0.5)) / T(g)));
          const T d = query(p).depth;
          if (d > best) {
            best = d;
            best_p = p;
          }
        }
    T step = (hi_ - lo_).maxCoeff() / T(g);
    while (step > T(1e-4) * (hi_ - lo_).maxCoeff()) {
      bool moved = false;
      for (int axis = 0; axis < 3; ++axis)
        for (int sgn : {-1, 1}) {
          V p = best_p;
          p[axis] += static_cast<T>(sgn) * step;
          // The climb stays in the bounding box: on a mesh whose depth grows outwards (faces
          // wound inside out) it would otherwise climb for ever (fuzz_obj's timeout input).
          if (!(p[axis] >= lo_[axis] && p[axis] <= hi_[axis])) continue;
          const T d = query(p).depth;
          if (d > best) {
            best = d;
            best_p = p;
            moved = true;
          }
        }
      if (!moved) step /= T(2);
    }
    return std::max(best, T(0));
  }

  triangle_mesh<T> m_;
  T volume_ = T(0), diameter_ = T(0), inradius_ = T(0);
  V lo_, hi_;
  bool closed_ = false;
  std::vector<V> face_n_, vert_n_;
  std::vector<std::array<V, 3>> edge_n_;
  std::vector<node> nodes_;
  std::vector<std::uint32_t> tri_order_;
};

/// A unit-radius icosphere: the icosahedron subdivided `level` times, vertices projected on the
/// sphere (20 4^level triangles). Scaled to `radius`.
template <std::floating_point T>
triangle_mesh<T> make_icosphere(int level, T radius = T(1)) {
  // 20 4^level triangles: level 9 is 5.2 million (hundreds of MB); beyond, the vertex indices
  // and the memory run out.
  require_in_range("icosphere level", level, 0, 9);
  require_positive("icosphere radius", radius, "m");
  using V3 = vec3<T>;
  triangle_mesh<T> m;
  const T t = (T(1) + std::sqrt(T(5))) / T(2);
  const T o = T(1), z = T(0);
  const T raw[12][3] = {{-o, t, z}, {o, t, z}, {-o, -t, z}, {o, -t, z}, {z, -o, t}, {z, o, t},
                        {z, -o, -t}, {z, o, -t}, {t, z, -o}, {t, z, o}, {-t, z, -o}, {-t, z, o}};
  for (const auto& v : raw) m.vertices.push_back(V3(v[0], v[1], v[2]).normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const std::uint32_t id = static_cast<std::uint32_t>(m.vertices.size());
      m.vertices.push_back(vec3<T>((m.vertices[a] + m.vertices[b]).normalized()));
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    next.reserve(4 * m.triangles.size());
    for (const auto& tr : m.triangles) {
      const std::uint32_t a = midpoint(tr[0], tr[1]), b = midpoint(tr[1], tr[2]), c = midpoint(tr[2], tr[0]);
      next.push_back({tr[0], a, c});
      next.push_back({tr[1], b, a});
      next.push_back({tr[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  m.scale(radius);
  return m;
}

/// A smooth, star-shaped, grain-like surface: an ellipsoid with semi-axes (a, b, c) whose radius
/// in each direction u is multiplied by 1 + amplitude * sum_k cos(w_k . u + phase_k) / sqrt(K)
/// with K = 6 random low wave vectors (|w| ~ 3): a few broad bumps and flats, no overhangs.
/// Deterministic for the seed. A stand-in for a scanned grain, not a measured Dogs Bay outline.
template <std::floating_point T>
triangle_mesh<T> make_grain_mesh(T a, T b, T c, T amplitude, std::uint64_t seed, int level = 4) {
  require_positive("grain semi-axis a", a, "m");
  require_positive("grain semi-axis b", b, "m");
  require_positive("grain semi-axis c", c, "m");
  require_in_range("grain roughness amplitude", amplitude, T(0), T(0.3));
  triangle_mesh<T> m = make_icosphere<T>(level);
  random_engine g = make_stream(seed, 0);
  constexpr int K = 6;
  std::array<vec3<T>, K> w;
  std::array<T, K> phase{};
  for (int k = 0; k < K; ++k) {
    // A direction uniform on the sphere (Marsaglia-free: z uniform, azimuth uniform).
    const T z = T(2) * uniform01<T>(g) - T(1), az = T(2) * std::numbers::pi_v<T> * uniform01<T>(g);
    const T s = std::sqrt(std::max(T(0), T(1) - z * z));
    const T freq = T(2) + T(2) * uniform01<T>(g);
    w[static_cast<std::size_t>(k)] = freq * vec3<T>(s * std::cos(az), s * std::sin(az), z);
    phase[static_cast<std::size_t>(k)] = T(2) * std::numbers::pi_v<T> * uniform01<T>(g);
  }
  for (auto& p : m.vertices) {
    T bump = T(0);
    for (std::size_t k = 0; k < K; ++k) bump += std::cos(w[k].dot(p) + phase[k]);
    const T f = T(1) + amplitude * bump / std::sqrt(T(K));
    // The ray through p meets the ellipsoid at 1 / sqrt(sum (u_i/a_i)^2).
    const T re = T(1) / std::sqrt((p[0] / a) * (p[0] / a) + (p[1] / b) * (p[1] / b) + (p[2] / c) * (p[2] / c));
    p *= re * f;
  }
  return m;
}

}  // namespace crush
