// Campaign results do not depend on the number of threads or the order of completion: test k
// draws only from streams of stream_seed(master, k) (docs/campaign.md, "Seeds and streams").
#include "campaign_fixtures.hpp"

#include <catch2/catch.hpp>

#include <set>

using namespace crush;

namespace {

template <class T>
campaign_result<T> run_in(const std::filesystem::path& dir, const particle_design<T>& design, std::size_t tests,
                          unsigned threads, std::uint64_t seed = 3) {
  campaign_options o;
  o.tests = tests;
  o.seed = seed;
  o.threads = threads;
  o.out = dir;
  return run_campaign(design, test::paper_law<T>(), test::fast_setup<T>(), o);
}

}  // namespace

TEST_CASE("threads: 1 and 2 threads give byte-identical results.csv", "[campaign][threads]") {
  test::scratch_dir one("t1"), two("t2");
  const auto design = particle_design<double>::from_grain(test::small60());
  const auto a = run_in(one.path, design, test::few_tests, 1);
  const auto b = run_in(two.path, design, test::few_tests, 2);
  REQUIRE(a.complete);
  REQUIRE(b.complete);
  REQUIRE(a.rows.size() == test::few_tests);
  const std::string ra = test::read_text(one / "results.csv"), rb = test::read_text(two / "results.csv");
  CHECK(ra == rb);                              // the final file is sorted by index
  CHECK(ra == test::sorted_by_index(ra));
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    CHECK(a.rows[k].index == k);
    CHECK(a.rows[k].same_result(b.rows[k]));
    CHECK(a.rows[k].seed == stream_seed(3, k));
  }
  CHECK(b.summary.threads == 2);
  // The Weibull summary is a function of the rows only.
  REQUIRE(a.summary.fit);
  CHECK(a.summary.fit->m == b.summary.fit->m);
  CHECK(a.summary.fit->sigma0 == b.summary.fit->sigma0);
  CHECK(test::read_text(one / "convergence.csv") == test::read_text(two / "convergence.csv"));
  CHECK(test::read_text(one / "survival.csv") == test::read_text(two / "survival.csv"));
  // Different tests differ: the streams are not shared.
  std::set<double> peaks;
  for (const auto& r : a.rows) peaks.insert(r.peak_force);
  CHECK(peaks.size() == a.rows.size());
}

TEST_CASE("threads: a new packing and a random orientation per test, 1 and 2 threads agree", "[campaign][threads]") {
  test::scratch_dir one("p1"), two("p2");
  auto design = test::packed60<double>();
  design.new_packing_per_test().random_orientation();
  const std::size_t n = test::few_tests / 2;
  const auto a = run_in(one.path, design, n, 1, 11);
  const auto b = run_in(two.path, design, n, 2, 11);
  CHECK(test::read_text(one / "results.csv") == test::read_text(two / "results.csv"));
  // Each test has its own packing: the bond counts are not all equal, and each is what the
  // test's own packing seed gives.
  std::set<std::size_t> bonds;
  for (const auto& r : a.rows) bonds.insert(r.bonds_initial);
  CHECK(bonds.size() > 1);
  for (const auto& r : b.rows) {
    packing_options<double> o = design.packing();
    o.seed = stream_seed(r.seed, 1);
    agglomerate<double> g = pack(sphere_shape<double>(0.3e-3), o).grain;
    detect_bonds(g, bond_rule<double>::interaction_factor(default_interaction_factor<double>));
    g = keep_largest_fragment(g);
    CHECK(g.bond_count() == r.bonds_initial);
    CHECK(g.size() == r.n_spheres);
  }
}

TEST_CASE("threads: a test's result depends on (master seed, index) only", "[campaign][threads]") {
  // Test 5 run alone on the calling thread equals test 5 of a campaign run on 2 threads, and a
  // campaign of a different length gives the same first tests.
  auto design = particle_design<double>::from_grain(test::small60());
  design.random_orientation();
  const campaign_runner<double, rectified_normal<double>> runner(design, test::paper_law<double>(),
                                                                 test::fast_setup<double>(), 3);
  campaign_options o;
  o.tests = 6;
  o.seed = 3;
  o.threads = 2;
  const auto r = run_campaign(design, test::paper_law<double>(), test::fast_setup<double>(), o);  // in memory
  REQUIRE(r.rows.size() == 6);
  CHECK(runner.run_one(5).same_result(r.rows[5]));
  o.tests = 3;
  const auto shorter = run_campaign(design, test::paper_law<double>(), test::fast_setup<double>(), o);
  for (std::size_t k = 0; k < 3; ++k) CHECK(shorter.rows[k].same_result(r.rows[k]));
  // Another master seed gives other tests.
  o.seed = 4;
  const auto other = run_campaign(design, test::paper_law<double>(), test::fast_setup<double>(), o);
  CHECK(other.rows[0].peak_force != r.rows[0].peak_force);
}

TEST_CASE("threads: float campaigns are reproducible too", "[campaign][threads]") {
  test::scratch_dir one("f1"), two("f2");
  const auto design = particle_design<float>::from_grain(test::small60<float>());
  const auto a = run_in(one.path, design, 4, 1);
  const auto b = run_in(two.path, design, 4, 2);
  CHECK(test::read_text(one / "results.csv") == test::read_text(two / "results.csv"));
  CHECK(a.rows.back().same_result(b.rows.back()));
}

TEST_CASE("threads: a failing test stops the campaign and keeps the finished ones", "[campaign][threads]") {
  test::scratch_dir dir("fail");
  auto design = particle_design<double>::from_grain(test::small60());
  design.random_orientation();  // the test is prepared (and refused) on a worker thread
  test_setup<double> s = test::fast_setup<double>();
  s.test.dt = 1e-3;  // far above the stability limit: every test is refused
  campaign_options o;
  o.tests = 4;
  o.threads = 2;
  o.out = dir.path;
  try {
    (void)run_campaign(design, test::paper_law<double>(), s, o);
    FAIL("expected a campaign_error");
  } catch (const campaign_error& e) {
    REQUIRE(e.index().has_value());
    CHECK(*e.index() < 4);
    CHECK_THAT(e.what(), Catch::Contains("failed") && Catch::Contains("stability limit"));
  }
  CHECK(std::filesystem::exists(dir / "results.csv"));
}
