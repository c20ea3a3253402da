// crush/io/vtk.hpp: VTK XML PolyData (.vtp) of a grain for ParaView: sub-spheres as vertices (radius,
// fragment id), bonds as lines (intact or broken). Format: Kitware, "VTK File Formats" (VTK User's Guide, XML PolyData).
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/core/error.hpp>
#include <crush/io/text.hpp>

#include <concepts>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace crush::io {

/// Optional per-test state drawn in the file. Empty vectors mean: every bond intact, fragments
/// computed from the bonds.
struct vtp_state {
  std::vector<std::uint8_t> bond_intact;     ///< per bond: 1 intact, 0 broken
  std::vector<std::uint32_t> fragment_id;    ///< per sub-sphere
};

/// Writes `a` as ASCII VTK XML PolyData. Point data: radius (m), fragment_id. Cell data (the
/// sub-sphere vertices first, then the bond lines, VTK's cell order): kind (0 sphere, 1 bond),
/// intact (1 for spheres). In ParaView: Glyph with a Sphere source, scale by radius, no scale factor.
template <std::floating_point T>
void write_vtp(std::ostream& os, const agglomerate<T>& a, const vtp_state& state = {}) {
  const std::size_t n = a.size(), nb = a.bonds.size();
  if (!state.bond_intact.empty() && state.bond_intact.size() != nb)
    throw invalid_argument(crush::detail::cat("vtp: ", state.bond_intact.size(), " bond states for ", nb, " bonds"));
  if (!state.fragment_id.empty() && state.fragment_id.size() != n)
    throw invalid_argument(crush::detail::cat("vtp: ", state.fragment_id.size(), " fragment ids for ", n, " sub-spheres"));
  std::vector<std::uint32_t> frag = state.fragment_id;
  if (frag.empty()) {
    if (state.bond_intact.empty()) frag = connected_components(n, a.bonds).label;
    else frag = connected_components(n, a.bonds, state.bond_intact).label;
  }
  exact_precision<T>(os);
  os << "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        "  <PolyData>\n"
     << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n << "\" NumberOfLines=\"" << nb
     << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
        "      <PointData Scalars=\"radius\">\n"
        "        <DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) os << a.radii[i] << '\n';
  os << "        </DataArray>\n"
        "        <DataArray type=\"Int32\" Name=\"fragment_id\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) os << frag[i] << '\n';
  os << "        </DataArray>\n"
        "      </PointData>\n"
        "      <CellData Scalars=\"intact\">\n"
        "        <DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) os << "0\n";
  for (std::size_t b = 0; b < nb; ++b) os << "1\n";
  os << "        </DataArray>\n"
        "        <DataArray type=\"Int32\" Name=\"intact\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) os << "1\n";
  for (std::size_t b = 0; b < nb; ++b) os << (state.bond_intact.empty() || state.bond_intact[b] ? 1 : 0) << '\n';
  os << "        </DataArray>\n"
        "      </CellData>\n"
        "      <Points>\n"
        "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& c : a.centres) os << c[0] << ' ' << c[1] << ' ' << c[2] << '\n';
  os << "        </DataArray>\n"
        "      </Points>\n"
        "      <Verts>\n"
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) os << i << '\n';
  os << "        </DataArray>\n"
        "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) os << i + 1 << '\n';
  os << "        </DataArray>\n"
        "      </Verts>\n"
        "      <Lines>\n"
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& p : a.bonds) os << p.i << ' ' << p.j << '\n';
  os << "        </DataArray>\n"
        "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t b = 0; b < nb; ++b) os << 2 * (b + 1) << '\n';
  os << "        </DataArray>\n"
        "      </Lines>\n"
        "    </Piece>\n"
        "  </PolyData>\n"
        "</VTKFile>\n";
}

/// Writes the VTK PolyData file `path` (spheres and intact bonds) for ParaView.
template <std::floating_point T>
void write_vtp(const std::string& path, const agglomerate<T>& a, const vtp_state& state = {}) {
  write_file(path, [&](std::ostream& os) { write_vtp(os, a, state); });
}

}  // namespace crush::io
