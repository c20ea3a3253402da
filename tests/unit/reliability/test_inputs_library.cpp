// The input-validation table of docs/reliability.md, library entry points: shapes, packing,
// bonds, strengths, scenes, tests, solvers, time steps. Each refusal is a crush::invalid_argument
// (packing_error is one) whose message names the parameter and the value; nothing that is
// refused may run, hang, or return a number.
#include "../engine/engine_fixtures.hpp"

#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/cell_list.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/agglomerate/flaws.hpp>
#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/agglomerate/orientation.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/contact/hertz_mindlin.hpp>
#include <crush/contact/parallel_bond.hpp>
#include <crush/fixture/configured_test.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/fixture/rate_convergence.hpp>
#include <crush/solve/time_step.hpp>
#include <crush/stats/weibull_sample.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <catch2/catch.hpp>

#include <limits>

using namespace crush;
using Catch::Matchers::Contains;

namespace {

constexpr double nan_d = std::numeric_limits<double>::quiet_NaN();
constexpr double inf_d = std::numeric_limits<double>::infinity();

template <class T>
using yade_scene = scene<T, yade_features, yade_cohesive<T>, tension_or_shear>;

test_options<double> quick() {
  test_options<double> o;
  o.velocity = 0.05;
  o.max_strain = 0.05;
  return o;
}

// A user-defined strength law without a quantile (StrengthDistribution, not QuantileDistribution).
struct no_quantile {
  using value_type = double;
  template <class Engine>
  double sample(Engine& e) const { return uniform01<double>(e); }
  friend double cdf(const no_quantile&, double x) { return x < 0 ? 0 : x > 1 ? 1 : x; }
  friend double mean(const no_quantile&) { return 0.5; }
};

triangle_mesh<double> tetrahedron() {
  triangle_mesh<double> m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

}  // namespace

TEST_CASE("input: shapes", "[reliability][inputs][agglomerate]") {
  // Accepts: finite positive diameters, semi-axes and axis ratios; a mesh of >= 4 triangles with
  // finite vertices, indices in range and a non-zero enclosed volume (flipped if inward).
  CHECK_THROWS_WITH(sphere_shape<double>(0.0), Contains("sphere diameter must be finite and > 0, got 0 m"));
  CHECK_THROWS_WITH(sphere_shape<double>(nan_d), Contains("sphere diameter") && Contains("nan"));
  CHECK_THROWS_WITH(ellipsoid_shape<double>(1, -1, 1), Contains("ellipsoid semi-axis b must be finite and > 0, got -1 m"));
  CHECK_THROWS_WITH(ellipsoid_shape<double>::from_ratios(1e-3, 1, 1, inf_d), Contains("ellipsoid axis ratio c") && Contains("inf"));
  CHECK_NOTHROW(mesh_shape<double>(tetrahedron()));
  auto m = tetrahedron();
  m.triangles.pop_back();
  CHECK_THROWS_WITH(mesh_shape<double>(m), Contains("a closed surface needs at least 4 triangles, got 3"));
  m = tetrahedron();
  m.vertices[3].z() = nan_d;
  CHECK_THROWS_WITH(mesh_shape<double>(m), Contains("triangle mesh: vertex 3 is not finite"));
  m = tetrahedron();
  m.triangles[3][2] = 7;
  CHECK_THROWS_WITH(mesh_shape<double>(m), Contains("triangle 3 refers to vertex 7 of 4"));
  CHECK_THROWS_WITH(mesh_shape<double>::with_volume_diameter(m, 1e-3), Contains("triangle 3 refers to vertex 7 of 4"));
  m = tetrahedron();
  m.vertices[3] = {0.3, 0.3, 0};  // flat: four distinct triangles, no volume
  CHECK_THROWS_WITH(mesh_shape<double>(m), Contains("the enclosed volume is zero"));
  CHECK_THROWS_WITH(mesh_shape<double>::with_volume_diameter(tetrahedron(), -1.0), Contains("mesh grain diameter"));
  CHECK_THROWS_WITH(make_icosphere<double>(12), Contains("icosphere level must be in [0, 9], got 12"));
  CHECK_THROWS_WITH(make_icosphere<double>(1, 0.0), Contains("icosphere radius must be finite and > 0, got 0"));
  CHECK_THROWS_WITH(make_grain_mesh<double>(1, 1, 1, 0.5, 1), Contains("grain roughness amplitude must be in [0, 0.3], got 0.5"));
}

TEST_CASE("input: pack", "[reliability][inputs][agglomerate]") {
  // Accepts: radius (finite, >= 0) and/or count (1 to 5e7), polydispersity in [0, 0.9],
  // inflation in [1e-6, 0.1], on a shape whose volume is representable. Impossible requests
  // (packing_error, an invalid_argument) say what can be reached: tests/unit/agglomerate
  // "packing: impossible requests say what can be reached" (jammed and Kepler with measurement).
  const sphere_shape<double> s(0.6e-3);
  packing_options<double> o;
  CHECK_THROWS_WITH(pack(s, o), Contains("give the sub-sphere radius, the count, or both (both are 0)"));
  o.count = 10;
  o.radius = -1e-5;
  CHECK_THROWS_WITH(pack(s, o), Contains("sub-sphere radius must be finite and >= 0, got -1e-05 m"));
  o.radius = nan_d;
  CHECK_THROWS_WITH(pack(s, o), Contains("sub-sphere radius") && Contains("nan"));
  o.radius = 0;
  o.polydispersity = 0.95;
  CHECK_THROWS_WITH(pack(s, o), Contains("polydispersity must be in [0, 0.9], got 0.95"));
  o.polydispersity = 0;
  o.inflation = 0.5;
  CHECK_THROWS_WITH(pack(s, o), Contains("packing inflation must be in [1e-06, 0.1], got 0.5"));
  o.inflation = 2e-3;
  o.count = 50'000'001;
  CHECK_THROWS_WITH(pack(s, o), Contains("sub-sphere count must be <= 50000000, got 50000001"));
  o.count = 0;
  o.radius = 0.31e-3;
  CHECK_THROWS_AS(pack(s, o), packing_error);
  CHECK_THROWS_WITH(pack(s, o), Contains("does not fit in the grain: the largest ball inside it has radius 0.0003 m"));
  // Kepler with more than 20000 sub-spheres: refused at once with an estimate (no packing run).
  o.count = 30000;
  o.radius = 1e-5;  // would fill 30000 (1/30)^3 = 1.11 of the grain
  CHECK_THROWS_WITH(pack(s, o), Contains("Kepler-Hales") && Contains("(estimated at solid fraction 0.58)"));
  // Fixed here (docs/reliability.md): a radius alone that implies more than 5e7 sub-spheres was
  // an allocation of ~1e16 elements (std::bad_alloc) or a run of hours; a radius equal to the
  // inradius passed the fit check and failed later as a numerical_error; a grain whose volume
  // overflows gave NaN solid fractions and zero radii.
  o.count = 0;
  o.radius = 1e-9;
  CHECK_THROWS_WITH(pack(s, o), Contains("sub-sphere radius 1e-09 m is too small for this grain: about") &&
                                    Contains("more than 50000000"));
  o.radius = 0.3e-3;
  CHECK_THROWS_AS(pack(s, o), packing_error);
  o.radius = 0;
  o.count = 5;
  CHECK_THROWS_WITH(pack(sphere_shape<double>(1e300), o), Contains("the grain volume inf m^3") && Contains("not representable"));
  CHECK_THROWS_WITH(pack(sphere_shape<double>(1e-300), o), Contains("the grain volume 0 m^3"));
}

TEST_CASE("input: bond rules and detect_bonds", "[reliability][inputs][agglomerate]") {
  // Accepts: interaction factor f in [1, 2]; gap g finite and >= 0 (m). detect_bonds re-checks a
  // rule built by hand. Coincident sub-spheres are never bonded (no reference length).
  CHECK_THROWS_WITH(bond_rule<double>::interaction_factor(0.99), Contains("interaction factor must be in [1, 2], got 0.99"));
  CHECK_THROWS_WITH(bond_rule<double>::interaction_factor(nan_d), Contains("interaction factor") && Contains("nan"));
  CHECK_THROWS_WITH(bond_rule<double>::gap(-1e-6), Contains("bond gap must be finite and >= 0, got -1e-06 m"));
  agglomerate<double> a = test::chain<double>(3, 1e-5);
  bond_rule<double> r;
  r.value = 3;
  CHECK_THROWS_WITH(detect_bonds(a, r), Contains("interaction factor must be in [1, 2], got 3"));
  a.centres[1] = a.centres[0];
  a.centres[2] = {0, 0, 2e-5};  // touching both
  detect_bonds(a, bond_rule<double>::interaction_factor(1.1));
  CHECK(a.bonds == std::vector<bond_pair>{{0, 2}, {1, 2}});
  // The cell list under it: with a cell size of 0 its grid search (side x 1.25 until the grid is
  // small enough) could never end; NaN gives no grid at all.
  cell_list<double> cells;
  CHECK_THROWS_WITH(cells.build(a.centres, 0.0), Contains("cell list cell size must be finite and > 0, got 0 m"));
  CHECK_THROWS_WITH(cells.build(a.centres, nan_d), Contains("cell list cell size must be finite and > 0, got nan m"));
  CHECK_NOTHROW(cells.build(a.centres, 1e-5));
}

TEST_CASE("input: Weibull variates", "[reliability][inputs][stats]") {
  // The one-value sampler checks its parameters as the span one does (m = 0 gave inf or NaN).
  random_engine e = make_stream(1, 0);
  CHECK_THROWS_WITH(stats::sample_weibull(e, 0.0, 1.0), Contains("Weibull modulus m must be finite and > 0, got 0"));
  CHECK_THROWS_WITH(stats::sample_weibull(e, 2.0, -1.0), Contains("Weibull sigma0 must be finite and > 0, got -1"));
  CHECK(stats::sample_weibull(e, 2.0, 1.0) > 0.0);
}

TEST_CASE("input: connectivity, omission, orientation and seat", "[reliability][inputs][agglomerate]") {
  // require_connected: a grain with sub-spheres and one fragment; omit_sub_spheres: fraction in
  // [0, 1]; seat_stably: steps finite and > 0.
  agglomerate<double> empty;
  CHECK_THROWS_WITH(require_connected(empty), Contains("agglomerate has no sub-spheres"));
  auto a = test::chain<double>(4, 1e-5);
  a.bonds.pop_back();
  a.bond_length.pop_back();
  CHECK_THROWS_WITH(require_connected(a), Contains("not connected: 2 fragments, the largest holds 3 of 4 sub-spheres"));
  random_engine g = make_stream(1, 0);
  CHECK_THROWS_WITH(omit_sub_spheres(a, 1.5, g), Contains("omitted fraction must be in [0, 1], got 1.5"));
  CHECK_THROWS_WITH(omit_sub_spheres(a, nan_d, g), Contains("omitted fraction") && Contains("nan"));
  CHECK(omit_sub_spheres(a, 1.0, g).size() == 0);  // all omitted: an empty grain (crush pack refuses it)
  CHECK_THROWS_WITH(seat_stably(a, 0.0), Contains("seat first step must be finite and > 0, got 0 rad"));
  CHECK_THROWS_WITH(seat_stably(a, 0.2, -1.0), Contains("seat last step"));
}

TEST_CASE("input: strength distributions", "[reliability][inputs][strength]") {
  // Accepts: finite means and bounds, finite positive standard deviations, shapes and scales;
  // a truncated normal whose bound leaves mass above it. SD = 0 is not a normal law: use
  // constant (test_extremes "SD/Av = 0 ...").
  CHECK_THROWS_WITH(rectified_normal<double>(500e3, 0.0), Contains("rectified normal standard deviation must be finite and > 0, got 0"));
  CHECK_THROWS_WITH(rectified_normal<double>(inf_d, 1.0), Contains("rectified normal mean must be finite, got inf"));
  CHECK_THROWS_WITH(truncated_normal<double>(0, 1, 50), Contains("lower bound 50 leaves no mass above it"));
  CHECK_THROWS_WITH(truncated_normal<double>(0, 1, nan_d), Contains("truncated normal lower bound must be finite"));
  CHECK_THROWS_WITH(weibull<double>(-1, 1), Contains("Weibull shape must be finite and > 0, got -1"));
  CHECK_THROWS_WITH(weibull<double>(1, 0), Contains("Weibull scale must be finite and > 0, got 0"));
  CHECK_THROWS_WITH(uniform<double>(1, 1), Contains("uniform: upper bound must be > lower bound 1, got 1"));
  CHECK_THROWS_WITH(uniform<double>(0, inf_d), Contains("uniform upper bound must be finite"));
  CHECK_THROWS_WITH(constant<double>(nan_d), Contains("constant strength must be finite, got nan"));
  CHECK_THROWS_WITH(lognormal<double>(0, -1), Contains("lognormal log-standard deviation must be finite and > 0"));
  CHECK_THROWS_WITH(lognormal<double>::from_mean_sd(1, 0), Contains("lognormal standard deviation must be finite and > 0, got 0"));
}

TEST_CASE("input: bond strengths and sampling", "[reliability][inputs][strength]") {
  // bond_strengths: one finite, >= 0 normal and shear value per bond (validated by every scene);
  // a law that draws negative or infinite strengths is caught there, naming the bond.
  // one_draw needs laws with a quantile; cohesions need one value per bond.
  const auto a = test::chain<double>(3, 1e-5);
  bond_strengths<double> st{{1.0}, {1.0}};
  CHECK_THROWS_WITH(st.validate(2), Contains("bond strengths: 1 normal and 1 shear values for 2 bonds"));
  st = {{1.0, -2.0}, {1.0, 1.0}};
  CHECK_THROWS_WITH(st.validate(2), Contains("bond 1 normal strength must be finite and >= 0, got -2 N"));
  st = {{1.0, 1.0}, {nan_d, 1.0}};
  CHECK_THROWS_WITH(st.validate(2), Contains("bond 0 shear strength must be finite and >= 0, got nan N"));
  random_engine g = make_stream(1, 0);
  const auto neg = sample_bond_strengths(a, uniform<double>(-2, -1), uniform<double>(-2, -1), g);
  CHECK_THROWS_WITH(yade_scene<double>(a, neg, {}), Contains("bond 0 normal strength must be finite and >= 0"));
  CHECK_THROWS_WITH(strengths_from_cohesion(a, std::vector<double>{1}, std::vector<double>{1, 2}),
                    Contains("cohesions: 1 normal and 2 shear values for 2 bonds"));
  CHECK_NOTHROW(sample_bond_strengths(a, constant<double>(1), constant<double>(1), g, strength_draw::one_draw));
  CHECK_THROWS_WITH(sample_bond_strengths(a, no_quantile{}, no_quantile{}, g, strength_draw::one_draw),
                    Contains("strength_draw::one_draw needs distributions with a free quantile(d, p)"));
}

TEST_CASE("input: agglomerate::validate", "[reliability][inputs][agglomerate]") {
  // Every scene and test validates its agglomerate: one radius per centre, radii finite and > 0,
  // centres finite, bonds i < j < N sorted without repeats, one finite positive reference length
  // per bond, diameter finite and >= 0.
  auto a = test::chain<double>(3, 1e-5);
  CHECK_NOTHROW(a.validate());
  auto b = a;
  b.radii.pop_back();
  CHECK_THROWS_WITH(b.validate(), Contains("agglomerate: 3 centres but 2 radii"));
  b = a;
  b.radii[1] = 0;
  CHECK_THROWS_WITH(b.validate(), Contains("sub-sphere 1 radius must be finite and > 0, got 0 m"));
  b = a;
  b.centres[2].x() = inf_d;
  CHECK_THROWS_WITH(b.validate(), Contains("sub-sphere 2 centre is not finite"));
  b = a;
  b.bonds[1] = {2, 1};
  CHECK_THROWS_WITH(b.validate(), Contains("bond 1 (2, 1) must join two sub-spheres i < j < 3"));
  b = a;
  b.bonds[1] = b.bonds[0];
  CHECK_THROWS_WITH(b.validate(), Contains("bonds must be sorted by (i, j) without repeats"));
  b = a;
  b.bond_length[0] = -1;
  CHECK_THROWS_WITH(b.validate(), Contains("bond 0 reference length must be finite and > 0, got -1 m"));
  b = a;
  b.bond_length.pop_back();
  CHECK_THROWS_WITH(b.validate(), Contains("agglomerate: 2 bonds but 1 reference lengths"));
  b = a;
  b.diameter = nan_d;
  CHECK_THROWS_WITH(b.validate(), Contains("agglomerate: diameter must be finite and >= 0, got nan m"));
  CHECK_THROWS_WITH(yade_scene<double>(b, test::uniform_strengths(2, 1.0, 1.0), {}), Contains("diameter"));
  agglomerate<double> none;
  CHECK_THROWS_WITH(yade_scene<double>(none, {}, {}), Contains("scene: the agglomerate has no sub-spheres"));
  CHECK_THROWS_WITH(diametral_test<yade_scene<double>>(none, {}), Contains("the agglomerate has no sub-spheres"));
}

TEST_CASE("input: materials, laws and scene parameters", "[reliability][inputs][engine]") {
  // material: E finite > 0, ks/kn finite >= 0, density finite > 0, friction angle in [0, pi/2];
  // platen E > 0 (inf: rigid), platen friction in [0, pi/2), Verlet skin > 0; the laws' own
  // parameters (friction, moment factors, Hertz Poisson ratio, parallel-bond geometry).
  const auto a = test::chain<double>(3, 1e-5);
  const auto st = test::uniform_strengths(2, 1.0, 1.0);
  auto check = [&](auto mutate, const char* what) {
    yade_scene<double>::parameters p;
    mutate(p);
    CHECK_THROWS_WITH(yade_scene<double>(a, st, p), Contains(what));
    CHECK_THROWS_WITH(diametral_test<yade_scene<double>>(a, p, quick()), Contains(what));
  };
  check([](auto& p) { p.spheres.young = 0; }, "sub-sphere material Young's modulus must be finite and > 0, got 0 Pa");
  check([](auto& p) { p.spheres.young = inf_d; }, "sub-sphere material Young's modulus must be finite and > 0, got inf Pa");
  check([](auto& p) { p.spheres.poisson = -0.1; }, "stiffness ratio (poisson) must be finite and >= 0, got -0.1");
  check([](auto& p) { p.spheres.density = nan_d; }, "sub-sphere material density must be finite and > 0, got nan kg/m^3");
  check([](auto& p) { p.spheres.friction_angle = 2.0; }, "sub-sphere material friction angle must be in [0,");
  check([](auto& p) { p.platen_young = nan_d; }, "platen Young's modulus must be > 0, got nan Pa");
  check([](auto& p) { p.platen_young = -1; }, "platen Young's modulus must be > 0, got -1 Pa");
  check([](auto& p) { p.platen_friction_angle = -0.1; }, "platen friction angle must be in [0, 1.5707963], got -0.1 rad");
  check([](auto& p) { p.verlet_skin = 0; }, "Verlet skin fraction must be finite and > 0, got 0");
  // Fixed here: the laws' parameters were not validated (a negative friction coefficient or
  // moment stiffness ran silently).
  check([](auto& p) { p.bond.tan_friction = -1; }, "bond tan(friction angle) must be finite and >= 0, got -1");
  check([](auto& p) { p.bond.alpha_kr = nan_d; }, "bond alpha_kr must be finite and >= 0, got nan");
  check([](auto& p) { p.contact.tan_friction = inf_d; }, "contact tan(friction angle) must be finite and >= 0, got inf");
  using H = scene<double, yade_features, yade_cohesive<double>, tension_or_shear, hertz_mindlin<double>>;
  H::parameters hp;
  hp.contact.poisson_ratio = 0.5;
  CHECK_THROWS_WITH(H(a, st, hp), Contains("Hertz-Mindlin Poisson ratio must be in (-1, 0.5), got 0.5"));
  using P = scene<double, yade_features, parallel_bond<double>, tension_or_shear>;
  P::parameters pp;
  pp.bond.radius_multiplier = 0;
  CHECK_THROWS_WITH(P(a, st, pp), Contains("parallel bond radius multiplier must be finite and > 0, got 0"));
  pp = {};
  pp.bond.stiffness_ratio = -4;
  CHECK_THROWS_WITH(P(a, st, pp), Contains("parallel bond stiffness ratio kn/ks"));
  CHECK_NOTHROW(P(a, st, {}));
}

TEST_CASE("input: test_options", "[reliability][inputs][engine]") {
  // velocity finite > 0; dt finite >= 0 (0: dt_factor x P-wave, dt_factor finite > 0); stop_drop
  // and split_fraction in [0, 1]; post_peak_travel finite >= 0; max_strain finite > 0; diameter
  // finite >= 0; check_every >= 1.
  const auto a = test::chain<double>(3, 1e-5);
  auto check = [&](auto mutate, const char* what) {
    test_options<double> o = quick();
    mutate(o);
    CHECK_THROWS_WITH(diametral_test<yade_scene<double>>(a, {}, o), Contains(what));
  };
  check([](auto& o) { o.velocity = -1; }, "platen velocity must be finite and > 0, got -1 m/s");
  check([](auto& o) { o.velocity = nan_d; }, "platen velocity must be finite and > 0, got nan m/s");
  check([](auto& o) { o.dt = -1e-9; }, "time step must be finite and >= 0, got -1e-09 s");
  check([](auto& o) { o.dt_factor = 0; }, "time-step factor must be finite and > 0, got 0");
  check([](auto& o) { o.stop_drop = 1.5; }, "stop drop fraction must be in [0, 1], got 1.5");
  check([](auto& o) { o.split_fraction = nan_d; }, "split fraction must be in [0, 1], got nan");
  check([](auto& o) { o.post_peak_travel = -0.1; }, "post-peak travel must be finite and >= 0, got -0.1");
  check([](auto& o) { o.max_strain = 0; }, "maximum strain must be finite and > 0, got 0");
  check([](auto& o) { o.diameter = -1; }, "diameter must be finite and >= 0, got -1 m");
  check([](auto& o) { o.check_every = 0; }, "check_every must be >= 1 step, got 0");
}

TEST_CASE("input: time step and stability", "[reliability][inputs][engine]") {
  // A time step above the stability limit is refused with both numbers (tests/unit/engine
  // "a time step above the stability limit is refused, just below it accepted"; more in
  // test_extremes). Fixed here: local damping outside [0, 1) made the limit NaN, which nothing
  // exceeds, so the run went on and returned inf (lambda = -2) or 4e52 N (lambda = -0.5); a
  // stiffness that overflows (E R squared in YADE's harmonic mean) did the same.
  const auto a = test::cubic_block<double>(2, 2, 2, 1e-5);
  using LF = leapfrog<cundall_damping>;
  for (double lambda : {-2.0, -0.5, 1.0, nan_d})
    CHECK_THROWS_WITH(diametral_test<yade_scene<double>>(a, {}, quick(), LF{{lambda}}),
                      Contains("local damping coefficient must be in [0, 1)"));
  CHECK_NOTHROW(diametral_test<yade_scene<double>>(a, {}, quick(), LF{{0.0}}));
  yade_scene<float>::parameters pf;
  pf.spheres.young = 1e38f;  // E R = 1e33 N/m, its square overflows float
  CHECK_THROWS_WITH(diametral_test<yade_scene<float>>(test::cubic_block<float>(2, 2, 2, 1e-5f), pf),
                    Contains("the linearised stiffness of the scene is not finite"));
  CHECK_THROWS_WITH(p_wave_time_step(std::vector<double>{}, 1e8, 2650.0), Contains("p_wave_time_step: no sub-spheres"));
  CHECK_THROWS_WITH(p_wave_time_step(std::vector<double>{1e-5}, 0.0, 2650.0), Contains("Young's modulus must be finite and > 0"));
  CHECK_THROWS_WITH(p_wave_time_step(std::vector<double>{1e-5}, 1e8, -1.0), Contains("density must be finite and > 0"));
}

TEST_CASE("input: a test that cannot end is refused", "[reliability][inputs][engine]") {
  // Fixed here: with max_steps = 0 a run needing more than 1e12 loading steps to its cap (a
  // stiff or light material: E = 1e100 Pa gives dt = 7.7e-54 s; a platen at 1e-300 m/s; a FIRE
  // increment of 1e-300 d) ran forever. Refused, naming the count; max_steps > 0 allows it.
  const auto a = test::cubic_block<double>(2, 2, 2, 1e-5);
  yade_scene<double>::parameters stiff;
  stiff.spheres.young = 1e100;
  stiff.platen_young = inf_d;
  CHECK_THROWS_WITH(diametral_test<yade_scene<double>>(a, stiff, quick()),
                    Contains("loading steps to reach its displacement cap (more than 1e+12)"));
  auto o = quick();
  o.velocity = 1e-300;
  CHECK_THROWS_WITH(diametral_test<yade_scene<double>>(a, {}, o), Contains("raise the platen velocity"));
  o.max_steps = 100;  // bounded: allowed, and it ends by the step limit
  const diametral_test<yade_scene<double>> bounded(a, {}, o);
  CHECK(bounded.run(test::uniform_strengths(a.bond_count(), 1.0, 1.0)).reason == stop_reason::step_limit);
  fire_relaxation f;
  f.options.increment_strain = 1e-300;
  CHECK_THROWS_WITH((diametral_test<yade_scene<double>, fire_relaxation>(a, {}, quick(), f)), Contains("the FIRE increment"));
}

TEST_CASE("input: fire_options and test_setup", "[reliability][inputs][engine]") {
  // FIRE: increment and tolerance finite > 0, f_inc in [1, 10], f_dec in [0.01, 0.999],
  // alpha_start in [1e-6, 1], f_alpha in [0.5, 1], dt_max factor in [0.01, 1], max_iterations
  // >= 1; test_setup adds damping in [0, 0.99] and validates everything it holds.
  auto check = [](auto mutate, const char* what) {
    fire_options f;
    mutate(f);
    CHECK_THROWS_WITH(f.validate(), Contains(what));
    test_setup<double> s;
    s.fire = f;
    CHECK_THROWS_WITH(s.validate(), Contains(what));
  };
  check([](auto& f) { f.increment_strain = 0; }, "FIRE increment (strain) must be finite and > 0, got 0");
  check([](auto& f) { f.force_tolerance = nan_d; }, "FIRE force tolerance must be finite and > 0, got nan");
  check([](auto& f) { f.f_inc = 0.5; }, "FIRE f_inc must be in [1, 10], got 0.5");
  check([](auto& f) { f.f_dec = 1; }, "FIRE f_dec must be in [0.01, 0.999], got 1");
  check([](auto& f) { f.alpha_start = 0; }, "FIRE alpha_start must be in [1e-06, 1], got 0");
  check([](auto& f) { f.f_alpha = 0.1; }, "FIRE f_alpha must be in [0.5, 1], got 0.1");
  check([](auto& f) { f.dt_max_factor = 2; }, "FIRE dt_max factor must be in [0.01, 1], got 2");
  check([](auto& f) { f.max_iterations = 0; }, "FIRE max_iterations must be >= 1, got 0");
  test_setup<double> s;
  s.damping = 1;
  CHECK_THROWS_WITH(s.validate(), Contains("damping must be in [0, 0.99], got 1"));
  s = {};
  s.platen_young = 0;
  CHECK_THROWS_WITH(configured_test<double>(test::chain<double>(3, 1e-5), s), Contains("platen Young's modulus must be > 0"));
  s = {};
  s.test.velocity = 0;
  CHECK_THROWS_WITH(configured_test<double>(test::chain<double>(3, 1e-5), s), Contains("platen velocity"));
}

TEST_CASE("input: observers' sampling period", "[reliability][inputs][engine]") {
  // Fixed here: every = 0 was a modulo by zero (undefined behaviour) at the first step. Refused at
  // on_start, before any step, by the explicit fixture and the event solver alike.
  const auto a = test::chain<double>(3, 1e-5);
  const auto strengths = test::uniform_strengths(a.bond_count(), 1.0, 1.0);
  const diametral_test<yade_scene<double>> t(a, {}, quick());
  force_curve<double> curve;
  curve.every = 0;
  CHECK_THROWS_WITH(t.run(strengths, curve), Contains("force_curve: the sampling period 'every' must be >= 1 step, got 0"));
  CHECK(curve.points.empty());
  energy_recorder<double> energy;
  energy.every = 0;
  CHECK_THROWS_WITH(t.run(strengths, energy), Contains("energy_recorder: the sampling period 'every' must be >= 1 step, got 0"));
  curve.every = 1;
  CHECK_NOTHROW(t.run(strengths, curve));
  CHECK(!curve.points.empty());
}

TEST_CASE("input: converge_rate", "[reliability][inputs][engine]") {
  // At least one strength sample; start velocity and tolerance finite > 0; 1 to 30 halvings;
  // an explicit solver (FIRE is rate-free).
  const auto a = test::chain<double>(3, 1e-5);
  const std::vector<bond_strengths<double>> one{test::uniform_strengths(2, 1.0, 1.0)};
  test_setup<double> s;
  CHECK_THROWS_WITH(converge_rate<double>(a, {}, s, 0.05, 0.02), Contains("converge_rate: no strength sample given"));
  CHECK_THROWS_WITH(converge_rate<double>(a, one, s, -1.0, 0.02), Contains("rate-convergence start velocity must be finite and > 0"));
  CHECK_THROWS_WITH(converge_rate<double>(a, one, s, 0.05, 0.0), Contains("rate-convergence tolerance must be finite and > 0"));
  CHECK_THROWS_WITH(converge_rate<double>(a, one, s, 0.05, 0.02, 31), Contains("rate-convergence halvings must be in [1, 30], got 31"));
  s.integrator = integrator_kind::fire;
  CHECK_THROWS_WITH(converge_rate<double>(a, one, s, 0.05, 0.02), Contains("FIRE is rate-free"));
  s.integrator = integrator_kind::event;
  CHECK_THROWS_WITH(converge_rate<double>(a, one, s, 0.05, 0.02), Contains("the event solver is rate-free"));
}
