// 06_custom_contact_law: write your own bond law and failure criterion and run them in the
// same diametral-test fixture, unchanged.
//
// Usage: example_06_custom_contact_law. Prints the peak force and the breaks of one test of the
// 60-sub-sphere grain, same bond strengths, under {YADE's law, ours} x {tension-or-shear, ours}.
// A bond law satisfies crush::BondLaw (crush/contact/concepts.hpp): value_type, params_type,
// bond_type (per-bond constants), state_type (per-bond history) and six static functions.
// A failure criterion satisfies crush::FailureCriterion (crush/contact/failure.hpp): it maps a
// crush::bond_demand (tension, shear, their capacities) to a failure_mode. docs/contact-laws.md
// walks through this file.
#include <crush/agglomerate/orientation.hpp>
#include <crush/contact/concepts.hpp>
#include <crush/contact/failure.hpp>
#include <crush/contact/kinematics.hpp>
#include <crush/contact/material.hpp>
#include <crush/contact/yade_cohesive.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/io/agglomerate_csv.hpp>
#include <crush/solve/integrators.hpp>
#include <crush/solve/scene.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>
#include <type_traits>

namespace my {

/// An elastic-brittle bond: linear normal spring kn = E R* (R* = harmonic mean radius), shear
/// spring ks = ratio x kn, no friction; a broken bond is removed (unlike YADE's, which keeps a
/// frictional contact after a shear break). The shear force is incremental, as in YADE.
template <std::floating_point T>
struct brittle_bond {
  using value_type = T;
  static constexpr const char* name = "brittle_bond";
  struct params_type {
    T shear_ratio = T(0.25);  // ks / kn
    void validate() const { crush::require_non_negative("brittle bond shear ratio", shear_ratio); }
  };
  struct bond_type {                          // kn, ks in N/m; the adhesions (capacities) in N
    T kn = 0, ks = 0, normal_adhesion = 0, shear_adhesion = 0;  // the names the scene looks for
  };
  struct state_type {
    crush::vec3<T> normal = crush::vec3<T>::UnitZ();
    crush::vec3<T> shear_force = crush::vec3<T>::Zero();
    T reference_overlap = 0;  // force-free start: bonding moves nothing
  };

  static bond_type make_bond(const crush::material<T>& m1, T r1, const crush::material<T>& m2, T r2,
                             T normal_strength, T shear_strength, const params_type& p) noexcept {
    const T kn = T(2) * m1.young * m2.young * r1 * r2 / (m1.young * r1 + m2.young * r2);  // = E R for equal spheres
    return {kn, p.shear_ratio * kn, normal_strength, shear_strength};
  }
  static state_type make_state(const crush::pair_kinematics<T>& k, const params_type&) noexcept {
    const T dist = crush::pair_distance(k.d);
    return {k.d / dist, crush::vec3<T>::Zero(), k.r1 + k.r2 - dist};
  }
  template <class Criterion>
  static crush::pair_response<T> step(const params_type&, bond_type& b, state_type& s,
                                      const crush::pair_kinematics<T>& k, T dt, const Criterion& criterion) {
    crush::pair_response<T> r;
    // The geometry every pair law needs (normal, overlap, shear increment), as YADE computes it.
    const crush::pair_geometry<T> g = crush::compute_pair_geometry(k, s.normal, dt);
    s.normal = g.normal;
    const T fn = b.kn * (g.overlap - s.reference_overlap);  // > 0 in compression
    crush::rotate_tangential(s.shear_force, g);              // carry Fs into the new tangent plane
    s.shear_force -= b.ks * g.shear_increment;
    // Ask the criterion; any FailureCriterion works here, the shipped ones and ours.
    const crush::failure_mode mode =
        criterion(crush::bond_demand<T>{-fn, b.normal_adhesion, s.shear_force.norm(), b.shear_adhesion});
    if (mode != crush::failure_mode::intact) {
      r.broke = mode;
      r.remove = true;  // the scene drops the pair; if the spheres meet again they are a contact
      return r;
    }
    r.force1 = -fn * g.normal - s.shear_force;               // on sphere 1; sphere 2 gets -force1
    const crush::vec3<T> nxf = -g.normal.cross(s.shear_force);
    r.torque1 = g.arm1 * nxf;                                // lever arms R - u_n/2
    r.torque2 = g.arm2 * nxf;
    return r;
  }
  static T elastic_energy(const bond_type& b, const state_type& s, T overlap) noexcept {
    const T fn = b.kn * (overlap - s.reference_overlap);
    return T(0.5) * fn * fn / b.kn + (b.ks > T(0) ? T(0.5) * s.shear_force.squaredNorm() / b.ks : T(0));
  }
  static crush::pair_stiffness<T> stiffness(const bond_type& b, const state_type&) noexcept { return {b.kn, b.ks, 0, 0}; }
  static bool intact(const state_type&) noexcept { return true; }  // a broken bond is removed at once
};

/// An elliptic interaction of tension and shear: breaks when (t/tc)^2 + (s/sc)^2 >= 1 (t > 0),
/// or s/sc >= 1 in compression. A zero capacity makes its term infinite (a flaw).
struct elliptic {
  template <std::floating_point T>
  crush::failure_mode operator()(const crush::bond_demand<T>& d) const noexcept {
    auto ratio = [](T demand, T capacity) {
      return demand <= T(0) ? T(0) : capacity > T(0) ? demand / capacity : std::numeric_limits<T>::infinity();
    };
    const T rt = ratio(d.tension, d.tension_capacity), rs = ratio(d.shear, d.shear_capacity);
    if (rt * rt + rs * rs < T(1)) return crush::failure_mode::intact;
    return rt >= rs ? crush::failure_mode::tension : crush::failure_mode::shear;
  }
};

}  // namespace my

static_assert(crush::BondLaw<my::brittle_bond<double>>);
static_assert(crush::FailureCriterion<my::elliptic, double>);
using T = double;

// The same fixture for any law and criterion: only the scene's template arguments change.
template <class Law, class Criterion>
crush::test_result<T> run_one(const crush::agglomerate<T>& grain, const crush::bond_strengths<T>& strengths) {
  using scene = crush::scene<T, crush::yade_features, Law, Criterion>;
  crush::test_options<T> opts;
  opts.velocity = T(0.01);   // m/s (example 05)
  opts.max_strain = T(0.05);
  const crush::diametral_test<scene, crush::leapfrog<crush::cundall_damping>> test(grain, typename scene::parameters{}, opts);
  const crush::test_result<T> r = test.run(strengths);
  std::printf("%-22s %-18s peak %.4g N  sigma %7.0f Pa  broken %3zu (%3zu tension, %3zu shear)  %s\n", Law::name,
              std::is_same_v<Criterion, my::elliptic> ? "elliptic (ours)" : "tension-or-shear", r.peak_force, r.sigma,
              r.bonds_broken, r.bonds_broken_tension, r.bonds_broken_shear, crush::to_string(r.reason));
  return r;
}

int main() try {
  const std::string dir = std::string(CRUSH_SOURCE_DIR) + "/tests/data/grains/";
  crush::agglomerate<T> grain = crush::io::read_spheres_csv<T>(dir + "small60_spheres.csv");
  crush::io::read_bonds_csv<T>(dir + "small60_bonds.csv", grain);
  // Between frictionless platens a grain resting on one sub-sphere rolls away when squeezed:
  // rotate it to a stable seat first (a local minimum of its height; DESIGN.md 3, item 7).
  crush::seat_stably(grain);
  crush::random_engine engine = crush::make_stream(3, 0);
  const crush::rectified_normal<T> law_pa(T(500e3), T(700e3));
  const crush::bond_strengths<T> strengths = crush::sample_bond_strengths(grain, law_pa, law_pa, engine);

  // For reference, YADE's law with moments: without them (the four lines after it) the network left
  // after the flaws break is a mechanism and carries far less (docs/engine.md). A law of your own
  // gets moments as yade_cohesive<T, true> does (orientations in the state, needs_orientation).
  run_one<crush::yade_cohesive<T, true>, crush::tension_or_shear>(grain, strengths);
  const auto a = run_one<crush::yade_cohesive<T>, crush::tension_or_shear>(grain, strengths);
  const auto b = run_one<crush::yade_cohesive<T>, my::elliptic>(grain, strengths);
  const auto c = run_one<my::brittle_bond<T>, crush::tension_or_shear>(grain, strengths);
  const auto d = run_one<my::brittle_bond<T>, my::elliptic>(grain, strengths);

  // The elliptic rule breaks a bond whenever tension-or-shear does (each of its terms alone
  // reaches 1 there) and sometimes earlier; both laws carried a load.
  return a.peak_force > 0 && b.peak_force > 0 && c.peak_force > 0 && d.peak_force > 0 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "06_custom_contact_law: %s\n", e.what());
  return 1;
}
