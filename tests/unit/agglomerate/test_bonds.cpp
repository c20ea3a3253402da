// Tests of crush/agglomerate/{bonds,connectivity,cell_list}.hpp: cell list against brute force,
// bond rules, reference lengths, fragments and the connectedness checks.
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/core/random.hpp>

#include <catch2/catch.hpp>

#include <set>

using Catch::Matchers::Contains;

namespace {

crush::agglomerate<double> random_cloud(std::size_t n, double box, double r, double poly, std::uint64_t seed) {
  crush::random_engine g = crush::make_stream(seed, 0);
  crush::agglomerate<double> a;
  for (std::size_t i = 0; i < n; ++i) {
    a.centres.emplace_back(box * crush::uniform01<double>(g), box * crush::uniform01<double>(g), box * crush::uniform01<double>(g));
    a.radii.push_back(r * (1 + poly * (2 * crush::uniform01<double>(g) - 1)));
  }
  return a;
}

std::vector<crush::bond_pair> brute_force(const crush::agglomerate<double>& a, const crush::bond_rule<double>& rule) {
  std::vector<crush::bond_pair> out;
  for (std::uint32_t i = 0; i < a.size(); ++i)
    for (std::uint32_t j = i + 1; j < a.size(); ++j)
      if ((a.centres[i] - a.centres[j]).norm() < rule.cutoff(a.radii[i], a.radii[j])) out.push_back({i, j});
  return out;
}

}  // namespace

TEST_CASE("bonds: the cell list finds exactly the brute-force pairs", "[agglomerate][bonds]") {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    auto a = random_cloud(700, 1.0, 0.04, seed % 2 ? 0.5 : 0.0, seed);
    for (const auto& rule : {crush::bond_rule<double>::interaction_factor(1.0), crush::bond_rule<double>::interaction_factor(1.3),
                             crush::bond_rule<double>::gap(0.02)}) {
      crush::detect_bonds(a, rule);
      CHECK(a.bonds == brute_force(a, rule));
      for (std::size_t b = 0; b < a.bonds.size(); ++b)
        CHECK(a.bond_length[b] == (a.centres[a.bonds[b].i] - a.centres[a.bonds[b].j]).norm());
      a.validate();
    }
  }
  // A degenerate cloud (all on a line) and a sparse one exercise the grid's bounds and cap.
  crush::agglomerate<double> line;
  for (int i = 0; i < 50; ++i) {
    line.centres.emplace_back(0.019 * i, 0, 0);
    line.radii.push_back(0.01);
  }
  line.centres.emplace_back(1e3, 1e3, 1e3);  // far away: must not blow up the grid
  line.radii.push_back(0.01);
  crush::detect_bonds(line, crush::bond_rule<double>::interaction_factor(1.0));
  CHECK(line.bonds.size() == 49);
  CHECK(crush::describe_bonds(line).n_fragments == 2);
}

TEST_CASE("bonds: YADE's interaction factor and the gap rule", "[agglomerate][bonds]") {
  crush::agglomerate<double> a;
  a.centres = {{0, 0, 0}, {2.1, 0, 0}, {0, 2.3, 0}};
  a.radii = {1, 1, 1};
  crush::detect_bonds(a, crush::bond_rule<double>::interaction_factor(1.1));  // cutoff 2.2
  REQUIRE(a.bonds.size() == 1);
  CHECK(a.bonds[0] == crush::bond_pair{0, 1});
  CHECK(a.bond_length[0] == Approx(2.1));
  crush::detect_bonds(a, crush::bond_rule<double>::gap(0.35));  // surfaces within 0.35
  CHECK(a.bonds.size() == 2);
  CHECK_THROWS_WITH(crush::bond_rule<double>::interaction_factor(0.9), Contains("interaction factor") && Contains("0.9"));
  CHECK_THROWS_WITH(crush::bond_rule<double>::gap(-1.0), Contains("bond gap") && Contains("-1"));
  const auto r = crush::describe_bonds(a);
  CHECK(r.coordination == Approx(4.0 / 3.0));
  CHECK(r.connected);
}

TEST_CASE("connectivity: fragments, masks, and the connected-grain check", "[agglomerate][connectivity]") {
  crush::agglomerate<double> a;
  for (int i = 0; i < 6; ++i) {
    a.centres.emplace_back(2.0 * i, 0, 0);
    a.radii.push_back(1);
  }
  a.bonds = {{0, 1}, {1, 2}, {3, 4}};
  a.bond_length = {2, 2, 2};
  const auto c = crush::connected_components(a.size(), a.bonds);
  CHECK(c.count == 3);
  CHECK(c.label == std::vector<std::uint32_t>{0, 0, 0, 1, 1, 2});
  CHECK(c.largest() == 3);
  CHECK(c.singletons() == 1);
  a.radii[5] = 2;  // volume 8 against 1 + 1 + 1 for the largest-by-count fragment
  CHECK(crush::largest_fragment_volume_fraction(a.radii, c) == Approx(8.0 / 13.0));
  a.radii[5] = 1;
  const std::vector<bool> intact = {true, false, true};
  const auto d = crush::connected_components(a.size(), a.bonds, intact);
  CHECK(d.count == 4);
  CHECK(d.label == std::vector<std::uint32_t>{0, 0, 1, 2, 2, 3});
  // Reuse: same storage, no allocation once warm.
  crush::components out;
  crush::union_find uf;
  crush::connected_components(a.size(), a.bonds, intact, out, uf);
  const auto* p = out.label.data();
  crush::connected_components(a.size(), a.bonds, std::vector<std::uint8_t>{1, 1, 1}, out, uf);
  CHECK(out.label.data() == p);
  CHECK(out.count == 3);

  CHECK_THROWS_WITH(crush::require_connected(a), Contains("not connected: 3 fragments, the largest holds 3 of 6") && Contains("1 without any bond"));
  const auto big = crush::keep_largest_fragment(a);
  CHECK(big.size() == 3);
  CHECK(big.bonds.size() == 2);
  big.validate();
  CHECK_NOTHROW(crush::require_connected(big));
}
