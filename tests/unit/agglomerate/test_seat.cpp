// seat_stably: a rigid rotation to a local minimum of the height between the platens.
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/orientation.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>

#include <catch2/catch.hpp>

using namespace crush;

TEMPLATE_TEST_CASE("seat_stably lowers the height to a local minimum by a rigid rotation", "[agglomerate][seat]",
                   float, double) {
  using T = TestType;
  packing_options<T> o;
  o.count = 80;
  o.seed = 4;
  auto g = pack(ellipsoid_shape<T>::from_ratios(T(3e-4), T(1.6), T(1.0), T(0.8)), o).grain;
  detect_bonds(g, bond_rule<T>::interaction_factor(T(1.1)));
  random_engine eng = make_stream(2, 0);
  randomly_orient(g, eng);
  const agglomerate<T> before = g;
  const auto rep = seat_stably(g);
  CHECK(rep.height_after <= rep.height_before);
  CHECK(rep.height_after == Approx(height_along_z(g)));
  // A rigid motion: every bond keeps its length (to rounding of positions of size ~1e-4 m).
  for (std::size_t b = 0; b < g.bond_count(); ++b) {
    const T d0 = (before.centres[g.bonds[b].j] - before.centres[g.bonds[b].i]).norm();
    const T d1 = (g.centres[g.bonds[b].j] - g.centres[g.bonds[b].i]).norm();
    CHECK(d1 == Approx(d0).epsilon(std::is_same_v<T, float> ? 1e-5 : 1e-12));
  }
  // Local minimum: no small tilt lowers it (beyond the search's last step, 1e-7 rad).
  for (const T angle : {T(1e-3), T(1e-2), T(-1e-3), T(-1e-2)})
    for (const vec3<T>& axis : {vec3<T>(1, 0, 0), vec3<T>(0, 1, 0), vec3<T>(1, 1, 0).normalized()}) {
      agglomerate<T> tilted = g;
      rotate(tilted, mat3<T>(Eigen::AngleAxis<T>(angle, axis).toRotationMatrix()));
      CHECK(height_along_z(tilted) >= rep.height_after * (1 - 10 * std::numeric_limits<T>::epsilon()));
    }
}
