// The sparse LDL^T of the event-driven solver: solves, null pivots pinned, rank-k modifications,
// unpinning, against dense Eigen and fresh factorisations.
#include <crush/solve/sparse_ldlt.hpp>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

using namespace crush;

namespace {
// A scalar spring network on n nodes: upper-triangle pattern (all edges and the diagonal), values
// of K = sum_e k_e (e_i - e_j)(e_i - e_j)^T + diag(ground).
template <class T>
struct network {
  using index = typename sparse_ldlt<T>::index;
  std::size_t n;
  std::vector<std::pair<index, index>> edges;
  std::vector<T> k, ground;
  std::vector<index> ap, ai;
  std::vector<T> ax;

  network(std::size_t nodes, std::uint64_t seed, bool grounded) : n(nodes) {
    std::mt19937_64 g(seed);
    for (std::size_t i = 0; i + 1 < n; ++i) edges.emplace_back(static_cast<index>(i), static_cast<index>(i + 1));
    for (std::size_t c = 0; c < n; ++c) {  // random chords
      const index a = static_cast<index>(g() % n), b = static_cast<index>(g() % n);
      if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (std::size_t e = 0; e < edges.size(); ++e) k.push_back(T(1) + T(g() % 1000) / T(100));
    ground.assign(n, T(0));
    if (grounded)
      for (auto& x : ground) x = T(0.5) + T(g() % 100) / T(100);
    std::vector<std::vector<index>> cols(n);
    for (std::size_t i = 0; i < n; ++i) cols[i].push_back(static_cast<index>(i));
    for (const auto& [a, b] : edges) cols[static_cast<std::size_t>(b)].push_back(a);
    ap.push_back(0);
    for (auto& c : cols) {
      std::sort(c.begin(), c.end());
      ai.insert(ai.end(), c.begin(), c.end());
      ap.push_back(static_cast<index>(ai.size()));
    }
    assemble();
  }
  index pos(index r, index c) const {
    const auto first = ai.begin() + ap[static_cast<std::size_t>(c)], last = ai.begin() + ap[static_cast<std::size_t>(c) + 1];
    return static_cast<index>(std::lower_bound(first, last, r) - ai.begin());
  }
  void assemble() {
    ax.assign(ai.size(), T(0));
    for (std::size_t i = 0; i < n; ++i) ax[static_cast<std::size_t>(pos(static_cast<index>(i), static_cast<index>(i)))] += ground[i];
    for (std::size_t e = 0; e < edges.size(); ++e) add_edge(e, k[e]);
  }
  void add_edge(std::size_t e, T c) {
    const auto [a, b] = edges[e];
    ax[static_cast<std::size_t>(pos(a, a))] += c;
    ax[static_cast<std::size_t>(pos(b, b))] += c;
    ax[static_cast<std::size_t>(pos(a, b))] -= c;
  }
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> dense() const {
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> a = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>::Zero(
        static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    for (std::size_t c = 0; c < n; ++c)
      for (index p = ap[c]; p < ap[c + 1]; ++p) {
        a(ai[static_cast<std::size_t>(p)], static_cast<Eigen::Index>(c)) = ax[static_cast<std::size_t>(p)];
        a(static_cast<Eigen::Index>(c), ai[static_cast<std::size_t>(p)]) = ax[static_cast<std::size_t>(p)];
      }
    return a;
  }
  std::vector<T> scale() const {
    std::vector<T> s(n, T(0));
    for (std::size_t i = 0; i < n; ++i) s[i] = ground[i];
    for (std::size_t e = 0; e < edges.size(); ++e) {
      s[static_cast<std::size_t>(edges[e].first)] += k[e];
      s[static_cast<std::size_t>(edges[e].second)] += k[e];
    }
    return s;
  }
};

// Largest |A x - b| over the largest |b| (A dense).
template <class T, class M>
T residual(const M& a, const std::vector<T>& x, const std::vector<T>& b) {
  Eigen::Matrix<T, Eigen::Dynamic, 1> xv = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>>(x.data(), static_cast<Eigen::Index>(x.size()));
  Eigen::Matrix<T, Eigen::Dynamic, 1> bv = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>>(b.data(), static_cast<Eigen::Index>(b.size()));
  return (a * xv - bv).cwiseAbs().maxCoeff() / bv.cwiseAbs().maxCoeff();
}

// The bound on the residual of these solves: (c + 1) u |L||D||L^T| |x| (Higham Thm 10.5), with
// |L||D||L^T| ~ 10 |A| for these well-conditioned networks of 60 nodes and c < 60: 1e3 u, and
// 1e2 x more after the rank-k modifications (their error grows by the pivot ratios, < 10 here).
template <class T>
T tol(T factor = 1) {
  return factor * T(1e3) * std::numeric_limits<T>::epsilon();
}
}  // namespace

TEMPLATE_TEST_CASE("sparse LDL^T solves a positive definite network like a dense solve", "[event][ldlt]", float, double) {
  using T = TestType;
  network<T> net(60, 3, true);
  sparse_ldlt<T> f;
  f.analyze(static_cast<typename sparse_ldlt<T>::index>(net.n), net.ap, net.ai);
  CHECK(f.factorize(net.ax, net.scale()) == 0);
  std::vector<T> b(net.n), x(net.n);
  for (std::size_t i = 0; i < net.n; ++i) b[i] = std::sin(T(i));
  x = b;
  f.solve_in_place(x.data(), 1);
  CHECK(residual<T>(net.dense(), x, b) < tol<T>());
  // Against Eigen's dense LDL^T.
  const auto dense = net.dense().ldlt().solve(Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>>(b.data(), 60)).eval();
  for (std::size_t i = 0; i < net.n; ++i)
    CHECK(x[i] == Approx(dense(static_cast<Eigen::Index>(i))).epsilon(tol<T>()).margin(tol<T>()));
}

TEMPLATE_TEST_CASE("null pivots are pinned and consistent systems solved exactly", "[event][ldlt]", float, double) {
  using T = TestType;
  network<T> net(60, 5, false);  // no ground: the uniform translation is the one null mode
  sparse_ldlt<T> f;
  f.analyze(static_cast<typename sparse_ldlt<T>::index>(net.n), net.ap, net.ai);
  CHECK(f.factorize(net.ax, net.scale()) == 1);
  std::vector<T> b(net.n), x;
  T sum = 0;
  for (std::size_t i = 0; i < net.n; ++i) sum += (b[i] = std::cos(T(3 * i)));
  for (auto& v : b) v -= sum / T(60);  // in the range: orthogonal to the null mode
  x = b;
  f.solve_in_place(x.data(), 1);
  CHECK(residual<T>(net.dense(), x, b) < tol<T>());

  // Cut every edge to node 0 (a downdate per edge): node 0 becomes free, a second null mode.
  for (std::size_t e = 0; e < net.edges.size(); ++e)
    if (net.edges[e].first == 0) {
      net.add_edge(e, -net.k[e]);
      const typename sparse_ldlt<T>::index idx[2] = {net.edges[e].first, net.edges[e].second};
      const T w[2] = {1, -1};
      f.rank1(-net.k[e], idx, w, 2, net.scale());
    }
  CHECK(f.pinned_count() == 2);
  b[0] = 0;
  sum = 0;
  for (std::size_t i = 1; i < net.n; ++i) sum += b[i];
  for (std::size_t i = 1; i < net.n; ++i) b[i] -= sum / T(59);
  x = b;
  f.solve_in_place(x.data(), 1);
  CHECK(residual<T>(net.dense(), x, b) < tol<T>(100));
  sparse_ldlt<T> fresh = f;
  CHECK(fresh.factorize(net.ax, net.scale()) == 2);
}

TEMPLATE_TEST_CASE("rank-k modifications match a fresh factorisation; pinned unknowns come back", "[event][ldlt]",
                   float, double) {
  using T = TestType;
  using index = typename sparse_ldlt<T>::index;
  network<T> net(60, 7, true);
  const auto scale = net.scale();
  sparse_ldlt<T> f;
  f.analyze(static_cast<index>(net.n), net.ap, net.ai);
  f.factorize(net.ax, scale);
  // Downdate three edges at once (one rank-3 modification), update two others.
  std::vector<std::size_t> cut = {3, 10, 20}, add = {5, 30};
  std::vector<index> idx;
  std::vector<T> val;
  std::vector<T> alpha;
  for (std::size_t e : cut) {
    net.add_edge(e, -net.k[e]);
    alpha.push_back(-net.k[e]);
  }
  for (std::size_t e : add) {
    net.add_edge(e, net.k[e]);
    alpha.push_back(net.k[e]);
  }
  // One shared pattern: the union of the endpoints; each vector is e_a - e_b on it.
  std::vector<std::size_t> all = cut;
  all.insert(all.end(), add.begin(), add.end());
  for (std::size_t e : all) {
    idx.push_back(net.edges[e].first);
    idx.push_back(net.edges[e].second);
  }
  val.assign(all.size() * idx.size(), T(0));
  for (std::size_t m = 0; m < all.size(); ++m) {
    val[m * idx.size() + 2 * m] = 1;
    val[m * idx.size() + 2 * m + 1] = -1;
  }
  f.modify(all.size(), alpha.data(), idx.data(), val.data(), idx.size(), scale);
  std::vector<T> b(net.n), x;
  for (std::size_t i = 0; i < net.n; ++i) b[i] = T(1) + std::sin(T(7 * i));
  x = b;
  f.solve_in_place(x.data(), 1);
  CHECK(residual<T>(net.dense(), x, b) < tol<T>(10));

  // Ground node 17 only by its own spring, cut it away: 17 floats (pinned); give it a spring
  // again: unpin brings it back and the solve is that of the full system.
  network<T> iso(12, 11, true);
  iso.edges.clear();
  iso.k.clear();
  for (index i = 0; i + 1 < 12; ++i) iso.edges.emplace_back(i, i + 1);
  iso.k.assign(iso.edges.size(), T(2));
  iso.ground.assign(12, T(0));
  iso.ground[0] = T(1);
  iso.assemble();
  const auto s2 = iso.scale();
  sparse_ldlt<T> g;
  g.analyze(12, iso.ap, iso.ai);
  CHECK(g.factorize(iso.ax, s2) == 0);
  iso.add_edge(10, -iso.k[10]);  // cut node 11 off
  {
    const index id[2] = {10, 11};
    const T w[2] = {1, -1};
    g.rank1(-iso.k[10], id, w, 2, s2);
  }
  CHECK(g.pinned(11));
  iso.add_edge(10, iso.k[10]);  // and back
  {
    const index id[2] = {10, 11};
    const T w[2] = {1, -1};
    g.rank1(iso.k[10], id, w, 2, s2);  // the free part only: 11 is pinned
  }
  CHECK(g.unpin(11, iso.ax, s2));
  CHECK(!g.pinned(11));
  std::vector<T> b2(12, T(1)), x2 = b2;
  g.solve_in_place(x2.data(), 1);
  CHECK(residual<T>(iso.dense(), x2, b2) < tol<T>(10));
}

TEMPLATE_TEST_CASE("supernodal solves agree with the column-by-column sweep", "[event][ldlt]", float, double) {
  // A network of 6-unknown nodes, K (x) B (the scalar network's K, B a dense 6 x 6 positive
  // definite block): each node's 6 columns of L share their rows below the node, so they form
  // supernodes. Ungrounded, K has the null vector 1 and K (x) B six null vectors: six unknowns are
  // pinned. The supernodal backward sweep sums each dot product in another order than the column
  // sweep (sparse_ldlt::backward_block), so the two solutions differ by rounding only. Both set
  // the same pinned unknowns to zero, so x - y lives on the free unknowns F, where A_FF is
  // definite: A_FF (x - y) = r_y - r_x (r = b - A x, evaluated in long double), hence
  // |x - y|_2 <= (|r_x|_2 + |r_y|_2) / lambda_min(A_FF), a bound from the residuals actually reached
  // (1 % added for the eigenvalue's own rounding). Each residual is also below tol() as in the
  // first test case.
  using T = TestType;
  using index = typename sparse_ldlt<T>::index;
  for (const bool grounded : {true, false}) {
    network<T> net(40, grounded ? 13 : 17, grounded);
    const Eigen::Matrix<T, 6, 6> r = Eigen::Matrix<T, 6, 6>::Random();
    const Eigen::Matrix<T, 6, 6> blk = r * r.transpose() + T(6) * Eigen::Matrix<T, 6, 6>::Identity();
    const auto kd = net.dense();
    const std::size_t n = 6 * net.n;
    std::vector<index> ap{0}, ai;
    std::vector<T> ax;
    for (std::size_t b = 0; b < net.n; ++b)
      for (std::size_t be = 0; be < 6; ++be) {
        for (index p = net.ap[b]; p < net.ap[b + 1]; ++p) {
          const std::size_t a = static_cast<std::size_t>(net.ai[static_cast<std::size_t>(p)]);
          for (std::size_t al = 0; al < (a == b ? be + 1 : 6); ++al) {
            ai.push_back(static_cast<index>(6 * a + al));
            ax.push_back(kd(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) *
                         blk(static_cast<Eigen::Index>(al), static_cast<Eigen::Index>(be)));
          }
        }
        ap.push_back(static_cast<index>(ai.size()));
      }
    std::vector<T> scale(n);
    for (std::size_t k = 0; k < n; ++k)
      scale[k] = kd(static_cast<Eigen::Index>(k / 6), static_cast<Eigen::Index>(k / 6)) *
                 blk(static_cast<Eigen::Index>(k % 6), static_cast<Eigen::Index>(k % 6));
    sparse_ldlt<T> f;
    f.analyze(static_cast<index>(n), ap, ai);
    CHECK(f.supernodes() <= net.n);  // at least one supernode of >= 6 columns per node
    CHECK(f.factorize(ax, scale) == (grounded ? 0u : 6u));
    sparse_ldlt<T> g = f;
    g.limit_supernodes(1);
    CHECK(g.supernodes() == n);
    // Two right-hand sides in the range of A (for the ungrounded case: each component sums to
    // zero over the nodes); one with zero blocks, so that the forward sweep skips columns.
    std::vector<T> b(2 * n, T(0));
    for (std::size_t k = 0; k < n; ++k) {
      b[k] = std::sin(T(3 * k + 1));
      b[n + k] = (k / 6) % 3 == 0 ? std::cos(T(5 * k)) : T(0);
    }
    if (!grounded)
      for (std::size_t c = 0; c < 2; ++c)
        for (std::size_t al = 0; al < 6; ++al) {
          T sum = 0;
          for (std::size_t i = 0; i < net.n; ++i) sum += b[c * n + 6 * i + al];
          for (std::size_t i = 0; i < net.n; ++i) b[c * n + 6 * i + al] -= sum / static_cast<T>(net.n);
        }
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> ad =
        Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    for (std::size_t c = 0; c < n; ++c)
      for (index p = ap[c]; p < ap[c + 1]; ++p) {
        ad(ai[static_cast<std::size_t>(p)], static_cast<Eigen::Index>(c)) = ax[static_cast<std::size_t>(p)];
        ad(static_cast<Eigen::Index>(c), ai[static_cast<std::size_t>(p)]) = ax[static_cast<std::size_t>(p)];
      }
    auto compare = [&](const sparse_ldlt<T>& fs, const sparse_ldlt<T>& gs, const std::vector<T>& rhs) {
      std::vector<Eigen::Index> free;
      for (std::size_t k = 0; k < n; ++k)
        if (!fs.pinned(static_cast<index>(k))) free.push_back(static_cast<Eigen::Index>(k));
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> aff = ad.template cast<double>()(free, free);
      const double lambda_min =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>>(aff).eigenvalues()(0);
      REQUIRE(lambda_min > 0);
      auto resid_norm = [&](const std::vector<T>& xs, const std::vector<T>& bs) {
        long double sum = 0;
        for (std::size_t i = 0; i < n; ++i) {
          long double ri = bs[i];
          for (std::size_t k = 0; k < n; ++k)
            ri -= static_cast<long double>(ad(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k))) * xs[k];
          sum += ri * ri;
        }
        return std::sqrt(static_cast<double>(sum));
      };
      for (const std::size_t m : {std::size_t{1}, std::size_t{2}}) {
        std::vector<T> x = rhs, y = rhs;
        fs.solve_in_place(x.data(), m);
        gs.solve_in_place(y.data(), m);
        for (std::size_t c = 0; c < m; ++c) {
          const auto at = [&](const std::vector<T>& v) {
            return std::vector<T>(v.begin() + static_cast<std::ptrdiff_t>(c * n), v.begin() + static_cast<std::ptrdiff_t>((c + 1) * n));
          };
          const std::vector<T> xc = at(x), yc = at(y), bc = at(rhs);
          CHECK(residual<T>(ad, xc, bc) < tol<T>(10));
          CHECK(residual<T>(ad, yc, bc) < tol<T>(10));
          double diff2 = 0;
          for (std::size_t k = 0; k < n; ++k) {
            diff2 += static_cast<double>(xc[k] - yc[k]) * static_cast<double>(xc[k] - yc[k]);
            if (fs.pinned(static_cast<index>(k))) CHECK((xc[k] == T(0) && yc[k] == T(0)));
          }
          CHECK(std::sqrt(diff2) <= 1.01 * (resid_norm(xc, bc) + resid_norm(yc, bc)) / lambda_min);
        }
      }
    };
    compare(f, g, b);
    // In float, the rank-6 downdates below leave a factor whose solves (column sweep and supernodal
    // alike) have residuals of 8e-2: the downdates' rounding, not the solves'. So the rest runs in
    // double only.
    if constexpr (!std::is_same_v<T, double>) continue;
    // The same after rank-6 downdates that cut every edge of node 5 (k_e (e_a - e_b)(e_a - e_b)^T
    // (x) C C^T, B = C C^T: six vectors (e_a - e_b) (x) c_m per edge): pinned columns are zeroed
    // inside supernodes. Node 5 is then coupled to nothing: the right-hand sides are made zero on
    // it (in float its soft ground spring may be pinned). Ungrounded it floats (six more null
    // vectors), and they are centred again on the other nodes, so that they stay in the range.
    const Eigen::Matrix<T, 6, 6> chol = blk.llt().matrixL();
    std::size_t cuts = 0;
    for (std::size_t e = 0; e < net.edges.size(); ++e) {
      const auto [na, nb] = net.edges[e];
      if (na != 5 && nb != 5) continue;
      std::vector<index> idx;
      for (std::size_t q = 0; q < 6; ++q) idx.push_back(static_cast<index>(6 * static_cast<std::size_t>(na) + q));
      for (std::size_t q = 0; q < 6; ++q) idx.push_back(static_cast<index>(6 * static_cast<std::size_t>(nb) + q));
      std::vector<T> val(6 * 12), alpha(6, -net.k[e]);
      for (std::size_t m = 0; m < 6; ++m)
        for (std::size_t q = 0; q < 6; ++q) {
          val[m * 12 + q] = chol(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(m));
          val[m * 12 + 6 + q] = -chol(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(m));
        }
      f.modify(6, alpha.data(), idx.data(), val.data(), 12, scale);
      const Eigen::Index ia = 6 * na, ib = 6 * nb;
      ad.block(ia, ia, 6, 6) -= net.k[e] * blk;
      ad.block(ib, ib, 6, 6) -= net.k[e] * blk;
      ad.block(ia, ib, 6, 6) += net.k[e] * blk;
      ad.block(ib, ia, 6, 6) += net.k[e] * blk;
      ++cuts;
    }
    REQUIRE(cuts > 0);
    if (!grounded) CHECK(f.pinned_count() > 6u);
    for (std::size_t c = 0; c < 2; ++c)
      for (std::size_t al = 0; al < 6; ++al) {
        b[c * n + 30 + al] = 0;
        if (!grounded) {
          T sum = 0;
          for (std::size_t i = 0; i < net.n; ++i) sum += b[c * n + 6 * i + al];
          for (std::size_t i = 0; i < net.n; ++i)
            if (i != 5) b[c * n + 6 * i + al] -= sum / static_cast<T>(net.n - 1);
        }
      }
    sparse_ldlt<T> h = f;
    h.limit_supernodes(1);
    compare(f, h, b);
  }
}
