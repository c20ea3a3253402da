// Tests of crush/core/random.hpp: reproducible streams and the (0,1) uniform variate.
#include <crush/core/random.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <vector>

TEST_CASE("splitmix64 reproduces the reference sequence", "[core][random]") {
  // Reference values of SplitMix64 seeded with 1234567 (Vigna's splitmix64.c, first outputs).
  std::uint64_t state = 1234567;
  CHECK(crush::splitmix64(state) == 6457827717110365317ULL);
  CHECK(crush::splitmix64(state) == 3203168211198807973ULL);
  CHECK(crush::splitmix64(state) == 9817491932198370423ULL);
}

TEST_CASE("stream seeds depend on (master, index) only and do not collide", "[core][random]") {
  CHECK(crush::stream_seed(1, 0) == crush::stream_seed(1, 0));
  CHECK(crush::stream_seed(1, 0) != crush::stream_seed(1, 1));
  CHECK(crush::stream_seed(1, 5) != crush::stream_seed(2, 5));
  std::set<std::uint64_t> seeds;
  for (std::uint64_t master = 0; master < 20; ++master)
    for (std::uint64_t k = 0; k < 5000; ++k) seeds.insert(crush::stream_seed(master, k));
  CHECK(seeds.size() == 20u * 5000u);
  auto a = crush::make_stream(9, 3);
  auto b = crush::make_stream(9, 3);
  for (int i = 0; i < 100; ++i) REQUIRE(a() == b());
}

TEMPLATE_TEST_CASE("uniform01 lies strictly inside (0,1) and is uniform", "[core][random]", float,
                   double, long double) {
  auto g = crush::make_stream(2026, 0);
  const int n = 200000;
  std::vector<int> bins(20, 0);
  TestType sum = 0;
  for (int i = 0; i < n; ++i) {
    const TestType u = crush::uniform01<TestType>(g);
    REQUIRE(u > TestType(0));
    REQUIRE(u < TestType(1));
    sum += u;
    ++bins[static_cast<std::size_t>(u * 20)];
  }
  // Mean of n uniforms: sd = sqrt(1/12/n) = 6.45e-4; 5 sd leaves a 6e-7 false-alarm chance.
  CHECK(std::abs(static_cast<double>(sum) / n - 0.5) < 5 * std::sqrt(1.0 / 12 / n));
  // Chi-square with 19 degrees of freedom: P(chi2 > 43.8) = 0.001.
  double chi2 = 0;
  const double expected = n / 20.0;
  for (int c : bins) chi2 += (c - expected) * (c - expected) / expected;
  CHECK(chi2 < 43.8);
}

TEST_CASE("uniform01 extremes stay inside (0,1)", "[core][random]") {
  struct fixed_engine {
    using result_type = std::uint64_t;
    std::uint64_t value;
    static constexpr result_type min() { return 0; }
    static constexpr result_type max() { return ~std::uint64_t{0}; }
    result_type operator()() { return value; }
  };
  for (std::uint64_t v : {std::uint64_t{0}, ~std::uint64_t{0}}) {
    fixed_engine e{v};
    CHECK(crush::uniform01<float>(e) > 0.0f);
    CHECK(crush::uniform01<float>(e) < 1.0f);
    CHECK(crush::uniform01<double>(e) > 0.0);
    CHECK(crush::uniform01<double>(e) < 1.0);
    CHECK(crush::uniform01<long double>(e) > 0.0L);
    CHECK(crush::uniform01<long double>(e) < 1.0L);
  }
}
