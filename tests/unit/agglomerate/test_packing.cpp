// Tests of crush/agglomerate/packing.hpp: invariants (disjoint, inside), the paper's particles,
// determinism, radius or count alone, impossible requests, mesh against analytic sphere.
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using Catch::Matchers::Contains;

namespace {

// Brute-force check of the packing guarantees: every pair disjoint, every sphere inside.
template <class S, class T>
void check_invariants(const S& shape, const crush::agglomerate<T>& a, T tol) {
  T worst_pair = T(-1e30), worst_wall = T(-1e30);
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst_wall = std::max(worst_wall, a.radii[i] - shape.query(a.centres[i]).depth);
    for (std::size_t j = i + 1; j < a.size(); ++j)
      worst_pair = std::max(worst_pair, a.radii[i] + a.radii[j] - (a.centres[i] - a.centres[j]).norm());
  }
  CHECK(worst_pair <= tol);
  CHECK(worst_wall <= tol);
}

}  // namespace

TEMPLATE_TEST_CASE("packing: disjoint sub-spheres inside the shape, for each scalar", "[agglomerate][packing]", float, double, long double) {
  using T = TestType;
  const crush::sphere_shape<T> s(T(0.6e-3));
  crush::packing_options<T> o;
  o.count = 150;
  o.radius = T(0.045e-3);  // solid fraction 150 (0.15)^3 = 0.506
  const auto r = crush::pack(s, o);
  REQUIRE(r.grain.size() == 150);
  CHECK(r.report.solid_fraction == Approx(150 * std::pow(0.15, 3)).epsilon(1e-4));
  CHECK(r.grain.diameter == Approx(0.6e-3));
  // The stated tolerance: overlaps below 1e-6 of the radius (by construction the spheres are
  // in fact separated by gaps of at least 0.1 delta (r_i + r_j) = 1.8e-8 m here).
  check_invariants(s, r.grain, T(1e-6) * o.radius);
  CHECK(r.report.max_overlap < T(0));
  CHECK(r.report.min_clearance > T(0));
  r.grain.validate();
}

TEST_CASE("packing: the paper's particles (radii, DESIGN.md section 3)", "[agglomerate][packing][paper]") {
  struct particle {
    double d, R;
    std::size_t n;
    double phi;
  };
  // The paper's sets: 500/1000/2000/3000 in 0.6 mm; 500/1000/1700 of 0.025 mm in 0.48/0.60/0.72 mm.
  std::vector<particle> set = {{0.6e-3, 0.030e-3, 500, 0.500}, {0.6e-3, 0.025e-3, 1000, 0.5787},
                               {0.48e-3, 0.025e-3, 500, 0.5651}, {0.72e-3, 0.025e-3, 1700, 0.5693}};
#ifndef CRUSH_SANITIZED
  set.push_back({0.6e-3, 0.020e-3, 2000, 0.5926});
  set.push_back({0.6e-3, 0.017e-3, 3000, 0.5459});
#endif
  for (const auto& p : set) {
    INFO("d " << p.d << " R " << p.R << " n " << p.n);
    const crush::sphere_shape<double> s(p.d);
    crush::packing_options<double> o;
    o.count = p.n;
    o.radius = p.R;
    const auto r = crush::pack(s, o);
    CHECK(r.grain.size() == p.n);
    CHECK(r.report.solid_fraction == Approx(p.phi).margin(1e-4));
    CHECK(r.report.max_overlap < 1e-6 * p.R);
    CHECK(r.report.min_clearance > 0);
    if (p.n <= 1000) check_invariants(s, r.grain, 1e-6 * p.R);
  }
}

TEST_CASE("packing: deterministic for a seed, different for another", "[agglomerate][packing]") {
  const crush::sphere_shape<double> s(0.6e-3);
  crush::packing_options<double> o;
  o.count = 200;
  o.radius = 0.04e-3;
  o.seed = 42;
  const auto a = crush::pack(s, o), b = crush::pack(s, o);
  REQUIRE(a.grain.size() == b.grain.size());
  bool same = true;
  for (std::size_t i = 0; i < a.grain.size(); ++i) same = same && a.grain.centres[i] == b.grain.centres[i];
  CHECK(same);
  o.seed = 43;
  const auto c = crush::pack(s, o);
  CHECK((c.grain.centres[0] - a.grain.centres[0]).norm() > 1e-9);
}

TEST_CASE("packing: polydisperse radii keep their mean and range", "[agglomerate][packing]") {
  const crush::sphere_shape<double> s(0.6e-3);
  crush::packing_options<double> o;
  o.count = 300;
  o.radius = 0.035e-3;
  o.polydispersity = 0.2;
  const auto r = crush::pack(s, o);
  double lo = 1, hi = 0, sum = 0;
  for (double x : r.grain.radii) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum += x;
  }
  CHECK(sum / 300 == Approx(0.035e-3).epsilon(1e-9));
  CHECK(lo >= 0.035e-3 * 0.8 * 0.97);  // the rescale to mean 1 moves the bounds by < 3 %
  CHECK(hi <= 0.035e-3 * 1.2 * 1.03);
  CHECK(hi - lo > 0.035e-3 * 0.3);
  check_invariants(s, r.grain, 1e-6 * 0.035e-3);
}

TEST_CASE("packing: count alone finds the radius; radius alone finds the count", "[agglomerate][packing]") {
  const crush::sphere_shape<double> s(0.6e-3);
  crush::packing_options<double> o;
  o.count = 80;
  const auto r = crush::pack(s, o);
  CHECK(r.grain.size() == 80);
  // Jammed random packings in a container of ~5 radii: solid fraction between 0.45 and 0.64
  // (measured 0.529).
  CHECK(r.report.solid_fraction > 0.45);
  CHECK(r.report.solid_fraction < 0.64);
  CHECK(r.report.relaxations > 1);
  check_invariants(s, r.grain, 1e-6 * r.report.mean_radius);

  crush::packing_options<double> q;
  q.radius = r.report.mean_radius;
  const auto c = crush::pack(s, q);
  // About as many as the count search packed at that radius (both are jamming estimates).
  CHECK(c.grain.size() >= 70);
  CHECK(c.grain.size() <= 90);
  check_invariants(s, c.grain, 1e-6 * q.radius);
}

TEST_CASE("packing: impossible requests say what can be reached", "[agglomerate][packing]") {
  const crush::sphere_shape<double> s(0.6e-3);
  crush::packing_options<double> o;
  o.radius = 0.4e-3;
  CHECK_THROWS_WITH(crush::pack(s, o), Contains("radius 0.0004 m does not fit") && Contains("largest ball inside it has radius 0.0003 m"));
  o.radius = 0.08e-3;
  o.count = 60;  // solid fraction 60 (0.08 / 0.3)^3 = 1.14
  try {
    (void)crush::pack(s, o);
    FAIL("no exception");
  } catch (const crush::packing_error& e) {
    CHECK_THAT(e.what(), Contains("Kepler") && Contains("reached: 60 sub-spheres of radius"));
    // Measured 0.062 mm (solid fraction 0.53 in a container of ~5 radii).
    CHECK(e.reachable_radius() > 0.055e-3);
    CHECK(e.reachable_radius() < 0.068e-3);
  }
  o.radius = 0.0667e-3;  // solid fraction 0.66: above jamming in so small a container, below Kepler
  try {
    (void)crush::pack(s, o);
    FAIL("no exception");
  } catch (const crush::packing_error& e) {
    CHECK_THAT(e.what(), Contains("do not fit") && Contains("or about"));
    CHECK(e.reachable_count() < 60);
    CHECK(e.reachable_count() > 35);
  }
  o.count = 0;
  o.radius = 0;
  CHECK_THROWS_AS(crush::pack(s, o), crush::invalid_argument);
  o.radius = 0.03e-3;
  o.polydispersity = 1.5;
  CHECK_THROWS_WITH(crush::pack(s, o), Contains("polydispersity") && Contains("1.5"));
}

TEST_CASE("packing: a mesh of a sphere gives the statistics of the analytic sphere", "[agglomerate][packing][mesh]") {
  const auto mesh = crush::mesh_shape<double>::with_volume_diameter(crush::make_icosphere<double>(4), 0.6e-3);
  const crush::sphere_shape<double> sphere(0.6e-3);
  crush::packing_options<double> o;
  o.count = 500;
  o.radius = 0.03e-3;
  // Over 3 seeds each: coordination at f = 1.1 and the fraction of sub-spheres touching the wall
  // (clearance < 0.05 R). Seed-to-seed spread is about 0.1 in coordination and 0.02 in the wall
  // fraction, so means of 3 agree within 0.25 and 0.04 unless the shapes pack differently.
  auto stats = [&](const auto& shape) {
    double z = 0, wall = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      o.seed = seed;
      auto r = crush::pack(shape, o);
      check_invariants(shape, r.grain, 1e-6 * o.radius);
      int touching = 0;
      for (std::size_t i = 0; i < r.grain.size(); ++i)
        touching += shape.query(r.grain.centres[i]).depth - r.grain.radii[i] < 0.05 * o.radius;
      crush::detect_bonds(r.grain, crush::bond_rule<double>::interaction_factor(1.1));
      z += r.grain.coordination() / 3;
      wall += touching / 1500.0;
    }
    return std::pair{z, wall};
  };
  const auto [zm, wm] = stats(mesh);
  const auto [zs, ws] = stats(sphere);
  CHECK(zm == Approx(zs).margin(0.25));
  CHECK(wm == Approx(ws).margin(0.04));
  CHECK(ws > 0.2);  // a wall layer exists
}

TEST_CASE("packing: ellipsoid and jam option", "[agglomerate][packing]") {
  const auto e = crush::ellipsoid_shape<double>::from_ratios(0.6e-3, 1.0, 0.8, 0.6);
  crush::packing_options<double> o;
  o.count = 120;
  o.radius = 0.04e-3;
  o.jam = true;
  const auto r = crush::pack(e, o);
  check_invariants(e, r.grain, 1e-6 * o.radius);
  CHECK(r.report.jamming_scale > 1.0);
  CHECK(r.report.solid_fraction == Approx(120 * std::pow(0.04 / 0.3, 3)).epsilon(1e-6));
  // Every jammed contact is now a gap of about (1 - 1/s_J): bonds appear once f exceeds s_J.
  auto a = r.grain;
  crush::detect_bonds(a, crush::bond_rule<double>::interaction_factor(r.report.jamming_scale * 1.005));
  CHECK(a.coordination() > 4.0);
}
