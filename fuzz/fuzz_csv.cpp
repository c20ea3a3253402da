// fuzz/fuzz_csv.cpp: the strict CSV reader (crush/io/csv.hpp) on arbitrary bytes, with every
// header mode, then every field read as double, float and long double. Contract: the reader
// returns rows as wide as the first one, with 1-based positions, or throws crush::input_error
// whose message starts with the source name; number() accepts or throws input_error.
#include "fuzz_common.hpp"

#include <crush/io/csv.hpp>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

namespace {

template <class T>
void read_numbers(const crush::io::csv_table& t) {
  for (const auto& row : t.rows)
    for (std::size_t c = 0; c < row.size() + 1; ++c) {  // one past the end: an input_error
      try {
        (void)t.number<T>(row, c);
      } catch (const crush::input_error& e) {
        crush::fuzz::require(std::string(e.what()).rfind("fuzz.csv", 0) == 0, "number(): message without the source");
      }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (auto mode : {crush::io::csv_header::detect, crush::io::csv_header::present, crush::io::csv_header::absent}) {
    std::istringstream in(text);
    crush::io::csv_table t;
    try {
      t = crush::io::read_csv(in, "fuzz.csv", mode);
    } catch (const crush::input_error& e) {
      crush::fuzz::require(std::string(e.what()).rfind("fuzz.csv", 0) == 0, "read_csv: message without the source");
      continue;
    }
    const std::size_t width = t.header.empty() ? (t.rows.empty() ? 0 : t.rows.front().size()) : t.header.size();
    for (const auto& row : t.rows) {
      crush::fuzz::require(row.size() == width && !row.empty(), "read_csv: a row of another width");
      for (const auto& f : row) crush::fuzz::require(f.line >= 1 && f.column >= 1, "read_csv: a field without position");
    }
    if (mode == crush::io::csv_header::absent) crush::fuzz::require(t.header.empty(), "read_csv: header despite absent");
    for (const auto& h : t.header) crush::fuzz::require(t.has_column(h), "read_csv: header column not found");
    read_numbers<double>(t);
    read_numbers<float>(t);
    read_numbers<long double>(t);
  }
  return 0;
}
