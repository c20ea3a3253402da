// 05_single_test: one diametral compression test with the explicit DEM engine (YADE's leapfrog
// with Cundall damping), watched by observers: the force-displacement curve, the break log and
// VTK frames for ParaView.
//
// Usage: example_05_single_test [--full]
//   default: the 60-sub-sphere test grain (tests/data/grains/small60_*), platen at 0.01 m/s
//            (a few seconds);
//   --full:  the paper's particle (500 sub-spheres, 0.6 mm) at the paper's 0.1 mm/s: several
//            minutes per test with moments (docs/engine.md).
// Writes force_curve.csv (displacement_m, force_top_N, force_bottom_N, bonds_intact),
// breaks.csv and frame_NNN.vtp (ParaView: open the series, Glyph by "radius", colour by
// fragment_id; the bonds are lines with "intact" 0/1).
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/orientation.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/contact/failure.hpp>
#include <crush/contact/yade_cohesive.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/fixture/observers.hpp>
#include <crush/io/agglomerate_csv.hpp>
#include <crush/io/vtk.hpp>
#include <crush/solve/integrators.hpp>
#include <crush/solve/scene.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

using T = double;

// An observer is any object with some of on_start / on_step / on_break / on_end
// (crush/fixture/observers.hpp). This one writes a VTK frame every `every` steps: the grain at its
// current positions, with each bond marked intact or broken.
struct vtk_frames {
  std::uint64_t every = 1000;
  crush::agglomerate<T> grain;  // the reference grain; positions are replaced frame by frame
  int written = 0;

  template <class Scene>
  void on_step(const Scene& scene, const crush::step_info<T>& s) {
    if (s.step % every != 0) return;
    crush::agglomerate<T> now = grain;
    for (std::size_t k = 0; k < now.size(); ++k) now.centres[k] = scene.particles().position(k);
    crush::io::vtp_state state;
    state.bond_intact = scene.bond_intact_mask();
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.vtp", written++);
    crush::io::write_vtp(name, now, state);
  }
};

int main(int argc, char** argv) try {
  const bool full = argc > 1 && std::string(argv[1]) == "--full";

  // The grain: read from CSV (what `crush pack` writes), or the paper's particle packed here.
  crush::agglomerate<T> grain;
  if (full) {
    crush::packing_options<T> o;
    o.count = 500;
    o.radius = T(0.03e-3);
    grain = crush::pack(crush::sphere_shape<T>(T(0.6e-3)), o).grain;
    crush::detect_bonds(grain, crush::bond_rule<T>::interaction_factor(T(1.1)));
  } else {
    const std::string dir = std::string(CRUSH_SOURCE_DIR) + "/tests/data/grains/";
    grain = crush::io::read_spheres_csv<T>(dir + "small60_spheres.csv");
    crush::io::read_bonds_csv<T>(dir + "small60_bonds.csv", grain);
  }

  // Between frictionless platens a grain resting on one sub-sphere rolls away when squeezed:
  // rotate it to a stable seat first (a local minimum of its height; DESIGN.md 3, item 7).
  crush::seat_stably(grain);

  // The test is a composition of compile-time policies:
  //   scene features (rotations, unbonded contacts, ...), the bond law (YADE's cohesive law with
  //   bending and twisting moments: without them the grain left after its flaws break is a
  //   mechanism, docs/engine.md), the failure criterion, and the integrator.
  using law = crush::yade_cohesive<T, /*Moments=*/true>;
  using scene = crush::scene<T, crush::yade_features, law, crush::tension_or_shear>;
  using test = crush::diametral_test<scene, crush::leapfrog<crush::cundall_damping>>;

  scene::parameters params;          // YADE defaults: E = 100 MPa, ks/kn = 0.25, 2650 kg/m^3
  crush::test_options<T> opts;       // dt = 0.5 x YADE's P-wave step, stop rules of DESIGN.md 3
  opts.velocity = full ? T(1e-4) : T(0.01);  // m/s; the paper: 0.1 mm/s
  opts.max_strain = full ? T(0.1) : T(0.05);
  const test t(grain, params, opts);  // computes the time step and checks it against the
                                      // stability limit of the linearised grain
  std::printf("%zu sub-spheres, %zu bonds, d = %.3g mm; dt = %.3g s (stability limit %.3g s)\n", grain.size(),
              grain.bond_count(), t.diameter() * 1e3, t.time_step(), t.stability_limit_seconds());

  // One sample of bond strengths (N): the paper's rectified N(500 kPa, 700 kPa) x min(R1,R2)^2.
  crush::random_engine engine = crush::make_stream(/*seed=*/3, /*test=*/0);
  const crush::rectified_normal<T> law_pa(T(500e3), T(700e3));
  const crush::bond_strengths<T> strengths = crush::sample_bond_strengths(grain, law_pa, law_pa, engine);

  // Observers, bundled by reference.
  crush::force_curve<T> curve;
  curve.every = full ? 2000 : 50;
  crush::break_log<T> breaks;
  vtk_frames frames{full ? 20000u : 2000u, grain, 0};
  const crush::test_result<T> r = t.run(strengths, crush::observers(curve, breaks, frames));

  std::printf("peak force %.4g N at %.3g um: sigma = F/d^2 = %.4g Pa\n", r.peak_force, r.displacement_at_peak * 1e6,
              r.sigma);
  std::printf("%llu steps in %.2f s; stopped by %s; %zu of %zu bonds broke (%zu tension, %zu shear); "
              "%zu fragments, the largest %.0f %% of the mass\n",
              static_cast<unsigned long long>(r.steps), r.wall_seconds, crush::to_string(r.reason), r.bonds_broken,
              r.bonds_initial, r.bonds_broken_tension, r.bonds_broken_shear, r.fragments,
              100 * r.largest_fragment_fraction);

  std::ofstream fc("force_curve.csv");
  fc << "displacement_m,force_top_N,force_bottom_N,bonds_intact\n";
  for (const auto& p : curve.points)
    fc << p.displacement << ',' << p.force_top << ',' << p.force_bottom << ',' << p.bonds_intact << '\n';
  std::ofstream bl("breaks.csv");
  bl << "bond,step,displacement_m,mode,x,y,z\n";
  for (const auto& b : breaks.events)
    bl << b.bond << ',' << b.step << ',' << b.displacement << ',' << crush::to_string(b.mode) << ','
       << b.position.x() << ',' << b.position.y() << ',' << b.position.z() << '\n';
  std::printf("wrote force_curve.csv (%zu points), breaks.csv (%zu breaks), %d VTK frames\n", curve.points.size(),
              breaks.events.size(), frames.written);

  // What must hold whatever the seed: the grain carried a load, and every break was logged once.
  return r.peak_force > T(0) && breaks.events.size() == r.bonds_broken ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "05_single_test: %s\n", e.what());
  return 1;
}
