// crush/io/csv.hpp: a small, strict CSV reader (RFC 4180 subset: comma separated, optional
// double-quoted fields, '#' comment lines) whose errors name the source, line and column.
#pragma once

#include <crush/core/error.hpp>

#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <fstream>
#include <istream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace crush::io {

/// One parsed CSV file: an optional header row and the data rows, each field with its position.
struct csv_table {
  /// One field of a row, as read, and where it starts in the file.
  struct field {
    std::string text;        ///< content without enclosing quotes ("" read as "); unquoted fields are not trimmed
    std::size_t line = 0;    ///< 1-based line of the file
    std::size_t column = 0;  ///< 1-based character column where the field starts
  };
  std::string source;                  ///< file name (or "<stdin>") for messages
  std::vector<std::string> header;     ///< empty when the file has no header row
  std::vector<std::vector<field>> rows;  ///< data rows (header, blank and '#' lines excluded), equal widths

  /// Index of the named header column; throws input_error listing the columns there are.
  std::size_t column_index(std::string_view name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return c;
    std::string have;
    for (const auto& h : header) have += (have.empty() ? "" : ", ") + h;
    throw input_error(source, 1, 0,
                      crush::detail::cat("no column '", name, "' (columns: ", have.empty() ? "none" : have, ")"));
  }

  /// Whether the header has a column named `name` (always false without a header).
  bool has_column(std::string_view name) const {
    for (const auto& h : header)
      if (h == name) return true;
    return false;
  }

  /// Column c of every row as numbers of type T; errors name line and column.
  template <std::floating_point T>
  std::vector<T> numbers(std::size_t c) const {
    std::vector<T> out;
    out.reserve(rows.size());
    for (const auto& row : rows) out.push_back(number<T>(row, c));
    return out;
  }

  /// The field c of a row as a number of type T (finite or not, as written).
  template <std::floating_point T>
  T number(const std::vector<field>& row, std::size_t c) const {
    if (c >= row.size()) {
      const std::size_t line = row.empty() ? 0 : row.front().line;
      throw input_error(source, line, 0,
                        crush::detail::cat("expected at least ", c + 1, " fields, got ", row.size()));
    }
    return parse_number<T>(row[c]);
  }

  /// Field `f` as a number of type T: surrounding blanks and a leading '+' allowed, "nan"/"inf"
  /// accepted; throws input_error at the field on garbage, range overflow or underflow to 0.
  template <std::floating_point T>
  T parse_number(const field& f) const {
    std::string_view s = f.text;
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    // Parse in long double through strtold: GCC 12 has from_chars for floating types, but its
    // long double overload is not everywhere; strtold takes "nan", "inf" and hex floats alike.
    if (s.empty()) throw input_error(source, f.line, f.column, "expected a number, got an empty field");
    const std::string buf(s);
    char* end = nullptr;
    errno = 0;
    const long double v = std::strtold(buf.c_str(), &end);
    if (end != buf.c_str() + buf.size())
      throw input_error(source, f.line, f.column, crush::detail::cat("expected a number, got '", buf, "'"));
    if (errno == ERANGE)
      throw input_error(source, f.line, f.column, crush::detail::cat("number out of range: '", buf, "'"));
    const T out = static_cast<T>(v);
    if (std::isfinite(v) && !std::isfinite(out))
      throw input_error(source, f.line, f.column,
                        crush::detail::cat("number '", buf, "' overflows the scalar type"));
    if (v != 0.0L && out == T(0))
      throw input_error(source, f.line, f.column,
                        crush::detail::cat("number '", buf, "' underflows the scalar type to 0"));
    return out;
  }
};

namespace detail {

inline bool looks_numeric(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  if (s.empty()) return false;
  const std::string buf(s);
  char* end = nullptr;
  (void)std::strtold(buf.c_str(), &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  return end && *end == '\0';
}

}  // namespace detail

/// How read_csv treats the first row.
enum class csv_header { detect, present, absent };

/// Reads CSV from a stream. With csv_header::detect the first row is a header when any of its
/// fields is not a number. Blank lines and lines starting with '#' are skipped. Every row must
/// have as many fields as the first one.
inline csv_table read_csv(std::istream& in, std::string source, csv_header header = csv_header::detect) {
  csv_table t;
  t.source = std::move(source);
  std::string line;
  std::size_t lineno = 0;
  std::size_t width = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineno == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    std::string_view trimmed = line;
    while (!trimmed.empty() && (trimmed.front() == ' ' || trimmed.front() == '\t')) trimmed.remove_prefix(1);
    if (trimmed.empty() || trimmed.front() == '#') continue;

    std::vector<csv_table::field> fields;
    std::size_t pos = 0;
    while (true) {
      csv_table::field f;
      f.line = lineno;
      std::size_t q = pos;  // a quoted field may follow spaces after the comma
      while (q < line.size() && line[q] == ' ') ++q;
      if (q < line.size() && line[q] == '"') pos = q;
      f.column = pos + 1;
      if (pos < line.size() && line[pos] == '"') {
        ++pos;
        while (true) {
          if (pos >= line.size())
            throw input_error(t.source, lineno, f.column, "unterminated quoted field");
          if (line[pos] == '"') {
            if (pos + 1 < line.size() && line[pos + 1] == '"') {
              f.text += '"';
              pos += 2;
              continue;
            }
            ++pos;
            break;
          }
          f.text += line[pos++];
        }
        while (pos < line.size() && line[pos] == ' ') ++pos;
        if (pos < line.size() && line[pos] != ',')
          throw input_error(t.source, lineno, pos + 1, "unexpected character after a quoted field");
      } else {
        const std::size_t comma = line.find(',', pos);
        const std::size_t stop = comma == std::string::npos ? line.size() : comma;
        f.text = line.substr(pos, stop - pos);
        pos = stop;
      }
      fields.push_back(std::move(f));
      if (pos >= line.size()) break;
      ++pos;  // skip the comma
      if (pos == line.size()) {  // a trailing comma is an empty last field
        fields.push_back({std::string(), lineno, pos + 1});
        break;
      }
    }

    if (first) {
      first = false;
      width = fields.size();
      bool is_header = header == csv_header::present;
      if (header == csv_header::detect)
        for (const auto& f : fields) is_header = is_header || !detail::looks_numeric(f.text);
      if (is_header) {
        for (auto& f : fields) {
          std::string_view h = f.text;
          while (!h.empty() && h.front() == ' ') h.remove_prefix(1);
          while (!h.empty() && h.back() == ' ') h.remove_suffix(1);
          t.header.emplace_back(h);
        }
        continue;
      }
    }
    if (fields.size() != width)
      throw input_error(t.source, lineno, 0,
                        crush::detail::cat("expected ", width, " fields (as in the first row), got ",
                                           fields.size()));
    t.rows.push_back(std::move(fields));
  }
  if (in.bad()) throw input_error(t.source, lineno, 0, "read error");
  return t;
}

/// Reads a CSV file; a missing or unreadable file is an input_error naming it.
inline csv_table read_csv_file(const std::string& path, csv_header header = csv_header::detect) {
  std::ifstream in(path);
  if (!in) throw input_error(path, 0, 0, "cannot open file for reading");
  return read_csv(in, path, header);
}

}  // namespace crush::io
