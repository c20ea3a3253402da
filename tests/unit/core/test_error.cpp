// Tests of crush/core/error.hpp: messages name the parameter and its value.
#include <crush/core/error.hpp>

#include <catch2/catch.hpp>

#include <limits>

using Catch::Matchers::Contains;

TEST_CASE("validation helpers name the parameter, the value and the unit", "[core][error]") {
  CHECK_THROWS_WITH(crush::require_positive("sub-sphere radius", -3e-5, "m"),
                    "sub-sphere radius must be finite and > 0, got -3e-05 m");
  CHECK_THROWS_AS(crush::require_positive("x", 0.0), crush::invalid_argument);
  CHECK_THROWS_WITH(crush::require_finite("mean", std::numeric_limits<double>::quiet_NaN(), "Pa"),
                    Contains("mean must be finite, got nan Pa"));
  CHECK_THROWS_WITH(crush::require_in_range("confidence", 1.5, 0.0, 1.0),
                    "confidence must be in [0, 1], got 1.5");
  CHECK_THROWS_WITH(crush::require_non_negative("damping", -0.1f), Contains("got -0.1"));
  CHECK_NOTHROW(crush::require_positive("x", 1e-300));
  CHECK_NOTHROW(crush::require_non_negative("x", 0.0));
}

TEST_CASE("input_error carries file, line and column", "[core][error]") {
  const crush::input_error e("spheres.csv", 12, 3, "expected a number, got 'abc'");
  CHECK(std::string(e.what()) == "spheres.csv:12:3: expected a number, got 'abc'");
  CHECK(e.line() == 12);
  CHECK(e.column() == 3);
  CHECK(e.source() == "spheres.csv");
  const crush::input_error all("", 0, 0, "empty file");
  CHECK(std::string(all.what()) == "<input>: empty file");
}

TEST_CASE("every crush exception is a crush::error", "[core][error]") {
  CHECK_THROWS_AS(throw crush::mechanism_error("singular"), crush::numerical_error);
  CHECK_THROWS_AS(throw crush::mechanism_error("singular"), crush::error);
  CHECK_THROWS_AS(throw crush::invalid_argument("x"), std::runtime_error);
}
