// Resuming a campaign: an interrupted campaign resumed gives the results of an uninterrupted one;
// a half-written last line is cut off; other parameters are refused with the parameter named.
#include "campaign_fixtures.hpp"

#include <catch2/catch.hpp>

using namespace crush;

namespace {

campaign_options options_for(const std::filesystem::path& dir, std::size_t tests, unsigned threads = 2) {
  campaign_options o;
  o.tests = tests;
  o.seed = 5;
  o.threads = threads;
  o.out = dir;
  return o;
}

campaign_result<double> run(const campaign_options& o, const test_setup<double>& s = test::fast_setup<double>()) {
  return run_campaign(particle_design<double>::from_grain(test::small60()), test::paper_law<double>(), s, o);
}

// Stops the campaign at once (tests in flight abandoned) after `after` results: a simulated kill.
struct kill_after {
  std::atomic<bool>* flag;
  std::size_t after;
  std::size_t seen = 0;
  void on_result(const campaign_row<double>&, const campaign_progress&) {
    if (++seen >= after) flag->store(true);
  }
};

}  // namespace

TEST_CASE("resume: an interrupted campaign resumed equals an uninterrupted one", "[campaign][resume]") {
  const std::size_t n = test::few_tests;
  test::scratch_dir whole("whole"), parts("parts");
  const auto ref = run(options_for(whole.path, n));
  REQUIRE(ref.complete);
  const std::string expected = test::read_text(whole / "results.csv");

  SECTION("stopped after a number of tests (max_new_tests), then resumed") {
    auto o = options_for(parts.path, n);
    o.max_new_tests = n / 3;
    const auto first = run(o);
    CHECK(first.new_tests == n / 3);
    CHECK_FALSE(first.complete);
    CHECK(first.interrupted);
    o.max_new_tests = 0;
    o.resume = true;
    const auto second = run(o);
    CHECK(second.resume.resumed);
    CHECK(second.resume.rows_loaded == n / 3);
    CHECK(second.new_tests == n - n / 3);
    CHECK(second.complete);
    CHECK(test::read_text(parts / "results.csv") == expected);
    CHECK(test::read_text(parts / "convergence.csv") == test::read_text(whole / "convergence.csv"));
  }
  SECTION("abandoned in flight by the interrupt flag, then resumed") {
    std::atomic<bool> stop{false};
    auto o = options_for(parts.path, n);
    o.interrupt = &stop;
    o.poll_period = std::chrono::milliseconds(1);
    kill_after k{&stop, 2};
    const auto first = run_campaign(particle_design<double>::from_grain(test::small60()), test::paper_law<double>(),
                                    test::fast_setup<double>(), o, k);
    CHECK(first.interrupted);
    CHECK(first.new_tests >= 2);
    CHECK(first.new_tests < n);
    for (const auto& r : first.rows) CHECK(r.same_result(ref.rows[r.index]));  // no abandoned test was kept
    o.interrupt = nullptr;
    o.resume = true;
    const auto second = run(o, test::fast_setup<double>());
    CHECK(second.resume.rows_loaded == first.new_tests);
    CHECK(test::read_text(parts / "results.csv") == expected);
  }
  SECTION("a half-written last line is cut off and its test run again") {
    auto o = options_for(parts.path, n);
    o.max_new_tests = 3;
    (void)run(o);
    std::string text = test::read_text(parts / "results.csv");
    REQUIRE(text.back() == '\n');
    text.resize(text.size() - 20);  // the last row loses its end: the kill came while it was written
    test::write_text(parts / "results.csv", text);
    o.max_new_tests = 0;
    o.resume = true;
    const auto second = run(o);
    CHECK(second.resume.rows_loaded == 2);
    CHECK_FALSE(second.resume.discarded_line.empty());
    CHECK(second.new_tests == n - 2);
    CHECK(test::read_text(parts / "results.csv") == expected);
  }
  SECTION("resuming a finished campaign runs nothing and keeps the file") {
    auto o = options_for(whole.path, n);
    o.resume = true;
    const auto again = run(o);
    CHECK(again.new_tests == 0);
    CHECK(again.complete);
    CHECK(test::read_text(whole / "results.csv") == expected);
  }
  SECTION("raising the number of tests extends the campaign with the same first tests") {
    auto o = options_for(whole.path, n + 2, 1);
    o.resume = true;
    const auto more = run(o);
    CHECK(more.new_tests == 2);
    CHECK(test::read_text(whole / "results.csv").substr(0, expected.size()) == expected);
  }
  SECTION("an observer's stop lets the tests in flight finish and keeps them") {
    struct stop_at_two {
      std::size_t seen = 0;
      control on_result(const campaign_row<double>&) { return ++seen >= 2 ? control::stop : control::proceed; }
    } obs;
    auto o = options_for(parts.path, n);
    const auto first = run_campaign(particle_design<double>::from_grain(test::small60()), test::paper_law<double>(),
                                    test::fast_setup<double>(), o, obs);
    CHECK(first.new_tests >= 2);  // and the tests in flight when the stop came finished and were kept:
    for (const auto& r : first.rows) CHECK(r.same_result(ref.rows[r.index]));
    o.resume = true;
    (void)run(o);
    CHECK(test::read_text(parts / "results.csv") == expected);
  }
}

TEST_CASE("resume: other parameters, or a directory that is not a campaign, are refused", "[campaign][resume]") {
  test::scratch_dir dir("mismatch");
  auto o = options_for(dir.path, 2);
  (void)run(o);
  const std::string before = test::read_text(dir / "results.csv");

  SECTION("an existing campaign without resume") {
    CHECK_THROWS_WITH(run(o), Catch::Contains("already holds a campaign") && Catch::Contains("2 results") &&
                                  Catch::Contains("resume"));
  }
  SECTION("another platen speed") {
    o.resume = true;
    test_setup<double> s = test::fast_setup<double>();
    s.test.velocity = 0.04;
    try {
      (void)run(o, s);
      FAIL("expected campaign_mismatch");
    } catch (const campaign_mismatch& e) {
      CHECK(e.key() == "setup.velocity");
      CHECK(e.stored() == "0.05");
      CHECK(e.given() == "0.04");
      CHECK_THAT(e.what(), Catch::Contains("'setup.velocity'") && Catch::Contains("0.05") && Catch::Contains("0.04"));
    }
  }
  SECTION("another master seed") {
    o.resume = true;
    o.seed = 6;
    CHECK_THROWS_AS(run(o), campaign_mismatch);
    CHECK_THROWS_WITH(run(o), Catch::Contains("'seed'"));
  }
  SECTION("another strength law, another grain") {
    o.resume = true;
    CHECK_THROWS_WITH(run_campaign(particle_design<double>::from_grain(test::small60()),
                                   rectified_normal<double>(500e3, 600e3), test::fast_setup<double>(), o),
                      Catch::Contains("'strength.sigma'"));
    agglomerate<double> g = test::small60();
    g.radii[0] *= 1.01;
    CHECK_THROWS_WITH(run_campaign(particle_design<double>::from_grain(g), test::paper_law<double>(),
                                   test::fast_setup<double>(), o),
                      Catch::Contains("'design.fingerprint'"));
    CHECK_THROWS_WITH(run_campaign(particle_design<float>::from_grain(test::small60<float>()),
                                   test::paper_law<float>(), test::fast_setup<float>(), o),
                      Catch::Contains("'scalar'") && Catch::Contains("double") && Catch::Contains("float"));
  }
  SECTION("a row made with another master seed") {
    std::string text = before;
    const std::size_t p = text.find('\n') + 1;        // first row: index,seed,...
    const std::size_t q = text.find(',', p) + 1;
    text.replace(q, text.find(',', q) - q, "12345");
    test::write_text(dir / "results.csv", text);
    o.resume = true;
    CHECK_THROWS_AS(run(o), input_error);
    CHECK_THROWS_WITH(run(o), Catch::Contains("results.csv:2") && Catch::Contains("seed 12345"));
  }
  SECTION("results without campaign.json") {
    std::filesystem::remove(dir / "campaign.json");
    o.resume = true;
    CHECK_THROWS_WITH(run(o), Catch::Contains("no campaign.json"));
    CHECK(test::read_text(dir / "results.csv") == before);  // nothing is overwritten
  }
  SECTION("a results.csv with another header") {
    test::write_text(dir / "results.csv", "index,strength\n0,1\n");
    o.resume = true;
    CHECK_THROWS_WITH(run(o), Catch::Contains("results.csv:1") && Catch::Contains("unexpected header"));
  }
  SECTION("a damaged row in the middle") {
    std::string text = before;
    text.insert(text.find('\n') + 1, "0,1,2\n");
    test::write_text(dir / "results.csv", text);
    o.resume = true;
    CHECK_THROWS_WITH(run(o), Catch::Contains("results.csv:2") && Catch::Contains("3 fields, expected 15"));
  }
  SECTION("a directory in use by another campaign") {
    o.resume = true;
    const result_store<double> holder(dir.path, describe_campaign(particle_design<double>::from_grain(test::small60()),
                                                                  test::paper_law<double>(), test::fast_setup<double>(), o),
                                      {}, true, o.seed);
    CHECK_THROWS_WITH(run(o), Catch::Contains("in use by another running campaign"));
  }
}

TEST_CASE("resume: a missing or half-written header is rewritten when no row was written", "[campaign][resume]") {
  test::scratch_dir dir("header");
  auto o = options_for(dir.path, 2, 1);
  o.max_new_tests = 1;
  (void)run(o);
  test::write_text(dir / "results.csv", "index,seed,peak_fo");
  o.max_new_tests = 0;
  o.resume = true;
  const auto r = run(o);
  CHECK(r.new_tests == 2);
  CHECK(r.complete);
}
