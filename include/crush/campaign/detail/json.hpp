// crush/campaign/detail/json.hpp: a small JSON value (write and read) for the campaign files, so
// that the library headers need no JSON library. RFC 8259; numbers are kept as their text.
#pragma once

#include <crush/core/error.hpp>

#include <charconv>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace crush::detail {

/// The shortest text that reads back as the same value (std::to_chars): in fixed notation for
/// magnitudes in [1e-4, 1e16) ("700000", "0.05"), else in scientific ("3e-05"); "nan" / "inf" /
/// "-inf" for values that are not finite. The same value gives the same text on every run.
template <class T>
std::string format_number(T value) {
  char buf[512];
  if constexpr (std::is_floating_point_v<T>) {
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    const T a = std::abs(value);
    const bool fixed = a == T(0) || (a >= T(1e-4) && a < T(1e16));
    const auto r = fixed ? std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed)
                         : std::to_chars(buf, buf + sizeof buf, value, std::chars_format::scientific);
    return std::string(buf, r.ptr);
  } else {
    const auto r = std::to_chars(buf, buf + sizeof buf, value);
    return std::string(buf, r.ptr);
  }
}

/// Parses all of `text` as a T (std::from_chars, "nan"/"inf" included); false on any leftover.
template <class T>
bool parse_number(std::string_view text, T& out) {
  if (text.empty()) return false;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if constexpr (std::is_floating_point_v<T>) {
    const auto r = std::from_chars(first, last, out, std::chars_format::general);
    return r.ec == std::errc() && r.ptr == last;
  } else {
    const auto r = std::from_chars(first, last, out);
    return r.ec == std::errc() && r.ptr == last;
  }
}

/// A JSON value. Numbers keep their text (exact round trip); objects keep their member order.
struct json_value {
  enum class kind { null, boolean, number, string, array, object };
  kind type = kind::null;
  std::string text;  // number: its text; string: the decoded string; boolean: "true" / "false"
  std::vector<json_value> items;                              // array
  std::vector<std::pair<std::string, json_value>> members;    // object

  static json_value null_value() { return {}; }
  static json_value boolean(bool b) {
    json_value v;
    v.type = kind::boolean;
    v.text = b ? "true" : "false";
    return v;
  }
  static json_value string(std::string s) {
    json_value v;
    v.type = kind::string;
    v.text = std::move(s);
    return v;
  }
  /// A number, or null when it is not finite (JSON has no NaN or infinity).
  template <class T>
    requires std::is_arithmetic_v<T>
  static json_value number(T x) {
    if constexpr (std::is_floating_point_v<T>)
      if (!std::isfinite(x)) return null_value();
    json_value v;
    v.type = kind::number;
    v.text = format_number(x);
    return v;
  }
  static json_value array() {
    json_value v;
    v.type = kind::array;
    return v;
  }
  static json_value object() {
    json_value v;
    v.type = kind::object;
    return v;
  }

  /// Adds (or replaces) an object member; returns it.
  json_value& set(const std::string& key, json_value v) {
    type = kind::object;
    for (auto& [k, m] : members)
      if (k == key) return m = std::move(v);
    members.emplace_back(key, std::move(v));
    return members.back().second;
  }
  json_value& push(json_value v) {
    type = kind::array;
    items.push_back(std::move(v));
    return items.back();
  }
  /// The member `key` of an object, or nullptr.
  const json_value* find(std::string_view key) const {
    for (const auto& [k, m] : members)
      if (k == key) return &m;
    return nullptr;
  }
  bool operator==(const json_value&) const = default;

  /// The value as JSON text, indented by `indent` spaces per level (0: one line).
  std::string dump(int indent = 2) const {
    std::string out;
    dump_to(out, indent, 0);
    return out;
  }

 private:
  static void quote(std::string& out, const std::string& s) {
    out += '"';
    for (const char c : s) {
      switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            const unsigned code = static_cast<unsigned char>(c);
            const char* hex = "0123456789abcdef";
            buf[0] = '\\', buf[1] = 'u', buf[2] = '0', buf[3] = '0', buf[4] = hex[code >> 4], buf[5] = hex[code & 15];
            out.append(buf, 6);
          } else {
            out += c;
          }
      }
    }
    out += '"';
  }
  void newline(std::string& out, int indent, int depth) const {
    if (indent <= 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(indent * depth), ' ');
  }
  void dump_to(std::string& out, int indent, int depth) const {
    switch (type) {
      case kind::null: out += "null"; break;
      case kind::boolean:
      case kind::number: out += text; break;
      case kind::string: quote(out, text); break;
      case kind::array: {
        // Arrays of scalars stay on one line (bounds, pairs); arrays of objects get a line each.
        bool flat = true;
        for (const auto& i : items) flat = flat && i.type != kind::array && i.type != kind::object;
        out += '[';
        for (std::size_t k = 0; k < items.size(); ++k) {
          if (k) out += flat || indent <= 0 ? ", " : ",";
          if (!flat) newline(out, indent, depth + 1);
          items[k].dump_to(out, indent, depth + 1);
        }
        if (!flat && !items.empty()) newline(out, indent, depth);
        out += ']';
        break;
      }
      case kind::object: {
        out += '{';
        for (std::size_t k = 0; k < members.size(); ++k) {
          if (k) out += indent > 0 ? "," : ", ";
          newline(out, indent, depth + 1);
          quote(out, members[k].first);
          out += ": ";
          members[k].second.dump_to(out, indent, depth + 1);
        }
        if (!members.empty()) newline(out, indent, depth);
        out += '}';
        break;
      }
    }
  }
};

/// Reads one JSON value from `text` (nothing but white space may follow). Errors are
/// input_error naming `source` and the line and column.
class json_reader {
 public:
  json_reader(std::string_view text, std::string source) : s_(text), source_(std::move(source)) {}

  json_value read() {
    json_value v = value(0);
    space();
    if (p_ != s_.size()) fail("unexpected text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < p_ && i < s_.size(); ++i) {
      if (s_[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw input_error(source_, line, col, what);
  }
  void space() {
    while (p_ < s_.size() && (s_[p_] == ' ' || s_[p_] == '\n' || s_[p_] == '\r' || s_[p_] == '\t')) ++p_;
  }
  bool take(char c) {
    space();
    if (p_ < s_.size() && s_[p_] == c) {
      ++p_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!take(c)) fail(cat("expected '", c, "'"));
  }
  bool word(std::string_view w) {
    if (s_.substr(p_, w.size()) == w) {
      p_ += w.size();
      return true;
    }
    return false;
  }
  std::string string_body() {
    std::string out;
    while (true) {
      if (p_ >= s_.size()) fail("unterminated string");
      const char c = s_[p_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (p_ >= s_.size()) fail("unterminated string");
      const char e = s_[p_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (p_ + 4 > s_.size()) fail("short \\u escape");
          unsigned code = 0;
          const auto r = std::from_chars(s_.data() + p_, s_.data() + p_ + 4, code, 16);
          if (r.ec != std::errc() || r.ptr != s_.data() + p_ + 4) fail("bad \\u escape");
          p_ += 4;
          // UTF-8 of a code point of the Basic Multilingual Plane (surrogates are kept as is).
          if (code < 0x80) {
            out += static_cast<char>(code);
          } else if (code < 0x800) {
            out += static_cast<char>(0xC0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code & 0x3F));
          }
          break;
        }
        default: fail(cat("bad escape '\\", e, "'"));
      }
    }
  }
  json_value value(int depth) {
    if (depth > 64) fail("nesting deeper than 64 levels");
    space();
    if (p_ >= s_.size()) fail("unexpected end of the text");
    const char c = s_[p_];
    if (c == '{') {
      ++p_;
      json_value v = json_value::object();
      if (take('}')) return v;
      do {
        space();
        if (p_ >= s_.size() || s_[p_] != '"') fail("expected a member name");
        ++p_;
        std::string key = string_body();
        expect(':');
        v.members.emplace_back(std::move(key), value(depth + 1));
      } while (take(','));
      expect('}');
      return v;
    }
    if (c == '[') {
      ++p_;
      json_value v = json_value::array();
      if (take(']')) return v;
      do {
        v.items.push_back(value(depth + 1));
      } while (take(','));
      expect(']');
      return v;
    }
    if (c == '"') {
      ++p_;
      return json_value::string(string_body());
    }
    if (word("true")) return json_value::boolean(true);
    if (word("false")) return json_value::boolean(false);
    if (word("null")) return json_value::null_value();
    const std::size_t start = p_;
    while (p_ < s_.size() && (std::string_view("+-.eE").find(s_[p_]) != std::string_view::npos ||
                              (s_[p_] >= '0' && s_[p_] <= '9')))
      ++p_;
    double probe = 0;
    if (p_ == start || !parse_number(s_.substr(start, p_ - start), probe)) {
      p_ = start;
      fail("expected a JSON value");
    }
    json_value v;
    v.type = json_value::kind::number;
    v.text = std::string(s_.substr(start, p_ - start));
    return v;
  }

  std::string_view s_;
  std::string source_;
  std::size_t p_ = 0;
};

}  // namespace crush::detail
