// Tests of crush/agglomerate/{orientation,flaws}.hpp: uniform rotations (Haar measure: the image of
// a fixed axis is uniform on the sphere, so its z component is uniform on [-1, 1], Archimedes) and
// flaws by omission.
#include <crush/agglomerate/flaws.hpp>
#include <crush/agglomerate/orientation.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

TEST_CASE("orientation: rotations are proper, uniform, and keep every distance", "[agglomerate][orientation]") {
  crush::random_engine g = crush::make_stream(9, 0);
  const int n = 4000;
  std::vector<double> z;
  double sum_x = 0;
  for (int k = 0; k < n; ++k) {
    const crush::mat3<double> r = crush::random_rotation<double>(g);
    CHECK((r * r.transpose() - crush::mat3<double>::Identity()).norm() < 1e-12);
    CHECK(r.determinant() == Approx(1.0));
    const crush::vec3<double> e = r * crush::vec3<double>(0, 0, 1);
    z.push_back(e[2]);
    sum_x += e[0];
  }
  // One-sample KS of z against U(-1, 1): critical value at alpha = 0.001 is 1.949 / sqrt(n).
  std::sort(z.begin(), z.end());
  double ks = 0;
  for (int k = 0; k < n; ++k) {
    const double F = (z[static_cast<std::size_t>(k)] + 1) / 2;
    ks = std::max({ks, F - double(k) / n, double(k + 1) / n - F});
  }
  CHECK(ks < 1.949 / std::sqrt(double(n)));
  // Mean of x: variance 1/3 per draw, 5 standard errors.
  CHECK(std::abs(sum_x / n) < 5 * std::sqrt(1.0 / 3 / n));

  crush::agglomerate<double> a;
  a.centres = {{1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
  a.radii = {1, 1, 1};
  const auto d01 = (a.centres[0] - a.centres[1]).norm();
  const auto c = crush::centre_of_volume(a);
  crush::randomly_orient(a, g);
  CHECK((a.centres[0] - a.centres[1]).norm() == Approx(d01));
  CHECK((crush::centre_of_volume(a) - c).norm() < 1e-12);  // rotated about its centre
}

TEST_CASE("flaws: omission removes round(f N) sub-spheres uniformly at random", "[agglomerate][flaws]") {
  crush::agglomerate<double> a;
  for (int i = 0; i < 1000; ++i) {
    a.centres.emplace_back(i, 0, 0);
    a.radii.push_back(0.5);
  }
  a.diameter = 1;
  crush::random_engine g = crush::make_stream(1, 0);
  const auto b = crush::omit_sub_spheres(a, 0.1, g);
  CHECK(b.size() == 900);
  CHECK(b.bonds.empty());
  CHECK(b.diameter == 1);
  CHECK(std::is_sorted(b.centres.begin(), b.centres.end(), [](const auto& p, const auto& q) { return p[0] < q[0]; }));
  crush::random_engine g2 = crush::make_stream(1, 0);
  CHECK(crush::omit_sub_spheres(a, 0.1, g2).centres == b.centres);  // deterministic
  // Uniformity: over 400 draws, each sub-sphere is removed with probability 0.1; the count of
  // removals of sphere 0 and of sphere 999 is Binomial(400, 0.1): mean 40, sd 6; 5 sd bounds.
  int first = 0, last = 0;
  for (int k = 0; k < 400; ++k) {
    const auto c = crush::omit_sub_spheres(a, 0.1, g);
    first += c.centres.front()[0] != 0;
    last += c.centres.back()[0] != 999;
  }
  CHECK(std::abs(first - 40) < 30);
  CHECK(std::abs(last - 40) < 30);
  CHECK_THROWS_WITH(crush::omit_sub_spheres(a, 1.5, g), Catch::Contains("omitted fraction") && Catch::Contains("1.5"));
  CHECK(crush::omit_sub_spheres(a, 0.0, g).size() == 1000);
}
