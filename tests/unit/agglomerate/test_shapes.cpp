// Tests of crush/agglomerate/{shapes,mesh_shape}.hpp: signed distances, normals, inside tests.
#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/core/random.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

namespace {
template <class T>
crush::vec3<T> random_point(crush::random_engine& g, T half) {
  crush::vec3<T> p;
  for (int k = 0; k < 3; ++k) p[k] = (T(2) * crush::uniform01<T>(g) - T(1)) * half;
  return p;
}
}  // namespace

TEMPLATE_TEST_CASE("sphere: signed distance, normal, volume", "[agglomerate][shape]", float, double, long double) {
  using T = TestType;
  const crush::sphere_shape<T> s(T(2));
  const auto q = s.query(crush::vec3<T>(T(0.5), T(0), T(0)));
  CHECK(q.depth == Approx(0.5));
  CHECK(q.normal[0] == Approx(1.0));
  CHECK(s.query(crush::vec3<T>(T(0), T(0), T(-3))).depth == Approx(-2.0));
  CHECK(s.volume() == Approx(4.0 / 3.0 * std::numbers::pi));
  CHECK(s.query(crush::vec3<T>::Zero()).depth == Approx(1.0));  // the centre has a normal too
  CHECK_THROWS_WITH(crush::sphere_shape<T>(T(-1)), Catch::Contains("sphere diameter") && Catch::Contains("-1"));
}

TEMPLATE_TEST_CASE("ellipsoid: distance against a dense sampling of the surface", "[agglomerate][shape]", float, double) {
  using T = TestType;
  const crush::ellipsoid_shape<T> e(T(1.0), T(0.5), T(0.8));  // unsorted axes on purpose
  // The surface sampled on a fine (theta, phi) grid: the true distance is at most the sampled
  // minimum and at least it minus the sampling chord (< 2e-3 here).
  std::vector<crush::vec3<double>> surf;
  const int nt = 400, np = 800;
  for (int i = 0; i <= nt; ++i)
    for (int j = 0; j < np; ++j) {
      const double th = std::numbers::pi * i / nt, ph = 2 * std::numbers::pi * j / np;
      surf.emplace_back(1.0 * std::sin(th) * std::cos(ph), 0.5 * std::sin(th) * std::sin(ph), 0.8 * std::cos(th));
    }
  crush::random_engine g = crush::make_stream(11, 0);
  for (int k = 0; k < 40; ++k) {
    const crush::vec3<T> p = random_point<T>(g, T(1.3));
    double best = 1e300;
    for (const auto& s : surf) best = std::min(best, (s - p.template cast<double>()).norm());
    const auto q = e.query(p);
    CHECK(std::abs(static_cast<double>(q.depth)) <= best + 1e-5);
    CHECK(std::abs(static_cast<double>(q.depth)) >= best - 2e-3);
    CHECK((q.depth > T(0)) == e.contains(p));
    CHECK(static_cast<double>(q.normal.norm()) == Approx(1.0).epsilon(1e-5));
  }
  // Points on the axes (Eberly's special cases) and the centre.
  CHECK(e.query(crush::vec3<T>(T(0), T(0), T(0))).depth == Approx(0.5));
  CHECK(e.query(crush::vec3<T>(T(2), T(0), T(0))).depth == Approx(-1.0));
  CHECK(e.query(crush::vec3<T>(T(0), T(0.2), T(0))).depth == Approx(0.3));
  CHECK(e.inradius() == Approx(0.5));
  const auto r = crush::ellipsoid_shape<T>::from_ratios(T(2), T(2), T(1), T(1));
  CHECK(r.volume() == Approx(4.0 / 3.0 * std::numbers::pi));  // volume-equivalent diameter 2
  CHECK(r.nominal_diameter() == Approx(2.0));
}

TEST_CASE("mesh: icosphere distances agree with the sphere within the chord error", "[agglomerate][shape][mesh]") {
  const auto m = crush::make_icosphere<double>(4, 1.0);
  const crush::mesh_shape<double> s(m, 2.0);
  REQUIRE(s.is_closed_manifold());
  // Level 4: edge ~0.078, so the mesh lies within 1 - cos(edge/ sqrt 3 ...) < 1e-3 of the sphere.
  CHECK(s.volume() == Approx(4.0 / 3.0 * std::numbers::pi).epsilon(5e-3));
  crush::random_engine g = crush::make_stream(5, 0);
  for (int k = 0; k < 500; ++k) {
    const crush::vec3<double> p = random_point<double>(g, 1.5);
    const auto q = s.query(p);
    CHECK(q.depth == Approx(1.0 - p.norm()).margin(2.5e-3));
    CHECK((q.depth > 0) == s.contains(p));  // pseudonormal sign = winding-number sign
  }
  CHECK(s.inradius() == Approx(1.0).margin(3e-3));
}

TEST_CASE("mesh: inward-facing triangles are flipped; an open mesh falls back to the winding number", "[agglomerate][shape][mesh]") {
  auto m = crush::make_icosphere<double>(2, 1.0);
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  CHECK(m.signed_volume() < 0);
  const crush::mesh_shape<double> s(m);
  CHECK(s.volume() > 0);
  CHECK(s.query(crush::vec3<double>(0.1, 0, 0)).depth > 0.8);
  CHECK(s.nominal_diameter() == Approx(std::cbrt(6 * s.volume() / std::numbers::pi)));

  auto open = crush::make_icosphere<double>(2, 1.0);
  open.triangles.pop_back();  // a hole: no longer closed
  const crush::mesh_shape<double> o(open);
  CHECK_FALSE(o.is_closed_manifold());
  CHECK(o.winding_number(crush::vec3<double>(0.2, 0.1, 0)) == Approx(1.0).margin(0.01));
  CHECK(o.winding_number(crush::vec3<double>(2, 0, 0)) == Approx(0.0).margin(0.01));
  CHECK(o.query(crush::vec3<double>(0.2, 0.1, 0)).depth > 0);
  CHECK(o.query(crush::vec3<double>(0, 0, 1.2)).depth < 0);
}

TEST_CASE("mesh: generated grain is closed, star-shaped and scaled to its volume diameter", "[agglomerate][shape][mesh]") {
  const auto m = crush::make_grain_mesh<double>(1.0, 0.75, 0.55, 0.1, 7, 3);
  const auto s = crush::mesh_shape<double>::with_volume_diameter(m, 0.6e-3);
  CHECK(s.is_closed_manifold());
  CHECK(s.nominal_diameter() == Approx(0.6e-3));
  CHECK(s.volume() == Approx(std::numbers::pi * std::pow(0.6e-3, 3) / 6).epsilon(1e-9));
  CHECK(s.query(crush::vec3<double>::Zero()).depth > 0);
  CHECK(s.inradius() > 0.1e-3);
  CHECK(s.inradius() < 0.3e-3);
  CHECK_THROWS_WITH(crush::make_grain_mesh<double>(1.0, -1.0, 1.0, 0.1, 1), Catch::Contains("semi-axis b"));
}
