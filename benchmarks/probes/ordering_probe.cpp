// Probe (not built by CMake): the fill of the event solver's factor and the path cost of a bond's
// rank-k modification under the AMD node order (what crush uses) and under a geometric nested
// dissection, on the packings of the `count` study. docs/event-driven.md, "Larger grains, and the
// ordering". Reproduce with:
//   g++ -std=c++20 -O2 -Iinclude -isystem /usr/include/eigen3 benchmarks/probes/ordering_probe.cpp -o /tmp/ordering_probe
//   for a in "500 0.03e-3" "1000 0.025e-3" "2000 0.020e-3" "3000 0.017e-3"; do /tmp/ordering_probe $a; done
// Counts are in sphere (6 x 6 block) units: nnz = off-diagonal blocks of L; mean path = over the
// bonds, the sum of (column count + 1) from the bond's first column to the root of the tree.
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/solve/sparse_ldlt.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <vector>

using T = double;
using u32 = std::uint32_t;

struct sym {
  double nnz = 0;        // node-level off-diagonal block count
  double mean_path = 0;  // mean over bonds of sum of column counts from min node to root
  double max_col = 0;
};

sym analyse(std::size_t n, const std::vector<std::pair<u32, u32>>& edges, const std::vector<u32>& order) {
  std::vector<u32> rank(n);
  for (std::size_t k = 0; k < n; ++k) rank[order[k]] = static_cast<u32>(k);
  std::vector<std::vector<u32>> adj(n);
  for (auto [a, b] : edges) {
    u32 ra = rank[a], rb = rank[b];
    if (ra > rb) std::swap(ra, rb);
    adj[ra].push_back(rb);
  }
  std::vector<std::vector<u32>> col(n);
  std::vector<std::vector<u32>> children(n);
  std::vector<long> parent(n, -1);
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<u32> s = adj[j];
    for (u32 c : children[j])
      for (u32 r : col[c])
        if (r != j) s.push_back(r);
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
    col[j] = s;
    if (!s.empty()) {
      parent[j] = s.front();
      children[s.front()].push_back(static_cast<u32>(j));
    }
  }
  sym r;
  std::vector<double> cum(n, 0);  // path cost from j to root
  for (long j = static_cast<long>(n) - 1; j >= 0; --j)
    cum[j] = static_cast<double>(col[j].size() + 1) + (parent[j] >= 0 ? cum[parent[j]] : 0);
  for (std::size_t j = 0; j < n; ++j) {
    r.nnz += static_cast<double>(col[j].size());
    r.max_col = std::max(r.max_col, static_cast<double>(col[j].size()));
  }
  for (auto [a, b] : edges) r.mean_path += cum[std::min(rank[a], rank[b])];
  r.mean_path /= static_cast<double>(edges.size());
  return r;
}

struct nd {
  const std::vector<crush::vec3<T>>& x;
  const std::vector<std::vector<u32>>& nb;
  std::size_t leaf;
  std::vector<u32> out;
  std::vector<int> mark;  // part label during a split
  int label = 0;

  void order_leaf(const std::vector<u32>& s) {
    // AMD on the induced subgraph.
    std::vector<long> local(x.size(), -1);
    for (std::size_t k = 0; k < s.size(); ++k) local[s[k]] = static_cast<long>(k);
    std::vector<std::pair<u32, u32>> e;
    for (u32 a : s)
      for (u32 b : nb[a])
        if (local[b] >= 0 && a < b) e.emplace_back(static_cast<u32>(local[a]), static_cast<u32>(local[b]));
    const auto o = crush::amd_node_order(s.size(), e);
    for (u32 k : o) out.push_back(s[k]);
  }

  void run(std::vector<u32> s) {
    if (s.size() <= leaf) return order_leaf(s);
    // best plane: 3 axes x fractions
    std::size_t best_sep = s.size() + 1;
    std::vector<u32> bA, bB, bS;
    for (int ax = 0; ax < 3; ++ax) {
      std::vector<u32> t = s;
      std::sort(t.begin(), t.end(), [&](u32 a, u32 b) { return x[a][ax] < x[b][ax]; });
      for (double f : {0.4, 0.45, 0.5, 0.55, 0.6}) {
        const std::size_t cut = static_cast<std::size_t>(f * static_cast<double>(t.size()));
        ++label;
        for (std::size_t k = 0; k < t.size(); ++k) mark[t[k]] = k < cut ? 2 * label : 2 * label + 1;
        // separator: boundary of side A or of side B, the smaller
        std::vector<u32> sa, sb;
        for (u32 a : t) {
          if (mark[a] != 2 * label && mark[a] != 2 * label + 1) continue;
          bool cross = false;
          for (u32 b : nb[a])
            if ((mark[b] == 2 * label || mark[b] == 2 * label + 1) && mark[b] != mark[a]) cross = true;
          if (cross) (mark[a] == 2 * label ? sa : sb).push_back(a);
        }
        const std::vector<u32>& sep = sa.size() <= sb.size() ? sa : sb;
        // score: separator size, balanced
        const double bal = std::min(f, 1 - f) / 0.5;
        const std::size_t score = static_cast<std::size_t>(static_cast<double>(sep.size()) / bal);
        if (score < best_sep) {
          best_sep = score;
          bS = sep;
          std::vector<char> in(x.size(), 0);
          for (u32 a : sep) in[a] = 1;
          bA.clear();
          bB.clear();
          for (std::size_t k = 0; k < t.size(); ++k)
            if (!in[t[k]]) (k < cut ? bA : bB).push_back(t[k]);
        }
      }
    }
    run(bA);
    run(bB);
    order_leaf(bS);
  }
};

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: ordering_probe COUNT RADIUS_M\n");
    return 2;
  }
  std::size_t count = std::strtoul(argv[1], nullptr, 10);
  T radius = std::strtod(argv[2], nullptr);
  const crush::sphere_shape<T> shape(T(0.6e-3));
  crush::packing_options<T> opt;
  opt.count = count;
  opt.radius = radius;
  opt.seed = 1;
  auto packed = crush::pack(shape, opt);
  crush::agglomerate<T> grain = std::move(packed.grain);
  crush::detect_bonds(grain, crush::bond_rule<T>::interaction_factor(crush::default_interaction_factor<T>));
  grain = crush::keep_largest_fragment(grain);
  const std::size_t n = grain.size();
  std::vector<std::pair<u32, u32>> edges;
  std::vector<std::vector<u32>> nb(n);
  for (const auto& b : grain.bonds) {
    edges.emplace_back(b.i, b.j);
    nb[b.i].push_back(b.j);
    nb[b.j].push_back(b.i);
  }
  const auto amd = crush::amd_node_order(n, edges);
  const sym a = analyse(n, edges, amd);
  std::printf("n %zu bonds %zu\n", n, edges.size());
  std::printf("AMD      nnz %.0f  mean path %.0f  max col %.0f\n", a.nnz, a.mean_path, a.max_col);
  for (std::size_t leaf : {16, 32, 64, 128, 256}) {
    nd d{grain.centres, nb, leaf, {}, std::vector<int>(n, 0)};
    std::vector<u32> all(n);
    for (std::size_t k = 0; k < n; ++k) all[k] = static_cast<u32>(k);
    d.run(all);
    if (d.out.size() != n) std::printf("bad order size %zu\n", d.out.size());
    const sym s = analyse(n, edges, d.out);
    std::printf("ND %4zu  nnz %.0f (%.2f)  mean path %.0f (%.2f)  max col %.0f\n", leaf, s.nnz, s.nnz / a.nnz,
                s.mean_path, s.mean_path / a.mean_path, s.max_col);
  }
}
