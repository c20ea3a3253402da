// crush/io/agglomerate_csv.hpp: sub-spheres (x,y,z,r in m) and bonds (i,j[,length_m][,strengths]) as CSV,
// so that packings from YADE or another code can be loaded and ours exported. No formulas here.
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/core/error.hpp>
#include <crush/io/csv.hpp>
#include <crush/io/text.hpp>
#include <crush/strength/bond_strengths.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <numeric>
#include <ostream>
#include <string>
#include <vector>

namespace crush::io {

/// Writes the sub-spheres as CSV with header x,y,z,r (m), one row per sub-sphere, exact digits.
template <std::floating_point T>
void write_spheres_csv(std::ostream& os, const agglomerate<T>& a) {
  exact_precision<T>(os);
  os << "x,y,z,r\n";
  for (std::size_t i = 0; i < a.size(); ++i)
    os << a.centres[i][0] << ',' << a.centres[i][1] << ',' << a.centres[i][2] << ',' << a.radii[i] << '\n';
}

/// Writes the sphere file `path` (x,y,z,r; exact digits); throws crush::error if it cannot be written.
template <std::floating_point T>
void write_spheres_csv(const std::string& path, const agglomerate<T>& a) {
  write_file(path, [&](std::ostream& os) { write_spheres_csv(os, a); });
}

/// Reads sub-spheres from a parsed CSV: columns x, y, z, r (any order, other columns ignored), or
/// exactly four columns without a header. Radii must be finite and > 0, centres finite.
template <std::floating_point T>
agglomerate<T> read_spheres_csv(const csv_table& t) {
  std::size_t c[4] = {0, 1, 2, 3};
  if (!t.header.empty()) {
    const char* names[4] = {"x", "y", "z", "r"};
    for (int k = 0; k < 4; ++k) c[k] = t.column_index(names[k]);
  } else if (!t.rows.empty() && t.rows.front().size() != 4) {
    throw input_error(t.source, t.rows.front().front().line, 0,
                      crush::detail::cat("expected 4 columns x,y,z,r (or a header naming them), got ", t.rows.front().size()));
  }
  agglomerate<T> a;
  a.centres.reserve(t.rows.size());
  a.radii.reserve(t.rows.size());
  for (const auto& row : t.rows) {
    vec3<T> x;
    for (int k = 0; k < 3; ++k) {
      x[k] = t.number<T>(row, c[k]);
      if (!std::isfinite(x[k])) throw input_error(t.source, row[c[k]].line, row[c[k]].column, "coordinate must be finite");
    }
    const T r = t.number<T>(row, c[3]);
    if (!(std::isfinite(r) && r > T(0)))
      throw input_error(t.source, row[c[3]].line, row[c[3]].column,
                        crush::detail::cat("radius must be finite and > 0, got ", r));
    a.centres.push_back(x);
    a.radii.push_back(r);
  }
  if (a.radii.empty()) throw input_error(t.source, 0, 0, "no sub-spheres in the file");
  return a;
}

/// Reads the sphere file `path`; a malformed line throws crush::input_error naming the file, line and column.
template <std::floating_point T>
agglomerate<T> read_spheres_csv(const std::string& path) {
  return read_spheres_csv<T>(read_csv_file(path));
}

/// What a bonds file said about strengths.
enum class bond_values { none, force, cohesion };

/// The optional per-bond values of a bonds file, in the order of agglomerate::bonds.
template <std::floating_point T>
struct bond_table {
  bond_values kind = bond_values::none;  ///< which values the file gave; none leaves normal and shear empty
  std::vector<T> normal;  ///< N (force) or Pa (cohesion)
  std::vector<T> shear;   ///< N (force) or Pa (cohesion), same kind as normal
};

/// Writes the bonds as CSV: i,j,length_m and, when given, normal_strength_N,shear_strength_N.
template <std::floating_point T>
void write_bonds_csv(std::ostream& os, const agglomerate<T>& a, const bond_strengths<T>* strengths = nullptr) {
  if (strengths) strengths->validate(a.bonds.size());
  exact_precision<T>(os);
  os << "i,j,length_m" << (strengths ? ",normal_strength_N,shear_strength_N" : "") << '\n';
  for (std::size_t b = 0; b < a.bonds.size(); ++b) {
    os << a.bonds[b].i << ',' << a.bonds[b].j << ',' << a.bond_length[b];
    if (strengths) os << ',' << strengths->normal[b] << ',' << strengths->shear[b];
    os << '\n';
  }
}

/// Writes the bond file `path` (i,j,length, and the strengths if given).
template <std::floating_point T>
void write_bonds_csv(const std::string& path, const agglomerate<T>& a, const bond_strengths<T>* strengths = nullptr) {
  write_file(path, [&](std::ostream& os) { write_bonds_csv(os, a, strengths); });
}

/// Reads bonds into `a` (whose sub-spheres are set): columns i, j, optional length_m (else the
/// centre distance now), optional normal_strength_N,shear_strength_N or
/// normal_cohesion_Pa,shear_cohesion_Pa. Without a header: i,j or i,j,normal_N,shear_N.
/// Indices are 0-based and must name two different existing sub-spheres; a pair may appear once
/// (in either order). Bonds are stored sorted with i < j, their values permuted alike.
template <std::floating_point T>
bond_table<T> read_bonds_csv(const csv_table& t, agglomerate<T>& a) {
  const std::size_t n = a.size();
  std::size_t ci = 0, cj = 1, cl = SIZE_MAX, cn = SIZE_MAX, cs = SIZE_MAX;
  bond_table<T> out;
  if (!t.header.empty()) {
    ci = t.column_index("i");
    cj = t.column_index("j");
    if (t.has_column("length_m")) cl = t.column_index("length_m");
    const bool force = t.has_column("normal_strength_N") || t.has_column("shear_strength_N");
    const bool coh = t.has_column("normal_cohesion_Pa") || t.has_column("shear_cohesion_Pa");
    if (force && coh)
      throw input_error(t.source, 1, 0, "give strengths (normal_strength_N, shear_strength_N) or cohesions "
                                        "(normal_cohesion_Pa, shear_cohesion_Pa), not both");
    if (force) {
      out.kind = bond_values::force;
      cn = t.column_index("normal_strength_N");
      cs = t.column_index("shear_strength_N");
    } else if (coh) {
      out.kind = bond_values::cohesion;
      cn = t.column_index("normal_cohesion_Pa");
      cs = t.column_index("shear_cohesion_Pa");
    }
  } else if (!t.rows.empty()) {
    const std::size_t w = t.rows.front().size();
    if (w == 4) {
      out.kind = bond_values::force;
      cn = 2;
      cs = 3;
    } else if (w != 2) {
      throw input_error(t.source, t.rows.front().front().line, 0,
                        crush::detail::cat("expected 2 columns i,j or 4 columns i,j,normal_strength_N,shear_strength_N "
                                           "(or a header naming them), got ", w));
    }
  }
  struct row_value {
    bond_pair p;
    T length, normal, shear;
    std::size_t line;
  };
  std::vector<row_value> rows;
  rows.reserve(t.rows.size());
  for (const auto& row : t.rows) {
    auto index = [&](std::size_t c) {
      if (c >= row.size()) throw input_error(t.source, row.front().line, 0, crush::detail::cat("expected at least ", c + 1, " fields, got ", row.size()));
      const auto& f = row[c];
      const std::uint64_t v = detail::parse_index(f.text, t.source, f.line, f.column);
      if (v >= n)
        throw input_error(t.source, f.line, f.column,
                          crush::detail::cat("sub-sphere index ", v, " out of range (", n, " sub-spheres, indices 0 to ", n - 1, ")"));
      return static_cast<std::uint32_t>(v);
    };
    const std::uint32_t i = index(ci), j = index(cj);
    if (i == j) throw input_error(t.source, row[cj].line, row[cj].column, crush::detail::cat("a bond joins two different sub-spheres, got ", i, " twice"));
    row_value rv{{std::min(i, j), std::max(i, j)}, T(0), T(0), T(0), row.front().line};
    if (cl != SIZE_MAX) {
      rv.length = t.number<T>(row, cl);
      if (!(std::isfinite(rv.length) && rv.length > T(0)))
        throw input_error(t.source, row[cl].line, row[cl].column, crush::detail::cat("bond length must be finite and > 0, got ", rv.length));
    } else {
      // Eigen's stableNorm scales before squaring: a distance of 1e31 m fits in float, its
      // square is not. A distance beyond the scalar's range (centres near +-max) is refused.
      rv.length = (a.centres[i] - a.centres[j]).stableNorm();
      if (!(rv.length > T(0))) throw input_error(t.source, row.front().line, 0, crush::detail::cat("sub-spheres ", i, " and ", j, " coincide: no bond length"));
      if (!std::isfinite(rv.length))
        throw input_error(t.source, row.front().line, 0,
                          crush::detail::cat("the distance between sub-spheres ", i, " and ", j, " overflows the scalar type",
                                             " (give the bond length in a length_m column)"));
    }
    if (cn != SIZE_MAX) {
      rv.normal = t.number<T>(row, cn);
      rv.shear = t.number<T>(row, cs);
      if (!(std::isfinite(rv.normal) && rv.normal >= T(0)))
        throw input_error(t.source, row[cn].line, row[cn].column, crush::detail::cat("normal strength must be finite and >= 0, got ", rv.normal));
      if (!(std::isfinite(rv.shear) && rv.shear >= T(0)))
        throw input_error(t.source, row[cs].line, row[cs].column, crush::detail::cat("shear strength must be finite and >= 0, got ", rv.shear));
    }
    rows.push_back(rv);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const row_value& x, const row_value& y) {
    return x.p.i < y.p.i || (x.p.i == y.p.i && x.p.j < y.p.j);
  });
  for (std::size_t k = 1; k < rows.size(); ++k)
    if (rows[k].p == rows[k - 1].p)
      throw input_error(t.source, std::max(rows[k].line, rows[k - 1].line), 0,
                        crush::detail::cat("bond (", rows[k].p.i, ", ", rows[k].p.j, ") appears twice (lines ",
                                           std::min(rows[k].line, rows[k - 1].line), " and ", std::max(rows[k].line, rows[k - 1].line), ")"));
  a.bonds.clear();
  a.bond_length.clear();
  for (const auto& rv : rows) {
    a.bonds.push_back(rv.p);
    a.bond_length.push_back(rv.length);
    if (out.kind != bond_values::none) {
      out.normal.push_back(rv.normal);
      out.shear.push_back(rv.shear);
    }
  }
  return out;
}

/// Reads the bond file `path` into `a`; returns the strengths it holds, if any.
template <std::floating_point T>
bond_table<T> read_bonds_csv(const std::string& path, agglomerate<T>& a) {
  return read_bonds_csv<T>(read_csv_file(path), a);
}

}  // namespace crush::io
