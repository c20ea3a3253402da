// The campaign's file formats: results rows, campaign.json, summary.json, and the summary of
// degenerate campaigns.
#include "campaign_fixtures.hpp"

#include <catch2/catch.hpp>

#include <limits>

using namespace crush;

TEMPLATE_TEST_CASE("files: a results row reads back exactly", "[campaign][files]", float, double) {
  using T = TestType;
  campaign_row<T> r;
  r.index = 17;
  r.seed = stream_seed(1, 17);
  r.peak_force = T(1) / T(3);
  r.sigma = std::numeric_limits<T>::max() / T(7);
  r.displacement_at_peak = std::numeric_limits<T>::denorm_min();
  r.bonds_broken = 90;
  r.bonds_broken_tension = 50;
  r.bonds_broken_shear = 40;
  r.bonds_initial = 179;
  r.fragments = 3;
  r.largest_fragment_fraction = T(0.9833333333333333);
  r.steps = 123456789012ULL;
  r.reason = stop_reason::load_path_lost;
  r.n_spheres = 60;
  r.diameter = T(3e-4);
  const std::string line = format_result_row(r);
  REQUIRE(line.back() == '\n');
  CHECK(std::count(line.begin(), line.end(), ',') == std::count(results_header.begin(), results_header.end(), ','));
  const campaign_row<T> back = parse_result_row<T>(std::string_view(line).substr(0, line.size() - 1), "f", 2);
  CHECK(back.same_result(r));
  CHECK(format_result_row(back) == line);
  CHECK_THROWS_WITH(parse_result_row<T>("1,2,x,4,5,6,7,8,9,10,11,12,load_path_lost,14,15", "f.csv", 7),
                    Catch::Contains("f.csv:7:5") && Catch::Contains("peak_force_N"));
  CHECK_THROWS_WITH(parse_result_row<T>("1,2,3,4,5,6,7,8,9,10,11,12,melted,14,15", "f.csv", 7),
                    Catch::Contains("stop_reason"));
}

TEST_CASE("files: JSON values round trip and errors say where", "[campaign][files]") {
  using detail::json_value;
  json_value o = json_value::object();
  o.set("a", json_value::number(0.1));
  o.set("b", json_value::string("quote \" backslash \\ tab \t"));
  o.set("c", json_value::boolean(false));
  o.set("d", json_value::number(std::numeric_limits<double>::quiet_NaN()));  // null
  json_value arr = json_value::array();
  arr.push(json_value::number(std::uint64_t{18446744073709551615ULL}));
  arr.push(json_value::object());
  o.set("e", arr);
  for (int indent : {0, 2}) {
    const json_value back = detail::json_reader(o.dump(indent), "x").read();
    CHECK(back == o);
  }
  CHECK(o.find("d")->type == json_value::kind::null);
  CHECK_THROWS_WITH(detail::json_reader("{\n  \"a\": 1,\n  \"b\" 2\n}", "c.json").read(),
                    Catch::Contains("c.json:3:7") && Catch::Contains("expected ':'"));
  CHECK_THROWS_WITH(detail::json_reader("[1, 2", "c.json").read(), Catch::Contains("expected ']'"));
  CHECK_THROWS_WITH(detail::json_reader("{} x", "c.json").read(), Catch::Contains("after the JSON value"));
}

TEST_CASE("files: parameters compare by their exact text", "[campaign][files]") {
  campaign_parameters a, b;
  a.set("x", 0.1);
  a.set("name", "leapfrog");
  a.set("flag", true);
  b = a;
  CHECK_FALSE(campaign_parameters::compare(a, b, "w"));
  b.set("x", 0.1 + 1e-18);  // the same double (below half an ulp): the same text
  CHECK_FALSE(campaign_parameters::compare(a, b, "w"));
  b.set("x", 0.10000000000000002);
  auto m = campaign_parameters::compare(a, b, "w");
  REQUIRE(m);
  CHECK(m->key() == "x");
  b = a;
  b.set("new", 1);
  m = campaign_parameters::compare(a, b, "w");
  REQUIRE(m);
  CHECK(m->key() == "new");
  CHECK(m->stored() == "(absent)");
  m = campaign_parameters::compare(b, a, "w");
  REQUIRE(m);
  CHECK(m->given() == "(absent)");
  const auto back = campaign_parameters::from_json(detail::json_reader(a.to_json().dump(), "p").read(), "p");
  CHECK_FALSE(campaign_parameters::compare(a, back, "w"));
}

TEST_CASE("files: campaign.json records everything that makes the results", "[campaign][files]") {
  test::scratch_dir dir("json");
  auto design = test::packed60<double>();
  design.random_orientation();
  campaign_options o;
  o.tests = 2;
  o.seed = 9;
  o.threads = 1;
  o.out = dir.path;
  o.info.set("note", "a test");
  test_setup<double> s = test::fast_setup<double>();
  s.integrator = integrator_kind::verlet;
  const auto r = run_campaign(design, strength_pair<rectified_normal<double>, weibull<double>>{
                                          test::paper_law<double>(), weibull<double>(3, 1e6)},
                              s, o);
  const auto doc = detail::json_reader(test::read_text(dir / "campaign.json"), "campaign.json").read();
  CHECK(doc.find("format")->text == "crush-campaign/1");
  const auto* p = doc.find("parameters");
  REQUIRE(p);
  for (const char* key : {"scalar", "seed", "design.source", "design.shape", "design.diameter", "design.count",
                          "design.packing_seed", "design.bond_rule", "design.bond_value", "design.random_orientation",
                          "strength.normal.law", "strength.shear.law", "strength.shear.shape", "strength.draw",
                          "setup.young", "setup.solver", "setup.velocity", "setup.max_strain", "setup.stop_drop"})
    CHECK(p->find(key));
  CHECK(p->find("seed")->text == "9");
  CHECK(p->find("setup.solver")->text == "verlet");
  CHECK(p->find("design.packing_seed")->text == "7");
  CHECK(doc.find("info")->find("note")->text == "a test");
  const auto sum = detail::json_reader(test::read_text(dir / "summary.json"), "summary.json").read();
  for (const char* key : {"n_tests", "m", "sigma0", "m_bounds", "sigma0_bounds", "convergence", "parameters",
                          "wall_seconds", "threads", "anderson_darling", "ks_statistic"})
    CHECK(sum.find(key));
  CHECK(sum.find("n_tests")->text == "2");
  CHECK(r.summary.parameters.text("setup.solver") == "verlet");
}

namespace user_laws {
struct half_uniform {  // a StrengthDistribution that crush cannot describe by itself
  using value_type = double;
  double top = 1e6;
  double sample(crush::random_engine& g) const { return top * crush::uniform01<double>(g); }
};
inline double cdf(const half_uniform& d, double x) { return std::clamp(x / d.top, 0.0, 1.0); }
inline double mean(const half_uniform& d) { return d.top / 2; }
}  // namespace user_laws

TEST_CASE("files: a law crush cannot describe needs a label", "[campaign][files]") {
  static_assert(StrengthDistribution<user_laws::half_uniform> && StrengthModel<user_laws::half_uniform>);
  static_assert(!DescribedDistribution<user_laws::half_uniform>);
  const auto design = particle_design<double>::from_grain(test::small60());
  campaign_options o;
  o.tests = 2;
  CHECK_THROWS_WITH(describe_campaign(design, user_laws::half_uniform{}, test_setup<double>{}, o),
                    Catch::Contains("distribution_label"));
  o.distribution_label = "half-uniform 0-1 MPa";
  CHECK(describe_campaign(design, user_laws::half_uniform{}, test_setup<double>{}, o).text("strength.label") ==
        "half-uniform 0-1 MPa");
  o.threads = 1;
  const auto r = run_campaign(design, user_laws::half_uniform{}, test::fast_setup<double>(), o);
  CHECK(r.rows.size() == 2);
}

TEST_CASE("files: summaries of degenerate campaigns say why there is no fit", "[campaign][files]") {
  std::vector<campaign_row<double>> rows(1);
  rows[0].sigma = 1e4;
  auto s = summarize_campaign(rows, 3);
  CHECK_FALSE(s.fit);
  CHECK_THAT(s.fit_error, Catch::Contains("at least 2"));
  CHECK_FALSE(s.complete);
  CHECK(s.n_done == 1);
  const auto j = summary_json(s);
  CHECK(j.find("m")->type == detail::json_value::kind::null);
  CHECK(j.find("fit_error"));
  rows.resize(4);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    rows[k].index = k;
    rows[k].sigma = k == 2 ? 0.0 : 1e4 * static_cast<double>(k + 1);
  }
  rows.push_back(rows[0]);
  rows.back().index = 9;  // beyond n_tests: kept in the file, not in the statistics
  s = summarize_campaign(rows, 4);
  CHECK(s.complete);
  CHECK(s.n_zero == 1);
  CHECK(s.n_fitted == 3);
  REQUIRE(s.fit);
  CHECK(s.fit->n == 3);
}

TEST_CASE("files: describe_setup knows every field of test_setup", "[campaign][files]") {
  // campaign.json must record every setting that changes a result, or a resumed campaign could
  // mix results of two settings. describe_setup (crush/campaign/parameters.hpp) lists the fields
  // one by one; when a field is added to test_setup, test_options, fire_options, event_options or material,
  // these sizes change: add the field to describe_setup, then update the sizes here.
  CHECK(sizeof(material<double>) == 32);
  CHECK(sizeof(test_options<double>) == 88);
  CHECK(sizeof(fire_options) == 112);
  CHECK(sizeof(event_options<double>) == 80);
  CHECK(sizeof(test_setup<double>) == 352);
  // And each described field does change the description.
  const auto text = [](const test_setup<double>& s) {
    campaign_parameters p;
    describe_setup(s, p);
    return p.to_json().dump(0);
  };
  const test_setup<double> base;
  test_setup<double> s = base;
  s.test.split_fraction = 0.7;
  CHECK(text(s) != text(base));
  s = base;
  s.test.post_peak_travel = 0.02;
  CHECK(text(s) != text(base));
  s = base;
  s.test.break_flaws_at_onset = true;
  CHECK(text(s) != text(base));
  s = base;
  s.integrator = integrator_kind::fire;
  const std::string fire = text(s);
  s.fire.force_tolerance *= 2;
  CHECK(text(s) != fire);
  s.fire.force_tolerance = base.fire.force_tolerance;
  s.fire.committed_history = !base.fire.committed_history;
  CHECK(text(s) != fire);
  s.fire.committed_history = base.fire.committed_history;
  s.fire.dynamic_avalanche = !base.fire.dynamic_avalanche;
  CHECK(text(s) != fire);
  s = base;
  s.seat = true;
  CHECK(text(s) != text(base));
  s = base;
  s.integrator = integrator_kind::event;
  const std::string event = text(s);
  CHECK(event != text(base));
  s.event.avalanche = avalanche_rule::all_overloaded;
  CHECK(text(s) != event);
  s.event.avalanche = avalanche_rule::most_overloaded;
  s.event.broken = broken_bond_rule::contact;
  CHECK(text(s) != event);
}
