// Benchmarks of the explicit engine on the paper's particle (the 488 sub-spheres YADE packed,
// benchmarks/yade/data/paper_particle_spheres.csv): time per step, bond updates per second, and
// what each scene switch, law, scalar type and the batched bond loop cost. YADE's time on the same
// configuration is measured by benchmarks/yade/time_vs_crush.sh.
#include "yade/paper_particle.hpp"

#include <crush/agglomerate/bonds.hpp>
#include <crush/contact/hertz_mindlin.hpp>
#include <crush/contact/parallel_bond.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/solve/integrators.hpp>
#include <crush/solve/scene.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <benchmark/benchmark.h>

#include <map>
#include <string>

namespace {

using namespace crush;

template <class T>
const agglomerate<T>& paper_particle(double factor) {
  static std::map<double, agglomerate<T>> cache;
  auto it = cache.find(factor);
  if (it == cache.end()) {
    it = cache.emplace(factor, yade_data::paper_particle<T>(static_cast<T>(factor))).first;
  }
  return it->second;
}

/// A law identical to yade_cohesive that does not opt into the batched bond set: the scalar path.
template <class T>
struct yade_cohesive_scalar : yade_cohesive<T, false> {};

template <class Scene>
void run_steps(benchmark::State& state, double factor, bool breakable) {
  using T = typename Scene::value_type;
  const auto& g = paper_particle<T>(factor);
  typename Scene::parameters p;
  bond_strengths<T> st;
  if (breakable) {  // the paper's strengths, one sample
    auto eng = make_stream(1, 0);
    const rectified_normal<T> d(T(500e3), T(700e3));
    sample_bond_strengths(g, d, d, eng, st);
  } else {
    st.normal.assign(g.bond_count(), T(1e30));
    st.shear.assign(g.bond_count(), T(1e30));
  }
  Scene scene(g, st, p);
  scene.set_top_velocity(T(-1e-3));
  leapfrog<cundall_damping> lf;
  const T dt = T(0.5) * p_wave_time_step(g.radii, p.spheres.young, p.spheres.density);
  for (int k = 0; k < 2000; ++k) lf.step(scene, dt);  // past the flaws' breaks and the first contacts
  for (auto _ : state) lf.step(scene, dt);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * scene.bonds_active()));
  state.counters["bonds"] = static_cast<double>(scene.bonds_active());
  state.counters["contacts"] = static_cast<double>(scene.contacts_active());
  state.counters["us_per_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * 1e-6,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <class T, scene_features F, class Bond = yade_cohesive<T>, class Contact = linear_friction<T>>
using S = scene<T, F, Bond, tension_or_shear, Contact>;

constexpr scene_features rot_only{true, false, false, false};
constexpr scene_features with_friction{true, true, true, false};
constexpr scene_features with_gravity{true, true, false, true};

using yade_d = S<double, yade_features>;
using yade_scalar_d = S<double, yade_features, yade_cohesive_scalar<double>>;
using yade_f = S<float, yade_features>;
using minimal_d = S<double, minimal_features>;
using rot_only_d = S<double, rot_only>;
using friction_d = S<double, with_friction>;
using gravity_d = S<double, with_gravity>;
using moments_d = S<double, yade_features, yade_cohesive<double, true>>;
using parallel_d = S<double, yade_features, parallel_bond<double>>;
using hertz_d = S<double, yade_features, yade_cohesive<double>, hertz_mindlin<double>>;

template <class Scene>
void add(const char* name, double factor, bool breakable) {
  benchmark::RegisterBenchmark(name, [=](benchmark::State& st) { run_steps<Scene>(st, factor, breakable); });
}

// Registered in one place, in reading order.
const int registered = [] {
  // The YADE configuration: rotations, unbonded contacts, frictionless platens; unbreakable bonds
  // at interaction factor 1.1 (1449 bonds; YADE: 295 us/step) and 1.05 (1269 bonds).
  add<yade_d>("yade/f1.10/unbreakable", 1.10, false);
  add<yade_d>("yade/f1.05/unbreakable", 1.05, false);
  add<yade_d>("yade/f1.10/breakable", 1.10, true);
  // The scalar bond loop (a law that does not opt into the batched set): the cost of not batching.
  add<yade_scalar_d>("scalar_loop/f1.10/unbreakable", 1.10, false);
  add<yade_f>("float/f1.10/unbreakable", 1.10, false);
  // Scene switches.
  add<minimal_d>("switch/minimal", 1.10, false);
  add<rot_only_d>("switch/no_unbonded_contacts", 1.10, false);
  add<friction_d>("switch/platen_friction", 1.10, false);
  add<gravity_d>("switch/gravity", 1.10, false);
  // Laws.
  add<moments_d>("law/yade_moments", 1.10, false);
  add<parallel_d>("law/parallel_bond", 1.10, false);
  add<hertz_d>("law/hertz_contacts/breakable", 1.10, true);
  return 0;
}();

}  // namespace
