// Static checks of crush/agglomerate and crush/io: shapes satisfy Shape, and the templates are
// instantiated for float, double and long double (each must compile without a warning).
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/agglomerate/flaws.hpp>
#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/agglomerate/orientation.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/io/agglomerate_csv.hpp>
#include <crush/io/mesh_io.hpp>
#include <crush/io/vtk.hpp>

static_assert(crush::Shape<crush::sphere_shape<float>>);
static_assert(crush::Shape<crush::sphere_shape<double>>);
static_assert(crush::Shape<crush::sphere_shape<long double>>);
static_assert(crush::Shape<crush::ellipsoid_shape<double>>);
static_assert(crush::Shape<crush::mesh_shape<float>>);
static_assert(crush::Shape<crush::mesh_shape<long double>>);
static_assert(!crush::Shape<crush::agglomerate<double>>);

#define CRUSH_INSTANTIATE_AGGLOMERATE(T)                                                                   \
  template class crush::sphere_shape<T>;                                                                    \
  template class crush::ellipsoid_shape<T>;                                                                 \
  template class crush::mesh_shape<T>;                                                                      \
  template class crush::cell_list<T>;                                                                       \
  template crush::packing_result<T> crush::pack(const crush::sphere_shape<T>&, const crush::packing_options<T>&); \
  template crush::packing_result<T> crush::pack(const crush::ellipsoid_shape<T>&, const crush::packing_options<T>&); \
  template crush::packing_result<T> crush::pack(const crush::mesh_shape<T>&, const crush::packing_options<T>&); \
  template void crush::detect_bonds(crush::agglomerate<T>&, const crush::bond_rule<T>&);                    \
  template crush::bond_report<T> crush::describe_bonds(const crush::agglomerate<T>&);                       \
  template void crush::require_connected(const crush::agglomerate<T>&, const char*);                        \
  template crush::agglomerate<T> crush::keep_largest_fragment(const crush::agglomerate<T>&);                \
  template crush::agglomerate<T> crush::omit_sub_spheres(const crush::agglomerate<T>&, double, crush::random_engine&); \
  template crush::mat3<T> crush::randomly_orient(crush::agglomerate<T>&, crush::random_engine&);            \
  template crush::triangle_mesh<T> crush::make_icosphere(int, T);                                           \
  template crush::triangle_mesh<T> crush::make_grain_mesh(T, T, T, T, std::uint64_t, int);                  \
  template crush::triangle_mesh<T> crush::io::parse_stl(const std::string&, const std::string&);            \
  template crush::triangle_mesh<T> crush::io::parse_obj(const std::string&, const std::string&);            \
  template void crush::io::write_stl_ascii(std::ostream&, const crush::triangle_mesh<T>&, const std::string&); \
  template void crush::io::write_stl_binary(std::ostream&, const crush::triangle_mesh<T>&);                 \
  template void crush::io::write_obj(std::ostream&, const crush::triangle_mesh<T>&);                        \
  template void crush::io::write_spheres_csv(std::ostream&, const crush::agglomerate<T>&);                  \
  template crush::agglomerate<T> crush::io::read_spheres_csv(const crush::io::csv_table&);                  \
  template void crush::io::write_bonds_csv(std::ostream&, const crush::agglomerate<T>&, const crush::bond_strengths<T>*); \
  template crush::io::bond_table<T> crush::io::read_bonds_csv(const crush::io::csv_table&, crush::agglomerate<T>&); \
  template void crush::io::write_vtp(std::ostream&, const crush::agglomerate<T>&, const crush::io::vtp_state&);

CRUSH_INSTANTIATE_AGGLOMERATE(float)
CRUSH_INSTANTIATE_AGGLOMERATE(double)
CRUSH_INSTANTIATE_AGGLOMERATE(long double)

template void crush::connected_components(std::size_t, const std::vector<crush::bond_pair>&, const std::vector<bool>&,
                                          crush::components&, crush::union_find&);

int main() { return 0; }
