// crush/io/text.hpp: shared pieces of the readers and writers: files opened with errors that name
// them, numbers written so that they read back exactly (max_digits10), strict token parsing.
#pragma once

#include <crush/core/error.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <concepts>
#include <cstdlib>
#include <fstream>
#include <ios>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>

namespace crush::io {

/// Opens `path` for writing (truncating), calls write(stream), and checks that it all went out.
template <class F>
void write_file(const std::string& path, F&& write, std::ios::openmode mode = std::ios::out) {
  std::ofstream out(path, mode | std::ios::trunc);
  if (!out) throw error(crush::detail::cat(path, ": cannot open file for writing"));
  write(out);
  out.flush();
  if (!out) throw error(crush::detail::cat(path, ": write error"));
}

/// Sets a stream to print T with enough digits to read it back exactly.
template <std::floating_point T>
void exact_precision(std::ostream& os) {
  os.precision(std::numeric_limits<T>::max_digits10);
}

namespace detail {

/// Parses a whole token as a number of type T; throws input_error at (line, column) otherwise.
template <std::floating_point T>
T parse_real(std::string_view token, const std::string& source, std::size_t line, std::size_t column) {
  const std::string buf(token);
  if (buf.empty()) throw input_error(source, line, column, "expected a number, got nothing");
  char* end = nullptr;
  errno = 0;
  const long double v = std::strtold(buf.c_str(), &end);
  if (end != buf.c_str() + buf.size()) throw input_error(source, line, column, crush::detail::cat("expected a number, got '", buf, "'"));
  if (errno == ERANGE || !std::isfinite(v)) throw input_error(source, line, column, crush::detail::cat("number out of range or not finite: '", buf, "'"));
  const T out = static_cast<T>(v);
  if (!std::isfinite(out)) throw input_error(source, line, column, crush::detail::cat("number '", buf, "' overflows the scalar type"));
  return out;
}

/// Parses a whole token as a non-negative integer (digits only).
inline std::uint64_t parse_index(std::string_view token, const std::string& source, std::size_t line, std::size_t column) {
  std::string_view s = token;
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  if (s.empty() || s.size() > 18) throw input_error(source, line, column, crush::detail::cat("expected a sub-sphere index (a non-negative integer), got '", token, "'"));
  std::uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') throw input_error(source, line, column, crush::detail::cat("expected a sub-sphere index (a non-negative integer), got '", token, "'"));
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return v;
}

}  // namespace detail
}  // namespace crush::io
