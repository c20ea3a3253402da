// 02_pack_and_bond: make the paper's particle, a 0.6 mm sphere of 500 sub-spheres of radius
// 0.03 mm, bond it, and look at its bond network.
//
// Usage: example_02_pack_and_bond [--count N]
// Writes particle_spheres.csv, particle_bonds.csv (the files `crush test --spheres/--bonds`
// reads) and particle.vtp (ParaView: Glyph filter, Sphere source, scale by "radius", factor 1).
//
// Steps:
//   1. pack: random centres in the sphere, inflated radii relaxed by FIRE until no two
//      sub-spheres overlap (crush/agglomerate/packing.hpp; docs/agglomerates.md);
//   2. bond: YADE's rule, every pair with centre distance < f (R1 + R2), f = 1.1;
//   3. check: coordination Z = 2B/N and connectivity (one fragment); keep the largest fragment
//      if a sub-sphere was left without a bond.
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/io/agglomerate_csv.hpp>
#include <crush/io/vtk.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

int main(int argc, char** argv) try {
  using T = double;
  std::size_t count = 500;  // the paper's particle
  for (int a = 1; a + 1 < argc; ++a)
    if (std::string(argv[a]) == "--count") count = std::strtoul(argv[a + 1], nullptr, 10);

  // 1. Pack. Giving both the count and the radius reproduces the paper's particle; give only
  //    one of them and the packer finds the other (as many as fit, or the largest radius).
  const crush::sphere_shape<T> shape(T(0.6e-3));  // d = 0.6 mm
  crush::packing_options<T> opt;
  opt.count = count;
  opt.radius = count == 500 ? T(0.03e-3) : T(0);  // 0: the largest radius at which `count` fit
  opt.seed = 1;                                    // the packing is a pure function of the seed
  const auto t0 = std::chrono::steady_clock::now();
  crush::packing_result<T> packed = crush::pack(shape, opt);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& rep = packed.report;
  std::printf("packed %zu sub-spheres of mean radius %.4g mm in %.2f s: solid fraction %.3f, "
              "smallest gap %.3g um\n",
              rep.n_spheres, rep.mean_radius * 1e3, seconds, rep.solid_fraction, -rep.max_overlap * 1e6);

  // 2. Bond: YADE's interactionDetectionFactor f = 1.1 (the default, docs/agglomerates.md).
  crush::agglomerate<T> grain = std::move(packed.grain);
  crush::detect_bonds(grain, crush::bond_rule<T>::interaction_factor(crush::default_interaction_factor<T>));

  // 3. The network at a glance. Z near 6 is the isostatic coordination of frictionless spheres.
  const crush::bond_report<T> br = crush::describe_bonds(grain);
  std::printf("%zu bonds, coordination Z = 2B/N = %.2f, %zu fragment(s), largest %zu, %zu unbonded\n",
              br.n_bonds, br.coordination, br.n_fragments, br.largest_fragment, br.unbonded);
  if (!br.connected) {
    // A loose sub-sphere carries nothing and would fall out: the tests use the largest fragment.
    grain = crush::keep_largest_fragment(grain);
    std::printf("kept the largest fragment: %zu sub-spheres, %zu bonds\n", grain.size(), grain.bond_count());
  }
  crush::require_connected(grain, "the bonded particle");  // throws if still not one piece

  // A bond length histogram in units of R1 + R2: all bonds lie in [gap-free contact, f].
  std::size_t hist[5] = {0, 0, 0, 0, 0};
  for (std::size_t b = 0; b < grain.bond_count(); ++b) {
    const T sum = grain.radii[grain.bonds[b].i] + grain.radii[grain.bonds[b].j];
    const T rel = grain.bond_length[b] / sum;  // in [1, 1.1)
    const int k = static_cast<int>((rel - T(1)) / T(0.02));
    ++hist[k < 0 ? 0 : (k > 4 ? 4 : k)];
  }
  std::printf("bond length / (R1+R2):");
  for (int k = 0; k < 5; ++k) std::printf("  [%.2f,%.2f) %zu", 1 + 0.02 * k, 1.02 + 0.02 * k, hist[k]);
  std::printf("\n");

  // 4. Files: CSV for crush and for reading back (exact digits), VTK for ParaView.
  crush::io::write_spheres_csv("particle_spheres.csv", grain);
  crush::io::write_bonds_csv("particle_bonds.csv", grain);
  crush::io::write_vtp("particle.vtp", grain);
  std::printf("wrote particle_spheres.csv, particle_bonds.csv, particle.vtp\n");

  // Reading them back gives the same grain (what `crush test --spheres --bonds` does).
  crush::agglomerate<T> again = crush::io::read_spheres_csv<T>("particle_spheres.csv");
  crush::io::read_bonds_csv<T>("particle_bonds.csv", again);
  return again.bond_count() == grain.bond_count() && again.size() == grain.size() ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "02_pack_and_bond: %s\n", e.what());
  return 1;
}
