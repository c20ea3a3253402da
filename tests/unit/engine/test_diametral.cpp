// The diametral fixture: result bookkeeping, stop rules, observers, determinism, float vs double.
#include "engine_fixtures.hpp"

#include <crush/fixture/configured_test.hpp>
#include <crush/fixture/diametral_test.hpp>

#include <catch2/catch.hpp>

using namespace crush;

namespace {
template <class T>
using block_scene = scene<T, yade_features, yade_cohesive<T>, tension_or_shear>;

template <class T>
test_options<T> fast_options() {
  test_options<T> o;
  o.velocity = T(0.05);   // fast: a few thousand steps for these small grains
  o.max_strain = T(0.05);
  return o;
}

struct stop_after {
  std::uint64_t n;
  control on_step(const step_info<double>& s) { return s.step + 1 >= n ? control::stop : control::proceed; }
};
}  // namespace

TEST_CASE("results are consistent and deterministic", "[engine][diametral]") {
  const double r = 3e-5;
  const auto g = test::cubic_block<double>(4, 4, 4, r);
  diametral_test<block_scene<double>> t(g, {}, fast_options<double>());
  const auto st = test::uniform_strengths(g.bond_count(), 2e-4, 2e-4);
  break_log<double> log;
  const auto a = t.run(st, observers(log));
  const auto b = t.run(st);
  CHECK(a.peak_force == b.peak_force);  // bit for bit: no hidden state between runs
  CHECK(a.steps == b.steps);
  CHECK(a.bonds_broken == b.bonds_broken);
  CHECK(a.sigma == Approx(a.peak_force / (a.diameter * a.diameter)));
  CHECK(a.diameter == Approx(8 * r));  // the platen gap of a 4-sphere-high block
  CHECK(a.bonds_broken == a.bonds_broken_tension + a.bonds_broken_shear);
  CHECK(log.events.size() == a.bonds_broken);
  CHECK(a.peak_force > 0);
  CHECK(a.displacement_at_peak > 0);
  CHECK(a.fragments >= 1);
  CHECK(a.largest_fragment_fraction > 0);
  CHECK(a.largest_fragment_fraction <= 1);
}

TEST_CASE("stop rules: displacement cap, step limit, observer, load path", "[engine][diametral]") {
  const auto g = test::cubic_block<double>(3, 3, 3, 3e-5);
  auto o = fast_options<double>();
  o.stop_drop = 0;
  diametral_test<block_scene<double>> capped(g, {}, o);
  const auto res = capped.run(test::uniform_strengths(g.bond_count(), 1.0, 1.0));
  CHECK(res.reason == stop_reason::displacement_cap);
  CHECK(res.final_displacement >= o.max_strain * res.diameter);
  CHECK(res.final_displacement < o.max_strain * res.diameter + 2 * o.velocity * res.dt);

  o.max_steps = 100;
  diametral_test<block_scene<double>> limited(g, {}, o);
  CHECK(limited.run(test::uniform_strengths(g.bond_count(), 1.0, 1.0)).reason == stop_reason::step_limit);
  CHECK(limited.run(test::uniform_strengths(g.bond_count(), 1.0, 1.0)).steps == 100);

  stop_after obs{37};
  const auto stopped = capped.run(test::uniform_strengths(g.bond_count(), 1.0, 1.0), obs);
  CHECK(stopped.reason == stop_reason::observer);
  CHECK(stopped.steps == 37);

  // A random grain with weak bonds falls apart: the force drops and the run ends before the cap.
  const auto grain = test::small_grain<double>();
  auto w = fast_options<double>();
  w.stop_drop = 0.2;
  diametral_test<block_scene<double>> weak(grain, {}, w);
  const auto broken = weak.run(test::uniform_strengths(grain.bond_count(), 2e-6, 2e-6));
  CHECK(broken.reason == stop_reason::load_path_lost);
  CHECK(broken.bonds_broken > 0);
  CHECK(broken.final_displacement < w.max_strain * broken.diameter);
}

TEST_CASE("float against double on the same elastic test", "[engine][diametral][float]") {
  // Unbreakable bonds, the same grain: the force curves agree to the resolution of float. The
  // forces come from overlaps of ~1e-7 m resolved on displacements of ~1e-6 m (float eps 6e-8:
  // 6e-14 m, 6e-7 of the overlap) over ~2000 steps of random-walk roundoff: a few 1e-5 relative.
  const auto gd = test::cubic_block<double>(3, 3, 3, 3e-5);
  const auto gf = test::cubic_block<float>(3, 3, 3, 3e-5f);
  auto od = fast_options<double>();
  auto of = fast_options<float>();
  od.stop_drop = 0;
  of.stop_drop = 0;
  diametral_test<block_scene<double>> td(gd, {}, od);
  diametral_test<block_scene<float>> tf(gf, {}, of);
  force_curve<double> cd;
  force_curve<float> cf;
  cd.every = cf.every = 10;
  const auto rd = td.run(test::uniform_strengths(gd.bond_count(), 1.0, 1.0), observers(cd));
  const auto rf = tf.run(test::uniform_strengths(gf.bond_count(), 1.0f, 1.0f), observers(cf));
  REQUIRE(cd.points.size() == cf.points.size());
  double worst = 0;
  for (std::size_t k = 0; k < cd.points.size(); ++k)
    worst = std::max(worst, std::abs(cd.points[k].force_top - double(cf.points[k].force_top)) / rd.peak_force);
  CHECK(worst < 1e-3);
  CHECK(double(rf.peak_force) == Approx(rd.peak_force).epsilon(1e-3));
  INFO("float vs double worst force deviation: " << worst);
}

TEST_CASE("configured_test runs every integrator and criterion", "[engine][diametral]") {
  const auto g = test::cubic_block<double>(3, 3, 3, 3e-5);
  for (auto integ : {integrator_kind::leapfrog, integrator_kind::verlet, integrator_kind::euler})
    for (auto rule : {failure_rule::tension_or_shear, failure_rule::tension_and_shear, failure_rule::linear_interaction_sum})
      for (bool moments : {false, true}) {
        test_setup<double> s;
        s.integrator = integ;
        s.failure = rule;
        s.moments = moments;
        s.test = fast_options<double>();
        const configured_test<double> t(g, s);
        const auto res = t.run(test::uniform_strengths(g.bond_count(), 5e-4, 5e-4));
        CHECK(res.peak_force > 0);
        CHECK(std::isfinite(res.sigma));
      }
}

TEST_CASE("fragment_statistics: count, largest mass fraction, labels, largest label", "[engine][diametral]") {
  // Six sub-spheres in a row, bonds 0-1, 1-2, 2-3, 3-4, 4-5; masses ~ r^3.
  agglomerate<double> g;
  g.radii = {1, 1, 2, 1, 1, 2};
  for (std::size_t s = 0; s < g.radii.size(); ++s) g.centres.push_back({3.0 * static_cast<double>(s), 0, 0});
  for (std::uint32_t s = 0; s + 1 < 6; ++s) g.bonds.push_back({s, s + 1});
  std::vector<std::uint32_t> label;
  std::uint32_t main = 99;
  SECTION("three fragments, the heaviest in the middle") {
    // 1-2 and 4-5 broken: {0,1} mass 2, {2,3,4} mass 10, {5} mass 8, of 20.
    const auto [count, largest] = fragment_statistics(g, {1, 0, 1, 1, 0}, &label, &main);
    CHECK(count == 3);
    CHECK(largest == 0.5);
    CHECK(label == std::vector<std::uint32_t>{0, 0, 2, 2, 2, 5});  // the smallest index of each fragment
    CHECK(main == 2);
  }
  SECTION("equal masses: the first fragment in label order") {
    g.radii = {1, 1, 1, 1, 1, 1};
    const auto [count, largest] = fragment_statistics(g, {1, 0, 1, 0, 0}, &label, &main);  // {0,1} {2,3} {4} {5}
    CHECK(count == 4);
    CHECK(largest == Approx(1.0 / 3.0));
    CHECK(main == 0);
  }
  SECTION("all intact: one fragment holding everything") {
    const auto [count, largest] = fragment_statistics(g, {1, 1, 1, 1, 1}, nullptr, &main);
    CHECK(count == 1);
    CHECK(largest == 1.0);
    CHECK(main == 0);
  }
}
