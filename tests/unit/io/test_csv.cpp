// Tests of crush/io/csv.hpp: parsing, header detection, and errors that say where.
#include <crush/io/csv.hpp>

#include <catch2/catch.hpp>

#include <sstream>

using Catch::Matchers::Contains;

namespace {
crush::io::csv_table parse(const std::string& text,
                           crush::io::csv_header h = crush::io::csv_header::detect) {
  std::istringstream in(text);
  return crush::io::read_csv(in, "t.csv", h);
}
}  // namespace

TEST_CASE("csv: header detection, comments, blank lines, CRLF and quotes", "[io][csv]") {
  const auto t = parse("# a comment\r\nx,y, \"z, quoted\"\r\n\r\n1,2,3\r\n4,5e-3,\"6\"\r\n");
  REQUIRE(t.header == std::vector<std::string>{"x", "y", "z, quoted"});
  REQUIRE(t.rows.size() == 2);
  CHECK(t.numbers<double>(t.column_index("y")) == std::vector<double>{2.0, 5e-3});
  CHECK(t.numbers<double>(2) == std::vector<double>{3.0, 6.0});
  CHECK(t.rows[1][1].line == 5);
  CHECK(t.rows[1][1].column == 3);
}

TEST_CASE("csv: a file of plain numbers has no header", "[io][csv]") {
  const auto t = parse("1.5\n2.5\n  3.5  \n");
  CHECK(t.header.empty());
  CHECK(t.numbers<float>(0) == std::vector<float>{1.5f, 2.5f, 3.5f});
  CHECK(t.numbers<long double>(0)[2] == 3.5L);
}

TEST_CASE("csv: errors name file, line and column", "[io][csv]") {
  const auto t = parse("a,b\n1,2\n3,abc\n");
  CHECK_THROWS_WITH(t.numbers<double>(1), "t.csv:3:3: expected a number, got 'abc'");
  CHECK_THROWS_WITH(t.column_index("c"), Contains("no column 'c' (columns: a, b)"));
  CHECK_THROWS_WITH(parse("a,b\n1,2\n3\n"), "t.csv:3: expected 2 fields (as in the first row), got 1");
  CHECK_THROWS_WITH(parse("a,\"b\n"), Contains("t.csv:1:3: unterminated quoted field"));
  CHECK_THROWS_WITH(parse("a\n1e999999\n").numbers<double>(0), Contains("out of range"));
  CHECK_THROWS_WITH(parse("a\n1e300\n").numbers<float>(0), Contains("overflows"));
  CHECK_THROWS_WITH(parse("a\n\"\"\n").numbers<double>(0), Contains("empty field"));
  CHECK_THROWS_AS(crush::io::read_csv_file("/nonexistent/x.csv"), crush::input_error);
}

TEST_CASE("csv: non-finite numbers are read as written (validation is the caller's)", "[io][csv]") {
  const auto t = parse("x\nnan\ninf\n-1\n");
  const auto v = t.numbers<double>(0);
  CHECK(std::isnan(v[0]));
  CHECK(std::isinf(v[1]));
  CHECK(v[2] == -1.0);
}

TEST_CASE("csv: forced header modes", "[io][csv]") {
  CHECK(parse("1,2\n3,4\n", crush::io::csv_header::present).header.size() == 2);
  CHECK(parse("a,b\n", crush::io::csv_header::absent).rows.size() == 1);
}

TEST_CASE("csv: underflow to zero is an error, not a silent 0", "[io][csv]") {
  CHECK_THROWS_WITH(parse("a\n1e-60\n").numbers<float>(0), Contains("underflows"));
  CHECK(parse("a\n1e-300\n").numbers<double>(0)[0] == 1e-300);
  CHECK(parse("a\n0\n").numbers<float>(0)[0] == 0.0f);
}
