// crush/io/mesh_io.hpp: triangle meshes from STL (ASCII and binary) and Wavefront OBJ, and STL/OBJ writers.
// Formats: STL as in 3D Systems' StereoLithography Interface Specification (1989); OBJ as in Wavefront's Advanced Visualizer manual (appendix B1).
#pragma once

#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/core/error.hpp>
#include <crush/io/text.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace crush::io {

namespace detail {

struct token {
  std::string_view text;
  std::size_t column;  // 1-based
};

inline std::vector<token> split_tokens(std::string_view line) {
  std::vector<token> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    out.push_back({line.substr(start, i - start), start + 1});
  }
  return out;
}

inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::tolower(static_cast<unsigned char>(a[k])) != std::tolower(static_cast<unsigned char>(b[k]))) return false;
  return true;
}

inline std::uint32_t le32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
inline float le_float(const unsigned char* p) {
  const std::uint32_t u = le32(p);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}
inline void put_le32(std::ostream& os, std::uint32_t u) {
  const char b[4] = {static_cast<char>(u & 0xFF), static_cast<char>((u >> 8) & 0xFF), static_cast<char>((u >> 16) & 0xFF),
                     static_cast<char>((u >> 24) & 0xFF)};
  os.write(b, 4);
}
inline void put_le_float(std::ostream& os, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  put_le32(os, u);
}

template <std::floating_point T>
triangle_mesh<T> read_stl_ascii(const std::string& text, const std::string& source) {
  triangle_mesh<T> m;
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  enum class state { start, solid, facet, loop, end_loop, end_facet, done } st = state::start;
  int nvert = 0;
  std::size_t last_line = 0;
  auto expect = [&](const std::vector<token>& tk, std::size_t k, std::string_view word) {
    if (k >= tk.size()) throw input_error(source, lineno, 0, crush::detail::cat("expected '", word, "' at the end of the line"));
    if (!iequals(tk[k].text, word))
      throw input_error(source, lineno, tk[k].column, crush::detail::cat("expected '", word, "', got '", tk[k].text, "'"));
  };
  auto no_more = [&](const std::vector<token>& tk, std::size_t k) {
    if (tk.size() > k) throw input_error(source, lineno, tk[k].column, crush::detail::cat("unexpected '", tk[k].text, "'"));
  };
  while (std::getline(in, line)) {
    ++lineno;
    const auto tk = split_tokens(line);
    if (tk.empty()) continue;
    last_line = lineno;
    switch (st) {
      case state::start:
        expect(tk, 0, "solid");
        st = state::solid;
        break;
      case state::solid:
        if (iequals(tk[0].text, "endsolid")) {
          st = state::done;
          break;
        }
        expect(tk, 0, "facet");
        expect(tk, 1, "normal");
        if (tk.size() != 5) throw input_error(source, lineno, tk.size() > 5 ? tk[5].column : 0, crush::detail::cat("'facet normal' needs 3 numbers, got ", tk.size() - 2));
        for (std::size_t k = 2; k < 5; ++k) (void)parse_real<T>(tk[k].text, source, lineno, tk[k].column);
        st = state::facet;
        break;
      case state::facet:
        expect(tk, 0, "outer");
        expect(tk, 1, "loop");
        no_more(tk, 2);
        st = state::loop;
        nvert = 0;
        break;
      case state::loop: {
        if (iequals(tk[0].text, "endloop")) {
          throw input_error(source, lineno, tk[0].column, crush::detail::cat("a facet needs 3 vertices, got ", nvert));
        }
        expect(tk, 0, "vertex");
        if (tk.size() != 4) throw input_error(source, lineno, tk.size() > 4 ? tk[4].column : 0, crush::detail::cat("'vertex' needs 3 numbers, got ", tk.size() - 1));
        vec3<T> p;
        for (std::size_t k = 1; k < 4; ++k) p[static_cast<Eigen::Index>(k - 1)] = parse_real<T>(tk[k].text, source, lineno, tk[k].column);
        m.vertices.push_back(p);
        if (++nvert == 3) {
          const auto b = static_cast<std::uint32_t>(m.vertices.size() - 3);
          m.triangles.push_back({b, b + 1, b + 2});
          st = state::end_loop;
        }
        break;
      }
      case state::end_loop:
        if (iequals(tk[0].text, "vertex")) throw input_error(source, lineno, tk[0].column, "a facet has more than 3 vertices (only triangles are valid STL)");
        expect(tk, 0, "endloop");
        no_more(tk, 1);
        st = state::end_facet;
        break;
      case state::end_facet:
        expect(tk, 0, "endfacet");
        no_more(tk, 1);
        st = state::solid;
        break;
      case state::done:
        throw input_error(source, lineno, tk[0].column, crush::detail::cat("unexpected '", tk[0].text, "' after 'endsolid'"));
    }
  }
  if (st != state::done) throw input_error(source, last_line + 1, 0, "unexpected end of file: 'endsolid' missing");
  if (m.triangles.empty()) throw input_error(source, last_line, 0, "the STL file has no facets");
  return m;
}

template <std::floating_point T>
triangle_mesh<T> read_stl_binary(const std::string& data, const std::string& source) {
  if (data.size() < 84)
    throw input_error(source, 0, 0, crush::detail::cat("binary STL: ", data.size(), " bytes, shorter than the 84-byte header"));
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  const std::uint32_t n = le32(p + 80);
  const std::uint64_t need = 84 + 50ULL * n;
  if (data.size() != need)
    throw input_error(source, 0, 0, crush::detail::cat("binary STL: the header announces ", n, " triangles (", need,
                                                       " bytes) but the file has ", data.size(), " bytes"));
  if (n == 0) throw input_error(source, 0, 0, "binary STL: no triangles");
  triangle_mesh<T> m;
  m.vertices.reserve(3 * std::size_t{n});
  m.triangles.reserve(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const unsigned char* f = p + 84 + 50ULL * t + 12;  // skip the normal
    for (int v = 0; v < 3; ++v) {
      vec3<T> x;
      for (int k = 0; k < 3; ++k) {
        const float c = le_float(f + 12 * v + 4 * k);
        if (!std::isfinite(c))
          throw input_error(source, 0, 0, crush::detail::cat("binary STL: triangle ", t, " (byte ", 84 + 50ULL * t,
                                                             ") has a non-finite coordinate"));
        x[k] = static_cast<T>(c);
      }
      m.vertices.push_back(x);
    }
    const auto b = static_cast<std::uint32_t>(3 * t);
    m.triangles.push_back({b, b + 1, b + 2});
  }
  return m;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path, 0, 0, "cannot open file for reading");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw input_error(path, 0, 0, "read error");
  return data;
}

/// The unit normal of triangle (a, b, c) for an STL facet, or 0 for a degenerate one. Computed in
/// long double with the edges scaled by their largest component, so that vertices near the top of
/// T's range (a float mesh at 1e30 m: the cross product is 1e61) give a finite normal, never NaN
/// (which the reader refuses; found by fuzz_stl).
template <std::floating_point T>
vec3<T> facet_normal(const vec3<T>& a, const vec3<T>& b, const vec3<T>& c) {
  using L = long double;
  const Eigen::Matrix<L, 3, 1> e1 = b.template cast<L>() - a.template cast<L>();
  const Eigen::Matrix<L, 3, 1> e2 = c.template cast<L>() - a.template cast<L>();
  const L scale = std::max(e1.cwiseAbs().maxCoeff(), e2.cwiseAbs().maxCoeff());
  if (!(scale > L(0)) || !std::isfinite(scale)) return vec3<T>::Zero();
  const Eigen::Matrix<L, 3, 1> n = (e1 / scale).cross(e2 / scale);
  const L len = n.norm();
  if (!(len > L(0)) || !std::isfinite(len)) return vec3<T>::Zero();
  return (n / len).template cast<T>();
}

}  // namespace detail

/// Reads an STL surface from memory: binary when the size matches the triangle count of the
/// header (84 + 50 n bytes; some binary files also begin with "solid"), ASCII otherwise.
template <std::floating_point T>
triangle_mesh<T> parse_stl(const std::string& data, const std::string& source) {
  if (data.size() >= 84) {
    const std::uint32_t n = detail::le32(reinterpret_cast<const unsigned char*>(data.data()) + 80);
    if (data.size() == 84 + 50ULL * n) return detail::read_stl_binary<T>(data, source);
  }
  std::size_t k = 0;
  while (k < data.size() && std::isspace(static_cast<unsigned char>(data[k]))) ++k;
  // The ASCII parser reads keywords in any case ("SOLID" too), so the detection does as well.
  if (detail::iequals(std::string_view(data).substr(k, 5), "solid")) return detail::read_stl_ascii<T>(data, source);
  return detail::read_stl_binary<T>(data, source);  // reports the size mismatch
}

/// Reads an STL file (ASCII or binary; see parse_stl).
template <std::floating_point T>
triangle_mesh<T> read_stl(const std::string& path) {
  return parse_stl<T>(detail::slurp(path), path);
}

/// Reads a Wavefront OBJ surface from memory: 'v x y z [w]' and 'f a b c ...' (indices 1-based or
/// negative, relative to the last vertex; 'a/t/n' forms accepted); polygons are split into fans;
/// other statements (vn, vt, g, o, s, usemtl, mtllib, l, ...) are ignored.
template <std::floating_point T>
triangle_mesh<T> parse_obj(const std::string& text, const std::string& source) {
  triangle_mesh<T> m;
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    const std::string_view body = std::string_view(line).substr(0, hash);
    const auto tk = detail::split_tokens(body);
    if (tk.empty()) continue;
    if (tk[0].text == "v") {
      if (tk.size() != 4 && tk.size() != 5)
        throw input_error(source, lineno, tk.size() > 5 ? tk[5].column : 0, crush::detail::cat("'v' needs 3 coordinates (and an optional weight), got ", tk.size() - 1, " values"));
      vec3<T> p;
      for (std::size_t k = 1; k < 4; ++k) p[static_cast<Eigen::Index>(k - 1)] = detail::parse_real<T>(tk[k].text, source, lineno, tk[k].column);
      if (tk.size() == 5) (void)detail::parse_real<T>(tk[4].text, source, lineno, tk[4].column);
      m.vertices.push_back(p);
    } else if (tk[0].text == "f") {
      if (tk.size() < 4) throw input_error(source, lineno, 0, crush::detail::cat("a face needs at least 3 vertices, got ", tk.size() - 1));
      std::vector<std::uint32_t> idx;
      for (std::size_t k = 1; k < tk.size(); ++k) {
        const std::string_view s = tk[k].text.substr(0, tk[k].text.find('/'));
        long long v = 0;
        bool ok = !s.empty();
        std::size_t pos = 0;
        const bool neg = ok && s[0] == '-';
        if (neg) pos = 1;
        if (pos >= s.size()) ok = false;
        for (; ok && pos < s.size(); ++pos) {
          if (s[pos] < '0' || s[pos] > '9' || v > 1'000'000'000'000LL) ok = false;
          else v = v * 10 + (s[pos] - '0');
        }
        if (!ok) throw input_error(source, lineno, tk[k].column, crush::detail::cat("expected a vertex index, got '", tk[k].text, "'"));
        const long long nv = static_cast<long long>(m.vertices.size());
        const long long i = neg ? nv - v : v - 1;
        if (v == 0 || i < 0 || i >= nv)
          throw input_error(source, lineno, tk[k].column,
                            crush::detail::cat("vertex index ", neg ? "-" : "", v, " out of range (", nv, " vertices defined so far)"));
        idx.push_back(static_cast<std::uint32_t>(i));
      }
      for (std::size_t k = 1; k + 1 < idx.size(); ++k) m.triangles.push_back({idx[0], idx[k], idx[k + 1]});
    }
  }
  if (m.triangles.empty()) throw input_error(source, lineno, 0, "the OBJ file has no faces");
  return m;
}

/// Reads a Wavefront OBJ file (see parse_obj).
template <std::floating_point T>
triangle_mesh<T> read_obj(const std::string& path) {
  return parse_obj<T>(detail::slurp(path), path);
}

/// Reads a mesh by extension: .stl (ASCII or binary) or .obj (case-insensitive).
template <std::floating_point T>
triangle_mesh<T> read_mesh(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? std::string() : path.substr(dot + 1);
  if (detail::iequals(ext, "stl")) return read_stl<T>(path);
  if (detail::iequals(ext, "obj")) return read_obj<T>(path);
  throw input_error(path, 0, 0, crush::detail::cat("unknown mesh format '", ext, "' (expected .stl or .obj)"));
}

/// Writes an ASCII STL.
template <std::floating_point T>
void write_stl_ascii(std::ostream& os, const triangle_mesh<T>& m, const std::string& name = "crush") {
  exact_precision<T>(os);
  os << "solid " << name << '\n';
  for (const auto& t : m.triangles) {
    const vec3<T>& a = m.vertices[t[0]];
    const vec3<T>& b = m.vertices[t[1]];
    const vec3<T>& c = m.vertices[t[2]];
    const vec3<T> n = detail::facet_normal(a, b, c);
    os << "  facet normal " << n[0] << ' ' << n[1] << ' ' << n[2] << "\n    outer loop\n";
    for (const auto* v : {&a, &b, &c}) os << "      vertex " << (*v)[0] << ' ' << (*v)[1] << ' ' << (*v)[2] << '\n';
    os << "    endloop\n  endfacet\n";
  }
  os << "endsolid " << name << '\n';
}

/// Writes a binary STL (little endian, float coordinates).
template <std::floating_point T>
void write_stl_binary(std::ostream& os, const triangle_mesh<T>& m) {
  std::string header = "binary STL written by crush";
  header.resize(80, ' ');
  os.write(header.data(), 80);
  detail::put_le32(os, static_cast<std::uint32_t>(m.triangles.size()));
  for (const auto& t : m.triangles) {
    const vec3<T>& a = m.vertices[t[0]];
    const vec3<T>& b = m.vertices[t[1]];
    const vec3<T>& c = m.vertices[t[2]];
    const vec3<T> n = detail::facet_normal(a, b, c);
    for (int k = 0; k < 3; ++k) detail::put_le_float(os, static_cast<float>(n[k]));
    for (const auto* v : {&a, &b, &c})
      for (int k = 0; k < 3; ++k) detail::put_le_float(os, static_cast<float>((*v)[k]));
    const char attr[2] = {0, 0};
    os.write(attr, 2);
  }
}

/// Writes a Wavefront OBJ (vertices and triangular faces).
template <std::floating_point T>
void write_obj(std::ostream& os, const triangle_mesh<T>& m) {
  exact_precision<T>(os);
  os << "# written by crush\n";
  for (const auto& v : m.vertices) os << "v " << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
  for (const auto& t : m.triangles) os << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

}  // namespace crush::io
