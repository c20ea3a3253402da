// Mechanisms: networks that cannot carry the platen are detected and reported, never solved into
// garbage; floppy modes that carry no load (rigid-body modes, free spins) are pinned silently.
#include "event_fixtures.hpp"
#include "../../../benchmarks/yade/paper_particle.hpp"

#include <crush/core/random.hpp>
#include <crush/fixture/observers.hpp>
#include <crush/solve/event_driven.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

using namespace crush;

TEMPLATE_TEST_CASE("a chain with one bond missing is a mechanism from the start", "[event][mechanism]", float, double) {
  using T = TestType;
  const T r = T(3e-5);
  // Spheres 0-1 and 2-3 bonded, 1-2 not: the top piece is pushed down by the platen with nothing
  // under it. Its lowest sphere would reach the bottom platen after 4 r of travel, beyond the
  // free travel (r) and beyond the cap (0.1 x 8 r).
  const auto g = event_test::chain<T>(4, r, 1);
  test_options<T> o;
  event_driven_test<T> t(g, material<T>{}, std::numeric_limits<T>::infinity(), o);
  CHECK(t.initial_stiffness() == Approx(0).margin(1e-3 * 2 * 100e6 * r));
  const auto res = t.run_detailed(event_test::strengths<T>(g.bond_count(), T(1), T(1)));
  CHECK(res.test.reason == stop_reason::mechanism);
  CHECK(res.test.peak_force == T(0));
  CHECK(res.test.final_displacement == T(0));
  CHECK(res.test.bonds_broken == 0);
  CHECK_THAT(res.stats.mechanism, Catch::Matchers::Contains("became a mechanism") &&
                                       Catch::Matchers::Contains("drives 2 sub-spheres (2, 3)"));
  // The same, thrown.
  event_options<T> ev;
  ev.throw_on_mechanism = true;
  event_driven_test<T> thrower(g, material<T>{}, std::numeric_limits<T>::infinity(), o, tension_or_shear{}, ev);
  CHECK_THROWS_AS(thrower.run(event_test::strengths<T>(g.bond_count(), T(1), T(1))), mechanism_error);
  CHECK_THROWS_WITH(thrower.run(event_test::strengths<T>(g.bond_count(), T(1), T(1))),
                    Catch::Matchers::Contains("without deforming any spring"));
}

TEMPLATE_TEST_CASE("a bow whose bonds are all flaws carries nothing", "[event][mechanism]", float, double) {
  using T = TestType;
  // Zero strengths: the tie is pulled at the first displacement (a flaw breaks at the least
  // demand), at zero force; the bow is then a mechanism.
  const auto g = event_test::bow<T>(T(3e-5));
  event_driven_test<T> t(g, material<T>{}, std::numeric_limits<T>::infinity(), test_options<T>{});
  break_log<T> log;
  const auto res = t.run_detailed(event_test::strengths<T>(g.bond_count(), T(0), T(0)), log);
  CHECK(res.test.reason == stop_reason::mechanism);
  CHECK(res.test.peak_force == T(0));
  CHECK(res.test.bonds_broken >= 1);
  REQUIRE(!log.events.empty());
  CHECK(log.events[0].displacement == T(0));
  CHECK_THAT(res.stats.mechanism, Catch::Matchers::Contains("last break"));
}

TEST_CASE("floppy modes that carry no load are pinned and change no force", "[event][mechanism]") {
  using T = double;
  const T r = 3e-5;
  // A chain without moments has free spins about its axis and the lateral modes of a chain of
  // ball joints, plus the grain's rigid modes: x, y, rotation about z (frictionless platens) and,
  // both platen contacts lying on the z axis, the two rotations about horizontal axes through
  // it. All are pinned; with moments only those five rigid modes of the whole grain remain.
  const auto g = event_test::chain<T>(5, r);
  test_options<T> o;
  o.stop_drop = 0;
  event_driven_test<T> plain(g, material<T>{}, std::numeric_limits<T>::infinity(), o);
  event_options<T> ev;
  ev.moments = true;
  event_driven_test<T> stiff(g, material<T>{}, std::numeric_limits<T>::infinity(), o, tension_or_shear{}, ev);
  CHECK(plain.pinned_at_start() > stiff.pinned_at_start());
  CHECK(stiff.pinned_at_start() == 5);
  // Axial stiffness is the same either way: E r / n.
  CHECK(plain.initial_stiffness() == Approx(100e6 * r / 5).epsilon(1e-12));
  CHECK(stiff.initial_stiffness() == Approx(100e6 * r / 5).epsilon(1e-12));
}

TEMPLATE_TEST_CASE("a chip cut off under the top platen is ejected and the platen goes on to the grain",
                   "[event][mechanism]", float, double) {
  using T = TestType;
  const T r = T(3e-5), delta = T(0.6) * r, rho = T(0.5) * r, a = std::sqrt(T(2)) * r;
  // The fcc cell (five spheres flat on each platen) and a chip of radius rho = r/2 bonded to the
  // centre of its top face (sphere 11), off the axis, its top delta = 0.6 r above the face: the
  // top platen touches the chip alone. Pushed down, the chip's bond (at cos theta = 0.733 from
  // the vertical) breaks in shear: its shear share sin theta = 0.68 of the platen force beats
  // the friction of its normal share, tan phi cos theta = 0.40. Beside the cell, unbonded to it,
  // stands a column of 5 spheres (15-19) of radius rc = 0.45 r on the bottom platen, its top
  // eps = 0.33 r below the cell's: a piece that the top platen loads too, from D = delta + eps.
  const auto cell = event_test::fcc_cell<T>(r);
  auto g = cell;
  const T zc = r + delta - rho, xc = std::sqrt((r + rho) * (r + rho) - zc * zc);
  REQUIRE(g.centres[11] == vec3<T>(a, a, 2 * a));
  g.centres.push_back(vec3<T>(a + xc, a, 2 * a + zc));
  g.radii.push_back(rho);
  g.bonds.push_back({11, 14});  // the bonds stay sorted: no bond of 12 or 13 follows
  g.bond_length.push_back(r + rho);
  const std::size_t chip_bond = g.bond_count() - 1;
  const T rc = T(0.45) * r, eps = 2 * a + 2 * r - 10 * rc;
  agglomerate<T> column;
  for (int q = 0; q < 5; ++q) {
    column.centres.push_back(vec3<T>(-3 * r, a, -r + T(2 * q + 1) * rc));
    column.radii.push_back(rc);
  }
  for (std::uint32_t q = 1; q < 5; ++q) {
    column.bonds.push_back({q - 1, q});
    column.bond_length.push_back(2 * rc);
  }
  for (std::size_t q = 0; q < 5; ++q) {  // appended: bonds (15,16) ... (18,19) keep the order
    g.centres.push_back(column.centres[q]);
    g.radii.push_back(rc);
  }
  for (const auto& b : column.bonds) g.bonds.push_back({b.i + 15, b.j + 15});
  for (T l : column.bond_length) g.bond_length.push_back(l);
  const std::size_t broken_one = g.bond_count() - 1;  // bonds intact after the chip's break
  auto st = event_test::strengths<T>(g.bond_count(), T(1), T(1));
  st.normal[chip_bond] = st.shear[chip_bond] = T(1e-5);  // N; the cell's (1 N) hold to the cap
  test_options<T> o;  // stop_drop 0.2: the chip's break drops the force to zero
  o.max_strain = T(0.3);  // the cap 0.3 d = 1.63 r lies beyond delta + eps (d = 2 a + 2 r + delta = 5.43 r)
  event_options<T> ev;
  ev.moments = true;  // a chip on one bond without bending springs would roll: a mechanism at once
  const T inf = std::numeric_limits<T>::infinity();
  const T k = event_driven_test<T>(cell, material<T>{}, inf, o, tension_or_shear{}, ev).initial_stiffness();
  const T kc = event_driven_test<T>(column, material<T>{}, inf, o, tension_or_shear{}, ev).initial_stiffness();
  // The forces after the break are those of the cell alone, solved by a factor that has been
  // modified (the chip's bond, its platen contact) rather than fresh, against k from a fresh one:
  // a few hundred u at most on these stiffnesses (test_analytic.cpp's rel_tol argument); 1e4 u.
  const T tol = T(1e4) * std::numeric_limits<T>::epsilon();

  SECTION("eject (the default): the platen travels delta through empty space, then loads cell and column") {
    event_driven_test<T> t(g, material<T>{}, inf, o, tension_or_shear{}, ev);
    force_curve<T> curve;
    curve.every = 1;
    break_log<T> log;
    const auto res = t.run_detailed(st, observers(curve, log));
    CHECK(res.test.reason == stop_reason::displacement_cap);
    CHECK(res.test.bonds_broken == 1);
    REQUIRE(log.events.size() == 1);
    CHECK(log.events[0].bond == chip_bond);
    CHECK(log.events[0].mode == failure_mode::shear);  // as the geometry above says
    CHECK(res.stats.ejected == 1);  // the chip; the column on the bottom platen stays
    CHECK(res.test.stop_detail.empty());
    REQUIRE(res.test.diameter == Approx(2 * a + 2 * r + delta));
    // After the break the cell is unloaded again (linear): the platen meets its top face at
    // D = delta and the column at delta + eps; the force is k (D - delta) + kc (D - delta - eps)+,
    // up to the cap 0.3 d.
    const T cap = o.max_strain * res.test.diameter;
    auto expected = [&](T D) { return k * (D - delta) + kc * std::max(T(0), D - delta - eps); };
    REQUIRE(kc * (cap - delta - eps) > 10 * tol * expected(cap));  // a column ejected with the chip would show
    CHECK(res.test.final_displacement == Approx(cap));
    CHECK(res.test.final_force_top == Approx(expected(cap)).epsilon(tol));
    CHECK(res.test.peak_force == Approx(expected(cap)).epsilon(tol));
    // Between the break and D = delta nothing presses either platen (the cell carries nothing);
    // the state right after the break is one of those.
    bool zero_seen = false;
    for (const auto& p : curve.points) {
      if (p.bonds_intact == broken_one && p.displacement <= delta) {
        CHECK(p.force_top == T(0));
        CHECK(p.force_bottom == Approx(0).margin(k * r * tol));
        zero_seen = true;
      }
      if (p.displacement > delta * (T(1) + tol))
        CHECK(p.force_top == Approx(expected(p.displacement)).epsilon(tol).margin(k * r * tol));
    }
    CHECK(zero_seen);
  }
  SECTION("keep: the platen drives the loose chip beyond the free travel (its radius): a mechanism") {
    ev.loose = loose_piece_rule::keep;
    event_driven_test<T> t(g, material<T>{}, inf, o, tension_or_shear{}, ev);
    const auto res = t.run_detailed(st);
    CHECK(res.test.reason == stop_reason::mechanism);
    CHECK(res.test.bonds_broken == 1);
    CHECK(res.stats.ejected == 0);
    CHECK(res.test.peak_force < T(1e-4));  // N: the chip's bond's, not the cell's
    CHECK_THAT(res.stats.mechanism, Catch::Matchers::Contains("drives 1 sub-sphere (14)"));
    CHECK(res.test.stop_detail == res.stats.mechanism);  // what crush test prints
  }
}

TEMPLATE_TEST_CASE("broken bonds as contacts: a chip squeezed out between frictionless contacts is ejected",
                   "[event][mechanism]", float, double) {
  using T = TestType;
  const T r = T(3e-5), rho = T(0.5) * r, a = std::sqrt(T(2)) * r, theta = T(0.02);
  // The fcc cell and a chip of radius rho = r/2 bonded on top of the centre of its top face
  // (sphere 11), theta = 0.02 rad off the vertical: the top platen touches the chip alone, delta
  // above the face. Without friction (friction angle 0) the chip's bond breaks in shear once its
  // shear share sin(theta) of the platen force reaches its strength, in compression, so it stays
  // a closed contact. Held then by two frictionless springs whose normals are theta apart, the chip
  // is in equilibrium only with both unloaded (and the cell with it): its top must come down by
  // the platen's travel D_b = 0.02 r while its distance to sphere 11 stays, so it slides sideways
  // by about D_b / tan(theta) = r, twice the free travel (its radius rho): squeezed out, as the
  // paper's particle's two-sphere chip 112-322 was (event_driven.hpp, eject_squeezed).
  const auto cell = event_test::fcc_cell<T>(r);
  auto g = cell;
  REQUIRE(g.centres[11] == vec3<T>(a, a, 2 * a));
  g.centres.push_back(vec3<T>(a + (r + rho) * std::sin(theta), a, 2 * a + (r + rho) * std::cos(theta)));
  g.radii.push_back(rho);
  g.bonds.push_back({11, 14});  // the bonds stay sorted: no bond of 12 or 13 follows
  g.bond_length.push_back(r + rho);
  const std::size_t chip_bond = g.bond_count() - 1;
  const T delta = (r + rho) * std::cos(theta) + rho - r;  // the chip's top above the face
  material<T> m;
  m.friction_angle = T(0);
  test_options<T> o;
  o.max_strain = T(0.3);  // 0.3 d = 1.6 r, beyond delta = 0.5 r
  event_options<T> ev;
  ev.moments = true;
  ev.broken = broken_bond_rule::contact;
  const T inf = std::numeric_limits<T>::infinity();
  const T k_all = event_driven_test<T>(g, m, inf, o, tension_or_shear{}, ev).initial_stiffness();
  const T k = event_driven_test<T>(cell, m, inf, o, tension_or_shear{}, ev).initial_stiffness();
  // The chip's bond breaks at about D_b = 0.02 r: shear strength sin(theta) k_all D_b.
  auto st = event_test::strengths<T>(g.bond_count(), T(1), T(1));
  st.shear[chip_bond] = std::sin(theta) * k_all * T(0.02) * r;
  const T tol = T(1e4) * std::numeric_limits<T>::epsilon();  // as in the chip test above

  SECTION("eject (the default): the chip goes, the platen travels on to the cell and loads it") {
    event_driven_test<T> t(g, m, inf, o, tension_or_shear{}, ev);
    const auto res = t.run_detailed(st);
    INFO(res.test.stop_detail);
    CHECK(res.test.reason == stop_reason::displacement_cap);
    CHECK(res.test.bonds_broken == 1);
    CHECK(res.test.bonds_broken_shear == 1);
    CHECK(res.stats.ejected == 1);
    const T cap = o.max_strain * res.test.diameter;
    CHECK(res.test.final_displacement == Approx(cap));
    CHECK(res.test.final_force_top == Approx(k * (cap - delta)).epsilon(tol));
  }
  SECTION("keep: the test ends at the chip's break, a snap-through beyond the linear model") {
    ev.loose = loose_piece_rule::keep;
    event_driven_test<T> t(g, m, inf, o, tension_or_shear{}, ev);
    const auto res = t.run_detailed(st);
    CHECK(res.test.reason == stop_reason::mechanism);
    CHECK(res.test.bonds_broken == 0);  // the break is undone: the test ends before it
    CHECK(res.stats.ejected == 0);
    CHECK_THAT(res.test.stop_detail, Catch::Matchers::Contains("would move sub-sphere 14"));
    // Before the break the chip passes the platen force F = k_all D to sphere 11 through its bond
    // alone, so the bond carries -F e_z and its shear share is exactly F sin(theta): it breaks at
    // D = 0.02 r, at the peak F = k_all 0.02 r (a linear load path: rounding only).
    CHECK(res.test.peak_force == Approx(k_all * T(0.02) * r).epsilon(tol));
  }
}

namespace {
// The displacements and bond states an event-driven test ends in.
struct end_state {
  std::vector<vec3<double>> u;
  std::vector<std::uint8_t> intact;
  template <class S, class R>
  void on_end(const S& scene, const R&) {
    u = scene.particles().u;
    intact = scene.bond_intact_mask();
  }
};
}  // namespace

TEST_CASE("a group of breaks that ejects a piece and then ends the test as a mechanism is undone whole",
          "[event][mechanism]") {
  // The paper's particle (488 sub-spheres, 1449 bonds at f = 1.1), moments, strengths rectified
  // N(500, 700) kPa. In these two tests the last group of breaks cuts off a piece and takes it
  // out (eject_loose, or with broken bonds as contacts eject_squeezed after a runaway), and then
  // the re-solve runs away: the test ends before the group, so the ejection must be undone with
  // the breaks (restore_state). Found with event_driven.hpp instrumented to print each undone
  // ejection: over bond samples 1-99, 29 of the tests with bonds removed and 2 of the first 22
  // with bonds as contacts end this way; removed, sample 6, one break at D = 20.0 um ejects
  // one sub-sphere; as contacts, sample 3, one break at D = 18.0 um ejects one.
  // The reference is the same test stopped by max_steps at its last reported state (after_report
  // checks the step limit there): the same breaks, ejections, fragments and displacements.
  // (With the count of the undone ejection left in stats.ejected, the first CHECK fails.)
  auto g = yade_data::paper_particle<double>();
  REQUIRE(g.bond_count() == 1449);
  event_options<double> ev;
  ev.moments = true;
  std::uint64_t seed = 6;
  SECTION("bonds removed: the loose piece") {}
  SECTION("bonds as contacts: the squeezed piece") {
    ev.broken = broken_bond_rule::contact;
    seed = 3;
  }
  auto eng = make_stream(seed, 0);
  const rectified_normal<double> law(500e3, 700e3);
  const auto st = sample_bond_strengths(g, law, law, eng);
  test_options<double> o;
  o.max_strain = 0.3;
  end_state a, b;
  const auto full = event_driven_test<double>(g, material<double>{}, 1e12, o, tension_or_shear{}, ev).run_detailed(st, a);
  INFO(full.test.stop_detail);
  REQUIRE(full.test.reason == stop_reason::mechanism);
  o.max_steps = full.test.steps;
  const auto cut = event_driven_test<double>(g, material<double>{}, 1e12, o, tension_or_shear{}, ev).run_detailed(st, b);
  REQUIRE(cut.test.reason == stop_reason::step_limit);
  CHECK(full.stats.ejected == cut.stats.ejected);
  CHECK(full.stats.breaks == cut.stats.breaks);
  CHECK(full.test.bonds_broken == cut.test.bonds_broken);
  CHECK(full.test.bonds_broken_shear == cut.test.bonds_broken_shear);
  CHECK(full.test.fragments == cut.test.fragments);
  CHECK(full.test.largest_fragment_fraction == cut.test.largest_fragment_fraction);
  CHECK(full.test.peak_force == cut.test.peak_force);
  CHECK(a.intact == b.intact);
  CHECK(a.u == b.u);
}
