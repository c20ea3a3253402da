// crush/solve/sparse_ldlt.hpp: sparse LDL^T of a symmetric positive semi-definite matrix of fixed
// pattern: symbolic analysis once; numeric factorisation that pins null-pivot (floppy) unknowns on
// the fly; rank-1 updates and downdates in place; solves. Sources: T. A. Davis, "Algorithm 849: A
// concise sparse Cholesky factorization package", ACM TOMS 31 (2005) 587 (elimination tree, up-looking
// LDL^T); P. E. Gill, G. H. Golub, W. Murray, M. A. Saunders, "Methods for modifying matrix
// factorizations", Math. Comp. 28 (1974) 505, method C1; T. A. Davis, W. W. Hager, "Modifying a
// sparse Cholesky factorization", SIAM J. Matrix Anal. Appl. 20 (1999) 606 (the etree path);
// N. J. Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed. (2002), Thm 10.5 (the
// rounding bound behind the pivot tolerance).
#pragma once

#include <crush/core/error.hpp>

#include <Eigen/Core>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

namespace crush {

/// A fill-reducing order of the nodes of a graph (approximate minimum degree, Eigen's AMD:
/// Amestoy, Davis & Duff 1996). `edges` are node pairs; returns order[k] = the node eliminated k-th.
/// Used on the sphere graph of a grain, each node then standing for its 6 unknowns.
inline std::vector<std::uint32_t> amd_node_order(std::size_t nodes,
                                                 const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  std::vector<std::uint32_t> order(nodes);
  if (nodes == 0) return order;
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(2 * edges.size() + nodes);
  for (std::size_t k = 0; k < nodes; ++k) t.emplace_back(static_cast<int>(k), static_cast<int>(k), 1.0);
  for (const auto& [a, b] : edges) {
    t.emplace_back(static_cast<int>(a), static_cast<int>(b), 1.0);
    t.emplace_back(static_cast<int>(b), static_cast<int>(a), 1.0);
  }
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> g(static_cast<int>(nodes), static_cast<int>(nodes));
  g.setFromTriplets(t.begin(), t.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> pinv;
  Eigen::AMDOrdering<int> amd;
  amd(g, pinv);  // as in Eigen's SimplicialCholesky: the matrix factorised is P A P^T, P = pinv^-1
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p = pinv.inverse();
  for (std::size_t k = 0; k < nodes; ++k) order[static_cast<std::size_t>(p.indices()(static_cast<Eigen::Index>(k)))] =
      static_cast<std::uint32_t>(k);
  return order;
}

/// LDL^T of a symmetric positive semi-definite n x n matrix A stored by its upper triangle in
/// compressed columns (column k holds rows i <= k, the diagonal included), already ordered.
///
/// Null pivots. A pivot d_k at or below `pivot_tolerance() * scale_k` (scale_k: a fixed reference
/// magnitude of unknown k, e.g. its diagonal with every spring present) means that unknown k
/// depends on the earlier ones: the leading block is singular (a floppy mode). The unknown is then
/// *pinned*: its row and column are dropped, as if A had none, and solves return x_k = 0. For a
/// right-hand side in the range of A (every load of a displacement-controlled test is) the result
/// solves the full system, and the pinned unknowns only choose one solution among many.
/// Rounding makes the computed pivot of a truly null direction of order (c + 1) u scale_k, c the
/// largest row count of L and u the unit roundoff (Higham 2002, Thm 10.5); the default tolerance
/// is 2^10 times that bound (see docs/event-driven.md for the measured gap between the two kinds).
template <std::floating_point T>
class sparse_ldlt {
 public:
  using index = std::int32_t;  ///< type of unknown indices and pattern positions (as in Eigen's AMD)

  /// An empty factorisation; call analyze() first.
  sparse_ldlt() = default;

  /// Symbolic analysis of the pattern (elimination tree, column counts; Davis 2005, ldl_symbolic).
  void analyze(index n, std::vector<index> col_ptr, std::vector<index> row_idx) {
    if (n < 0 || col_ptr.size() != static_cast<std::size_t>(n) + 1)
      throw invalid_argument(detail::cat("sparse_ldlt: column pointer array has ", col_ptr.size(), " entries for ",
                                         n, " columns"));
    n_ = n;
    ap_ = std::move(col_ptr);
    ai_ = std::move(row_idx);
    const std::size_t un = static_cast<std::size_t>(n);
    parent_.assign(un, -1);
    lnz_.assign(un, 0);
    flag_.assign(un, -1);
    diag_pos_.assign(un, -1);
    for (index k = 0; k < n; ++k) {
      flag_[uz(k)] = k;
      for (index p = ap_[uz(k)]; p < ap_[uz(k) + 1]; ++p) {
        index i = ai_[uz(p)];
        if (i > k || i < 0)
          throw invalid_argument(detail::cat("sparse_ldlt: entry (", i, ", ", k, ") is not in the upper triangle"));
        if (i == k) {
          diag_pos_[uz(k)] = p;
          continue;
        }
        for (; flag_[uz(i)] != k; i = parent_[uz(i)]) {
          if (parent_[uz(i)] == -1) parent_[uz(i)] = k;
          ++lnz_[uz(i)];
          flag_[uz(i)] = k;
        }
      }
      if (diag_pos_[uz(k)] < 0) throw invalid_argument(detail::cat("sparse_ldlt: column ", k, " has no diagonal entry"));
    }
    // Rows of the upper triangle (the entries right of the diagonal), for unpin.
    arp_.assign(un + 1, 0);
    for (index c = 0; c < n; ++c)
      for (index p = ap_[uz(c)]; p < ap_[uz(c) + 1]; ++p)
        if (ai_[uz(p)] < c) ++arp_[uz(ai_[uz(p)]) + 1];
    for (std::size_t k = 0; k < un; ++k) arp_[k + 1] += arp_[k];
    arc_.assign(uz(arp_[un]), 0);
    arv_.assign(uz(arp_[un]), 0);
    {
      std::vector<index> next(arp_.begin(), arp_.end() - 1);
      for (index c = 0; c < n; ++c)
        for (index p = ap_[uz(c)]; p < ap_[uz(c) + 1]; ++p) {
          const index r = ai_[uz(p)];
          if (r >= c) continue;
          arc_[uz(next[uz(r)])] = c;
          arv_[uz(next[uz(r)]++)] = p;
        }
    }
    lp_.assign(un + 1, 0);
    for (std::size_t k = 0; k < un; ++k) lp_[k + 1] = lp_[k] + lnz_[k];
    li_.assign(uz(lp_[un]), 0);
    lx_.assign(uz(lp_[un]), T(0));
    d_.assign(un, T(0));
    y_.assign(un, T(0));
    pattern_.assign(un, 0);
    pinned_.assign(un, 0);
    work_.assign(max_rank * un, T(0));
    mark_.assign(un, 0);
    // Largest row count of L (the number of terms summed into one pivot).
    std::vector<index> row_count(un, 0);
    std::fill(flag_.begin(), flag_.end(), -1);
    max_row_count_ = 0;
    for (index k = 0; k < n; ++k) {
      flag_[uz(k)] = k;
      index len = 0;
      for (index p = ap_[uz(k)]; p < ap_[uz(k) + 1]; ++p)
        for (index i = ai_[uz(p)]; flag_[uz(i)] != k; i = parent_[uz(i)]) {
          flag_[uz(i)] = k;
          ++len;
        }
      max_row_count_ = std::max(max_row_count_, len);
    }
    find_supernodes(max_super);  // the solves read a supernode's row indices once
    tolerance_ = default_tolerance();
    factorized_ = false;
  }

  /// Number of supernodes of the pattern (runs of columns with nested rows, at most `max_super`
  /// wide) that the solves go through; n if none is wider than one column.
  std::size_t supernodes() const noexcept { return super_.empty() ? 0 : super_.size() - 1; }
  /// The widest supernode the solves use.
  static constexpr std::size_t max_super = 8;
  /// Splits the supernodes to at most `width` columns (1..max_super; analyze() uses max_super).
  /// Width 1 is the plain column-by-column sweep, kept for tests and benchmarks. The width changes
  /// the order in which the backward sweep sums (solve_rhs), so solves at different widths agree
  /// to rounding, not bit for bit.
  void limit_supernodes(std::size_t width) {
    if (width < 1 || width > max_super)
      throw invalid_argument(detail::cat("sparse_ldlt: supernode width ", width, " outside 1..", max_super));
    find_supernodes(width);
  }

  /// Number of unknowns n.
  index size() const noexcept { return n_; }
  /// Entries of L below the diagonal (the pattern's fill included).
  std::size_t factor_nonzeros() const noexcept { return li_.size(); }
  /// The multiply-adds of one numeric factorisation, the sum over L's columns of c (c + 1), c the
  /// column's count (the up-looking LDL^T of Davis 2005 does about that many): a cost model that
  /// depends on the pattern only, never on a clock.
  double factorization_work() const noexcept {
    double w = 0;
    for (const index c : lnz_) w += static_cast<double>(c) * static_cast<double>(c + 1);
    return w;
  }
  /// Largest row count of L below the diagonal: c of the rounding bound on a pivot.
  index max_row_count() const noexcept { return max_row_count_; }
  /// Column pointers of A's upper-triangle pattern, as given to analyze() (n + 1 entries).
  const std::vector<index>& column_pointers() const noexcept { return ap_; }
  /// Row indices of A's upper-triangle pattern, as given to analyze(); values arrays follow them.
  const std::vector<index>& row_indices() const noexcept { return ai_; }
  /// Position in the value array of the diagonal entry of column k.
  index diagonal_position(index k) const noexcept { return diag_pos_[uz(k)]; }

  /// 2^10 (c + 1) u: the rounding bound on a null pivot (Higham Thm 10.5) with a safety factor.
  T default_tolerance() const noexcept {
    return T(1024) * static_cast<T>(max_row_count_ + 1) * std::numeric_limits<T>::epsilon() / T(2);
  }
  /// The relative null-pivot tolerance: a pivot <= this x scale_k pins unknown k.
  T pivot_tolerance() const noexcept { return tolerance_; }
  /// Sets the null-pivot tolerance (> 0; analyze() resets it to default_tolerance()). Applies to
  /// the next factorize, modify and unpin.
  void set_pivot_tolerance(T tol) {
    require_positive("pivot tolerance", tol);
    tolerance_ = tol;
  }

  /// Numeric factorisation of the matrix with values `ax` (same layout as the pattern), pinning
  /// every unknown whose pivot is <= tolerance * scale[k] (up-looking LDL^T, Davis 2005).
  /// Returns the number of pinned unknowns.
  std::size_t factorize(const std::vector<T>& ax, const std::vector<T>& scale) {
    check_values(ax, scale);
    const std::size_t un = static_cast<std::size_t>(n_);
    std::fill(flag_.begin(), flag_.end(), -1);
    std::fill(pinned_.begin(), pinned_.end(), std::uint8_t{0});
    pinned_count_ = 0;
    for (index k = 0; k < n_; ++k) {
      y_[uz(k)] = T(0);
      index top = n_;
      flag_[uz(k)] = k;
      lnz_[uz(k)] = 0;
      for (index p = ap_[uz(k)]; p < ap_[uz(k) + 1]; ++p) {
        index i = ai_[uz(p)];
        y_[uz(i)] += ax[uz(p)];
        index len = 0;
        for (; flag_[uz(i)] != k; i = parent_[uz(i)]) {
          pattern_[uz(len++)] = i;
          flag_[uz(i)] = k;
        }
        while (len > 0) pattern_[uz(--top)] = pattern_[uz(--len)];
      }
      T dk = y_[uz(k)];
      y_[uz(k)] = T(0);
      const index first = top;
      for (; top < n_; ++top) {
        const index i = pattern_[uz(top)];
        const T yi = y_[uz(i)];
        y_[uz(i)] = T(0);
        const index p2 = lp_[uz(i)] + lnz_[uz(i)];
        T lki = T(0);
        if (!pinned_[uz(i)]) {
          for (index p = lp_[uz(i)]; p < p2; ++p) y_[uz(li_[uz(p)])] -= lx_[uz(p)] * yi;
          lki = yi / d_[uz(i)];
          dk -= lki * yi;
        }
        li_[uz(p2)] = k;
        lx_[uz(p2)] = lki;
        ++lnz_[uz(i)];
      }
      if (!(dk > tolerance_ * scale[uz(k)])) {  // a null pivot (or NaN): pin k, drop its row
        pin_row(k, first);
        d_[uz(k)] = T(1);
      } else {
        d_[uz(k)] = dk;
      }
    }
    (void)un;
    factorized_ = true;
    return pinned_count_;
  }

  /// Most modifications one call of modify() applies together.
  static constexpr std::size_t max_rank = 8;
  /// A <- A + sum_m alpha_m w_m w_m^T (m < k <= max_rank), in place: Gill et al. (1974) method C1
  /// along the union of the etree paths of the nonzeros (Davis & Hager 1999), the k modifications
  /// interleaved column by column (Davis & Hager 2001: each column is read once for all k; the
  /// result is that of k rank-1 modifications in order). The vectors share the pattern `idx`
  /// (`count` entries); w_m is val[m * count ...]. The caller has already changed the values of
  /// A. Components on pinned unknowns are dropped. A downdate that leaves a null pivot at j pins j
  /// and ends that modification: the trailing Schur complement is then singular at j, so its
  /// coupling to later unknowns vanishes as well and the rest of the modification cancels to
  /// rounding (docs/event-driven.md). Returns the number of unknowns newly pinned.
  std::size_t modify(std::size_t k, const T* alpha, const index* idx, const T* val, std::size_t count,
                     const std::vector<T>& scale) {
    if (!factorized_) throw error("sparse_ldlt::modify before factorize");
    if (k > max_rank) throw invalid_argument(detail::cat("sparse_ldlt::modify: rank ", k, " > ", max_rank));
    if (work_.size() < max_rank * uz(n_)) work_.assign(max_rank * uz(n_), T(0));
    path_.clear();
    for (std::size_t q = 0; q < count; ++q) {
      const index i0 = idx[q];
      if (pinned_[uz(i0)]) continue;
      bool any = false;
      for (std::size_t m = 0; m < k; ++m)
        if (val[m * count + q] != T(0)) {
          work_[uz(i0) * max_rank + m] += val[m * count + q];
          any = true;
        }
      if (!any) continue;
      for (index i = i0; i != -1 && !mark_[uz(i)]; i = parent_[uz(i)]) {
        mark_[uz(i)] = 1;
        path_.push_back(i);
      }
    }
    std::sort(path_.begin(), path_.end());
    std::array<T, max_rank> a{}, p{}, beta{};
    std::array<bool, max_rank> live{};
    for (std::size_t m = 0; m < k; ++m) {
      a[m] = alpha[m];
      live[m] = alpha[m] != T(0);
    }
    std::size_t newly = 0;
    for (const index j : path_) {
      const std::size_t uj = uz(j);
      mark_[uj] = 0;
      bool any = false;
      for (std::size_t m = 0; m < k; ++m) {
        p[m] = live[m] ? work_[uj * max_rank + m] : T(0);
        work_[uj * max_rank + m] = T(0);
        beta[m] = T(0);
        any = any || p[m] != T(0);
      }
      if (pinned_[uj] || !any) continue;
      const index c0 = lp_[uj], c1 = lp_[uj] + lnz_[uj];
      for (std::size_t m = 0; m < k; ++m) {
        if (p[m] == T(0)) continue;
        const T dj = d_[uj];
        const T dnew = dj + a[m] * p[m] * p[m];
        if (!(dnew > tolerance_ * scale[uj])) {  // this downdate made j floppy: pin it
          pinned_[uj] = 1;
          ++pinned_count_;
          ++newly;
          d_[uj] = T(1);
          // Modifications 0..m-1 have to finish on this column first (they ran before m); their
          // effect on the later rows is kept by applying them, then the column is zeroed.
          apply_column(c0, c1, p, beta, m);
          for (index r = c0; r < c1; ++r) lx_[uz(r)] = T(0);
          live[m] = false;  // modification m ends here; the later ones skip the pinned column
          for (std::size_t m2 = m + 1; m2 < k; ++m2) p[m2] = T(0);
          break;
        }
        beta[m] = p[m] * a[m] / dnew;
        a[m] = a[m] * dj / dnew;
        d_[uj] = dnew;
      }
      if (pinned_[uj]) continue;
      apply_column(c0, c1, p, beta, k);
    }
    // Clear what is left of the workspace of ended modifications.
    for (const index j : path_)
      for (std::size_t m = 0; m < k; ++m) work_[uz(j) * max_rank + m] = T(0);
    return newly;
  }

  /// Brings pinned unknown k back into the factorisation with the current values `ax` (row
  /// addition, Davis & Hager, SIAM J. Matrix Anal. Appl. 26 (2005) 621): row k of L by a sparse
  /// triangular solve, d_k, column k, then the trailing factor downdated by d_k l l^T. If the new
  /// pivot is still null (k is still floppy) nothing changes. Returns whether k is free now.
  bool unpin(index k, const std::vector<T>& ax, const std::vector<T>& scale) {
    if (!factorized_) throw error("sparse_ldlt::unpin before factorize");
    const std::size_t uk = uz(k);
    if (!pinned_[uk]) return true;
    std::fill(flag_.begin(), flag_.end(), -1);
    flag_[uk] = k;
    index top = n_;
    T akk = T(0);
    for (index p = ap_[uk]; p < ap_[uk + 1]; ++p) {  // y = L11^-1 a12 on the reach of a12
      index i = ai_[uz(p)];
      if (i == k) {
        akk = ax[uz(p)];
        continue;
      }
      y_[uz(i)] += ax[uz(p)];
      index len = 0;
      for (; flag_[uz(i)] != k; i = parent_[uz(i)]) {
        pattern_[uz(len++)] = i;
        flag_[uz(i)] = k;
      }
      while (len > 0) pattern_[uz(--top)] = pattern_[uz(--len)];
    }
    T dk = akk;
    row_.clear();
    for (index t = top; t < n_; ++t) {
      const index j = pattern_[uz(t)];
      const T yj = y_[uz(j)];
      y_[uz(j)] = T(0);
      if (pinned_[uz(j)]) continue;
      index p = lp_[uz(j)];
      const index p2 = lp_[uz(j)] + lnz_[uz(j)];
      for (; p < p2 && li_[uz(p)] < k; ++p) y_[uz(li_[uz(p)])] -= lx_[uz(p)] * yj;
      const T l = yj / d_[uz(j)];
      dk -= l * yj;
      row_.push_back({j, p, l, yj});  // p: where row k sits in column j
    }
    if (!(dk > tolerance_ * scale[uk])) return false;
    // Column k: (a32 - L31 y) / d_k.
    T* z = y_.data();
    for (index q = arp_[uk]; q < arp_[uk + 1]; ++q) z[uz(arc_[uz(q)])] += ax[uz(arv_[uz(q)])];
    for (const auto& e : row_) {
      if (e.pos < lp_[uz(e.j)] + lnz_[uz(e.j)] && li_[uz(e.pos)] == k) lx_[uz(e.pos)] = e.l;
      const index p2 = lp_[uz(e.j)] + lnz_[uz(e.j)];
      for (index p = e.pos + (e.pos < p2 && li_[uz(e.pos)] == k ? 1 : 0); p < p2; ++p)
        z[uz(li_[uz(p)])] -= lx_[uz(p)] * e.y;
    }
    cidx_.clear();
    cval_.clear();
    for (index p = lp_[uk]; p < lp_[uk] + lnz_[uk]; ++p) {
      const index i = li_[uz(p)];
      lx_[uz(p)] = pinned_[uz(i)] ? T(0) : z[uz(i)] / dk;
      z[uz(i)] = T(0);
      if (lx_[uz(p)] != T(0)) {
        cidx_.push_back(i);
        cval_.push_back(lx_[uz(p)]);
      }
    }
    for (index q = arp_[uk]; q < arp_[uk + 1]; ++q) z[uz(arc_[uz(q)])] = T(0);  // outside the pattern: rounding
    d_[uk] = dk;
    pinned_[uk] = 0;
    --pinned_count_;
    const T alpha = -dk;
    if (!cidx_.empty()) modify(1, &alpha, cidx_.data(), cval_.data(), cidx_.size(), scale);
    return true;
  }

  /// A <- A + alpha w w^T (the rank-1 case of modify). Returns the unknown newly pinned, or -1.
  index rank1(T alpha, const index* idx, const T* val, std::size_t count, const std::vector<T>& scale) {
    const std::size_t before = pinned_count_;
    modify(1, &alpha, idx, val, count, scale);
    if (pinned_count_ == before) return -1;
    for (std::size_t q = 0; q < count; ++q)
      if (pinned_[uz(idx[q])]) return idx[q];
    for (index j = 0; j < n_; ++j)
      if (pinned_[uz(j)]) return j;
    return -1;
  }

  /// Solves A x = b for `m` right-hand sides stored one after the other (length m n each), in
  /// place. Pinned unknowns get x = 0. Two right-hand sides share each sweep over L (the solve is
  /// bound by reading L).
  void solve_in_place(T* b, std::size_t m) const {
    const std::size_t un = static_cast<std::size_t>(n_);
    for (std::size_t c = 0; c < m; c += 2) {
      if (c + 1 < m) solve_rhs<2>({b + c * un, b + (c + 1) * un});
      else solve_rhs<1>({b + c * un});
    }
  }

  /// y = A x for two vectors at once (one sweep over A).
  void multiply2(const std::vector<T>& ax, const T* x0, const T* x1, T* y0, T* y1) const {
    std::fill(y0, y0 + n_, T(0));
    std::fill(y1, y1 + n_, T(0));
    for (index j = 0; j < n_; ++j) {
      const T a0 = x0[uz(j)], a1 = x1[uz(j)];
      T s0 = T(0), s1 = T(0);
      for (index p = ap_[uz(j)]; p < ap_[uz(j) + 1]; ++p) {
        const std::size_t i = uz(ai_[uz(p)]);
        const T v = ax[uz(p)];
        y0[i] += v * a0;
        y1[i] += v * a1;
        if (i != uz(j)) {
          s0 += v * x0[i];
          s1 += v * x1[i];
        }
      }
      y0[uz(j)] += s0;
      y1[uz(j)] += s1;
    }
  }

  /// y = A x with A given by its upper triangle `ax` (the full symmetric product).
  void multiply(const std::vector<T>& ax, const T* x, T* y) const {
    std::fill(y, y + n_, T(0));
    for (index j = 0; j < n_; ++j) {
      const T xj = x[uz(j)];
      T s = T(0);
      for (index p = ap_[uz(j)]; p < ap_[uz(j) + 1]; ++p) {
        const index i = ai_[uz(p)];
        y[uz(i)] += ax[uz(p)] * xj;
        if (i != j) s += ax[uz(p)] * x[uz(i)];
      }
      y[uz(j)] += s;
    }
  }

  /// Whether unknown k is pinned (a null pivot: solves return x_k = 0).
  bool pinned(index k) const noexcept { return pinned_[uz(k)] != 0; }
  /// Number of pinned unknowns.
  std::size_t pinned_count() const noexcept { return pinned_count_; }
  /// The diagonal D of the factor (1 at pinned unknowns).
  const std::vector<T>& pivots() const noexcept { return d_; }
  /// Whether factorize() has run since the last analyze().
  bool factorized() const noexcept { return factorized_; }

 private:
  static constexpr std::size_t uz(index i) noexcept { return static_cast<std::size_t>(i); }

  // Supernodes of at most `width` columns: runs j, j + 1, ... with parent(j) = j + 1 and one entry
  // fewer each, so that column j + 1's rows are column j's without its first (rows are sorted).
  // A sphere's 6 unknowns, eliminated one after another, share their rows: on the paper's particle
  // 2928 unknowns make 452 supernodes.
  void find_supernodes(std::size_t width) {
    super_.clear();
    const index wmax = static_cast<index>(width);
    for (index j = 0; j < n_;) {
      index e = j + 1;
      while (e < n_ && e - j < wmax && parent_[uz(e - 1)] == e && lnz_[uz(e)] == lnz_[uz(e - 1)] - 1) ++e;
      super_.push_back(j);
      j = e;
    }
    super_.push_back(n_);
  }

  // The solve of R right-hand sides, supernode by supernode. In the forward sweep each x_i
  // receives the operations of a column-by-column sweep in the same order (columns in order; a
  // column whose values are all zero is skipped, x_i -= l * 0 never applied), so that sweep's
  // result is bit for bit the column sweep's: the supernode only lets its columns share the row
  // indices and the load and store of each x_i. The backward sweep sums in another order
  // (backward_block), so the solution agrees with the column sweep's to rounding.
  template <std::size_t R>
  void solve_rhs(std::array<T*, R> x) const {
    const std::size_t un = static_cast<std::size_t>(n_);
    if (super_.empty()) return;  // no analyze() yet: n = 0
    for (std::size_t k = 0; k < un; ++k)
      if (pinned_[k])
        for (std::size_t r = 0; r < R; ++r) x[r][k] = T(0);
    const std::size_t ns = super_.size() - 1;
    for (std::size_t s = 0; s < ns; ++s) {  // L y = b
      const index j0 = super_[s], w = super_[s + 1] - j0;
      std::array<index, max_super> base{};
      std::array<std::array<T, R>, max_super> v{};
      std::size_t live = 0;
      for (index c = 0; c < w; ++c) {  // the supernode's own triangle
        const std::size_t j = uz(j0 + c);
        bool any = false;
        for (std::size_t r = 0; r < R; ++r) {
          v[live][r] = x[r][j];
          any = any || v[live][r] != T(0);
        }
        if (!any) continue;
        const index p0 = lp_[j];
        for (index c2 = c + 1; c2 < w; ++c2) {
          const T l = lx_[uz(p0 + c2 - c - 1)];
          for (std::size_t r = 0; r < R; ++r) x[r][uz(j0 + c2)] -= l * v[live][r];
        }
        base[live++] = p0 + (w - 1 - c);  // where column j's rows below the supernode start
      }
      if (live == 0) continue;
      const index t = lnz_[uz(j0)] - (w - 1);
      const index* rows = li_.data() + lp_[uz(j0)] + (w - 1);
      for (index q = 0; q < t; ++q) {  // the rows below it: every live column's update of x_i in turn
        const std::size_t i = uz(rows[q]);
        std::array<T, R> a;
        for (std::size_t r = 0; r < R; ++r) a[r] = x[r][i];
        for (std::size_t c = 0; c < live; ++c) {
          const T l = lx_[uz(base[c] + q)];
          for (std::size_t r = 0; r < R; ++r) a[r] -= l * v[c][r];
        }
        for (std::size_t r = 0; r < R; ++r) x[r][i] = a[r];
      }
    }
    for (std::size_t k = 0; k < un; ++k)  // D z = y
      for (std::size_t r = 0; r < R; ++r) x[r][k] = pinned_[k] ? T(0) : x[r][k] / d_[k];
    for (std::size_t s = ns; s-- > 0;) {  // L^T x = z
      const index j0 = super_[s], w = super_[s + 1] - j0;
      switch (w) {
        case 1: backward_block<R, 1>(x, j0); break;
        case 2: backward_block<R, 2>(x, j0); break;
        case 3: backward_block<R, 3>(x, j0); break;
        case 4: backward_block<R, 4>(x, j0); break;
        case 5: backward_block<R, 5>(x, j0); break;
        case 6: backward_block<R, 6>(x, j0); break;
        case 7: backward_block<R, 7>(x, j0); break;
        default: backward_block<R, 8>(x, j0); break;
      }
    }
  }

  // L^T x = z on the W columns of the supernode starting at j0: first every column's dot product
  // with the rows below the supernode (W x R independent sums, so the sweep runs at the adder's
  // throughput, not at its latency), then the supernode's own triangle, last column first.
  template <std::size_t R, std::size_t W>
  void backward_block(const std::array<T*, R>& x, index j0) const {
    const index w = static_cast<index>(W);
    const index t = lnz_[uz(j0)] - (w - 1);
    const index* rows = li_.data() + lp_[uz(j0)] + (w - 1);
    std::array<const T*, W> l;
    std::array<std::array<T, R>, W> a;
    for (std::size_t c = 0; c < W; ++c) {
      l[c] = lx_.data() + lp_[uz(j0) + c] + (W - 1 - c);
      for (std::size_t r = 0; r < R; ++r) a[c][r] = x[r][uz(j0) + c];
    }
    for (index q = 0; q < t; ++q) {
      const std::size_t i = uz(rows[q]);
      std::array<T, R> xi;
      for (std::size_t r = 0; r < R; ++r) xi[r] = x[r][i];
      for (std::size_t c = 0; c < W; ++c) {
        const T lq = l[c][q];
        for (std::size_t r = 0; r < R; ++r) a[c][r] -= lq * xi[r];
      }
    }
    for (std::size_t c = W; c-- > 0;) {
      const std::size_t j = uz(j0) + c;
      const T* lj = lx_.data() + lp_[j];
      for (std::size_t q = 0; q + c + 1 < W; ++q)
        for (std::size_t r = 0; r < R; ++r) a[c][r] -= lj[q] * x[r][j + 1 + q];
      for (std::size_t r = 0; r < R; ++r) x[r][j] = pinned_[j] ? T(0) : a[c][r];
    }
  }

  // Column step of method C1 for modifications 0..k-1 of column j (entries c0..c1): w_m -= p_m l,
  // l += beta_m w_m, in the order of the modifications. Each entry is a chain of 2k dependent
  // multiply-adds, so a single chain runs at the latency of the floating-point unit: four entries
  // (four distinct rows, whose workspaces w_i[0..k) are contiguous) go through the chain side by
  // side. The operations on each entry, and so the result, are those of the one-at-a-time loop.
  void apply_column(index c0, index c1, const std::array<T, max_rank>& p, const std::array<T, max_rank>& beta,
                    std::size_t k) {
    std::array<bool, max_rank> on{};
    std::size_t last = 0;
    for (std::size_t m = 0; m < k; ++m) {
      on[m] = p[m] != T(0);
      if (on[m]) last = m + 1;
    }
    index r = c0;
    for (; r + 4 <= c1; r += 4) {
      T* w0 = &work_[uz(li_[uz(r)]) * max_rank];
      T* w1 = &work_[uz(li_[uz(r + 1)]) * max_rank];
      T* w2 = &work_[uz(li_[uz(r + 2)]) * max_rank];
      T* w3 = &work_[uz(li_[uz(r + 3)]) * max_rank];
      T l0 = lx_[uz(r)], l1 = lx_[uz(r + 1)], l2 = lx_[uz(r + 2)], l3 = lx_[uz(r + 3)];
      for (std::size_t m = 0; m < last; ++m) {
        if (!on[m]) continue;
        const T pm = p[m], bm = beta[m];
        T a0 = w0[m], a1 = w1[m], a2 = w2[m], a3 = w3[m];
        a0 -= pm * l0;
        a1 -= pm * l1;
        a2 -= pm * l2;
        a3 -= pm * l3;
        l0 += bm * a0;
        l1 += bm * a1;
        l2 += bm * a2;
        l3 += bm * a3;
        w0[m] = a0;
        w1[m] = a1;
        w2[m] = a2;
        w3[m] = a3;
      }
      lx_[uz(r)] = l0;
      lx_[uz(r + 1)] = l1;
      lx_[uz(r + 2)] = l2;
      lx_[uz(r + 3)] = l3;
    }
    for (; r < c1; ++r) {
      T* w = &work_[uz(li_[uz(r)]) * max_rank];
      T l = lx_[uz(r)];
      for (std::size_t m = 0; m < last; ++m) {
        if (!on[m]) continue;
        T a = w[m];
        a -= p[m] * l;
        l += beta[m] * a;
        w[m] = a;
      }
      lx_[uz(r)] = l;
    }
  }

  void check_values(const std::vector<T>& ax, const std::vector<T>& scale) const {
    if (ax.size() != ai_.size())
      throw invalid_argument(detail::cat("sparse_ldlt: ", ax.size(), " values for ", ai_.size(), " pattern entries"));
    if (scale.size() != static_cast<std::size_t>(n_))
      throw invalid_argument(detail::cat("sparse_ldlt: ", scale.size(), " scales for ", n_, " unknowns"));
  }

  // Pins unknown k during factorize: zero the entries of row k just appended to the columns of
  // its pattern (pattern_[first..n)), so that k couples to nothing.
  void pin_row(index k, index first) {
    for (index t = first; t < n_; ++t) {
      const index i = pattern_[uz(t)];
      lx_[uz(lp_[uz(i)] + lnz_[uz(i)] - 1)] = T(0);
    }
    pinned_[uz(k)] = 1;
    ++pinned_count_;
  }

  index n_ = 0;
  std::vector<index> ap_, ai_;          // pattern of A (upper, by columns)
  std::vector<index> parent_, lnz_, lp_, li_, flag_, pattern_, diag_pos_;
  std::vector<index> super_;            // first column of each supernode, then n
  std::vector<T> lx_, d_, y_;
  std::vector<std::uint8_t> pinned_;
  std::size_t pinned_count_ = 0;
  index max_row_count_ = 0;
  T tolerance_ = T(0);
  bool factorized_ = false;
  // rank-1 workspace
  std::vector<T> work_;
  std::vector<std::uint8_t> mark_;
  std::vector<index> path_;
  // unpin workspace and the rows of A's upper triangle
  struct row_entry {
    index j, pos;
    T l, y;
  };
  std::vector<row_entry> row_;
  std::vector<index> cidx_;
  std::vector<T> cval_;
  std::vector<index> arp_, arc_, arv_;
};

}  // namespace crush
