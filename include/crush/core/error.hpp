// crush/core/error.hpp: the exception hierarchy and the helpers that validate user input.
// Every message names the offending parameter and its value ("radius must be > 0, got -3e-05 m").
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace crush {

/// Base of every exception thrown by crush.
class error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A parameter or argument outside its domain (negative radius, NaN, empty sample...).
class invalid_argument : public error {
 public:
  using error::error;
};

/// Malformed input data: a file or a stream. Carries where the problem is.
class input_error : public error {
 public:
  /// Error at `line`:`column` (1-based, 0 if unknown) of `source` (a file name; empty prints
  /// "<input>"); the message is prefixed with "source:line:column: ".
  input_error(std::string source, std::size_t line, std::size_t column, const std::string& what)
      : error(where(source, line, column) + what),
        source_(std::move(source)),
        line_(line),
        column_(column) {}
  /// Error with no known location: source() is empty, line() and column() are 0.
  explicit input_error(const std::string& what) : error(what) {}

  /// File name or stream label given at construction; empty if unknown.
  const std::string& source() const noexcept { return source_; }
  std::size_t line() const noexcept { return line_; }      ///< 1-based, 0 if unknown
  std::size_t column() const noexcept { return column_; }  ///< 1-based, 0 if unknown

 private:
  static std::string where(const std::string& source, std::size_t line, std::size_t column) {
    // ostringstream rather than string operator+: GCC 12 warns falsely (-Wrestrict) on the latter.
    std::ostringstream os;
    os << (source.empty() ? std::string("<input>") : source);
    if (line > 0) os << ':' << line;
    if (column > 0) os << ':' << column;
    os << ": ";
    return os.str();
  }
  std::string source_;
  std::size_t line_ = 0;
  std::size_t column_ = 0;
};

/// A computation that cannot give a trustworthy number (no convergence, non-finite result).
class numerical_error : public error {
 public:
  using error::error;
};

/// The bonded network cannot carry load: its stiffness matrix is singular (a mechanism).
class mechanism_error : public numerical_error {
 public:
  using numerical_error::numerical_error;
};

namespace detail {

/// Formats a number with enough digits to be recognised ("-3e-05", "0.25", "nan").
template <class T>
std::string format_value(T value) {
  std::ostringstream os;
  if constexpr (std::is_floating_point_v<T>) {
    os.precision(std::numeric_limits<double>::max_digits10 - 8);  // 9 significant digits
    os << static_cast<double>(value);
  } else {
    os << value;
  }
  return os.str();
}

/// Concatenates its arguments with operator<< (numbers formatted by format_value).
template <class... Args>
std::string cat(const Args&... args) {
  std::ostringstream os;
  auto put = [&os](const auto& a) {
    using A = std::decay_t<decltype(a)>;
    if constexpr (std::is_floating_point_v<A>)
      os << format_value(a);
    else
      os << a;
  };
  (put(args), ...);
  return os.str();
}

}  // namespace detail

/// Throws invalid_argument unless `value` is finite. `unit` may be empty.
template <class T>
void require_finite(std::string_view name, T value, std::string_view unit = {}) {
  if (!std::isfinite(value))
    throw invalid_argument(detail::cat(name, " must be finite, got ", value,
                                       unit.empty() ? "" : " ", unit));
}

/// Throws invalid_argument unless `value` is finite and > 0.
template <class T>
void require_positive(std::string_view name, T value, std::string_view unit = {}) {
  if (!(std::isfinite(value) && value > T(0)))
    throw invalid_argument(detail::cat(name, " must be finite and > 0, got ", value,
                                       unit.empty() ? "" : " ", unit));
}

/// Throws invalid_argument unless `value` is finite and >= 0.
template <class T>
void require_non_negative(std::string_view name, T value, std::string_view unit = {}) {
  if (!(std::isfinite(value) && value >= T(0)))
    throw invalid_argument(detail::cat(name, " must be finite and >= 0, got ", value,
                                       unit.empty() ? "" : " ", unit));
}

/// Throws invalid_argument unless lo <= value <= hi (and value is not NaN).
template <class T>
void require_in_range(std::string_view name, T value, T lo, T hi, std::string_view unit = {}) {
  if (!(value >= lo && value <= hi))
    throw invalid_argument(detail::cat(name, " must be in [", lo, ", ", hi, "], got ", value,
                                       unit.empty() ? "" : " ", unit));
}

}  // namespace crush
