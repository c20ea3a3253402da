// fuzz/fuzz_agglomerate_csv.cpp: the sub-sphere and bond readers (crush/io/agglomerate_csv.hpp).
// Input: the spheres file, a NUL byte, the bonds file. Contract: a reader accepts a file only if
// the agglomerate it builds satisfies agglomerate::validate() (radii > 0, centres finite, bonds
// sorted, distinct and in range, lengths > 0, strengths finite and >= 0), and what the writers
// print reads back identically; everything else is a crush::input_error.
#include "fuzz_common.hpp"

#include <crush/agglomerate/bonds.hpp>
#include <crush/io/agglomerate_csv.hpp>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

namespace {

using crush::fuzz::require;

template <class T>
void check(const std::string& spheres, const std::string& bonds) {
  crush::agglomerate<T> a;
  try {
    std::istringstream in(spheres);
    a = crush::io::read_spheres_csv<T>(crush::io::read_csv(in, "spheres.csv"));
  } catch (const crush::input_error&) {
    return;
  }
  try {
    a.validate();
  } catch (const crush::invalid_argument&) {
    crush::fuzz::fail("read_spheres_csv accepted an invalid agglomerate");
  }
  crush::io::bond_table<T> table;
  bool have_bonds = true;
  try {
    std::istringstream in(bonds);
    table = crush::io::read_bonds_csv<T>(crush::io::read_csv(in, "bonds.csv"), a);
  } catch (const crush::input_error&) {
    have_bonds = false;
    a.bonds.clear();
    a.bond_length.clear();
  }
  try {
    a.validate();
  } catch (const crush::invalid_argument&) {
    crush::fuzz::fail("read_bonds_csv accepted invalid bonds");
  }
  if (have_bonds && table.kind != crush::io::bond_values::none) {
    require(table.normal.size() == a.bond_count() && table.shear.size() == a.bond_count(), "bond table size");
    crush::bond_strengths<T> st{table.normal, table.shear};
    try {
      st.validate(a.bond_count());
    } catch (const crush::invalid_argument&) {
      crush::fuzz::fail("read_bonds_csv accepted invalid strengths");
    }
  }
  (void)crush::describe_bonds(a);

  // Round trip: written with max_digits10, read back exactly.
  std::ostringstream ws, wb;
  crush::io::write_spheres_csv(ws, a);
  crush::io::write_bonds_csv(wb, a);
  std::istringstream rs(ws.str()), rb(wb.str());
  crush::agglomerate<T> b;
  try {
    b = crush::io::read_spheres_csv<T>(crush::io::read_csv(rs, "written spheres"));
    (void)crush::io::read_bonds_csv<T>(crush::io::read_csv(rb, "written bonds"), b);
  } catch (const crush::input_error&) {
    crush::fuzz::fail("the writers printed what the readers refuse");
  }
  require(b.size() == a.size() && b.bond_count() == a.bond_count(), "round trip: counts differ");
  for (std::size_t i = 0; i < a.size(); ++i)
    require(a.centres[i] == b.centres[i] && a.radii[i] == b.radii[i], "round trip: a sub-sphere differs");
  for (std::size_t k = 0; k < a.bond_count(); ++k)
    require(a.bonds[k] == b.bonds[k] && a.bond_length[k] == b.bond_length[k], "round trip: a bond differs");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = all.find('\0');
  const std::string spheres = all.substr(0, cut);
  const std::string bonds = cut == std::string::npos ? std::string() : all.substr(cut + 1);
  check<double>(spheres, bonds);
  check<float>(spheres, bonds);
  return 0;
}
