// crush/agglomerate/connectivity.hpp: fragments of a bonded agglomerate, the connected components
// of the graph of intact bonds, by union-find (Tarjan 1975; path halving and union by size).
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/core/error.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace crush {

/// Disjoint sets over 0..n-1. reset() reuses the storage, so counting fragments once per step
/// of a test allocates nothing after the first call.
class union_find {
 public:
  union_find() = default;
  /// n singleton sets {0}, ..., {n-1}.
  explicit union_find(std::size_t n) { reset(n); }

  /// Makes n singleton sets again, reusing the storage.
  void reset(std::size_t n) {
    parent_.resize(n);
    size_.assign(n, 1);
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
    sets_ = n;
  }
  /// The representative of the set of a (< size()), with path halving.
  std::uint32_t find(std::uint32_t a) noexcept {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];  // path halving
      a = parent_[a];
    }
    return a;
  }
  /// Joins the sets of a and b; returns false if they were already one.
  bool unite(std::uint32_t a, std::uint32_t b) noexcept {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    --sets_;
    return true;
  }
  /// The number of disjoint sets.
  std::size_t set_count() const noexcept { return sets_; }
  /// The number of elements in the set of a.
  std::size_t set_size(std::uint32_t a) noexcept { return size_[find(a)]; }
  /// n, the number of elements.
  std::size_t size() const noexcept { return parent_.size(); }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::size_t> size_;
  std::size_t sets_ = 0;
};

/// The fragments of a grain: label[i] in 0..count-1 for each sub-sphere, numbered in order of
/// their smallest sub-sphere index (so labels do not depend on the order of the bonds).
struct components {
  std::vector<std::uint32_t> label;  ///< fragment of each sub-sphere, in 0..count-1
  std::vector<std::size_t> sizes;  ///< sub-spheres per fragment, indexed by label
  std::size_t count = 0;  ///< the number of fragments
  std::vector<std::uint32_t> scratch;  ///< storage reused by connected_components
  /// Sub-spheres in the largest fragment (0 for an empty grain).
  std::size_t largest() const noexcept {
    return sizes.empty() ? 0 : *std::max_element(sizes.begin(), sizes.end());
  }
  /// Fragments of a single sub-sphere (no intact bond).
  std::size_t singletons() const noexcept {
    return static_cast<std::size_t>(std::count(sizes.begin(), sizes.end(), std::size_t{1}));
  }
};

/// Every bond counts as intact.
struct all_intact {
  /// True for every bond number.
  constexpr bool operator[](std::size_t) const noexcept { return true; }
};

/// Connected components of n sub-spheres joined by the bonds b for which intact[b] is true
/// (`intact` is anything indexable by the bond number: std::vector<bool>, std::vector<uint8_t>,
/// a span...). Fills `out` reusing its storage and `uf` as scratch: allocation-free when warm.
template <class Mask = all_intact>
void connected_components(std::size_t n, const std::vector<bond_pair>& bonds, const Mask& intact,
                          components& out, union_find& uf) {
  uf.reset(n);
  for (std::size_t b = 0; b < bonds.size(); ++b)
    if (static_cast<bool>(intact[b])) uf.unite(bonds[b].i, bonds[b].j);
  out.label.assign(n, UINT32_MAX);
  out.sizes.clear();
  out.count = 0;
  // Roots are visited in order of their smallest member: label by first appearance.
  std::vector<std::uint32_t>& root_label = out.scratch;
  root_label.assign(n, UINT32_MAX);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = uf.find(static_cast<std::uint32_t>(i));
    if (root_label[r] == UINT32_MAX) {
      root_label[r] = static_cast<std::uint32_t>(out.count++);
      out.sizes.push_back(0);
    }
    out.label[i] = root_label[r];
    ++out.sizes[root_label[r]];
  }
}

/// Convenience form: a fresh result.
template <class Mask = all_intact>
components connected_components(std::size_t n, const std::vector<bond_pair>& bonds, const Mask& intact = {}) {
  components out;
  union_find uf;
  connected_components(n, bonds, intact, out, uf);
  return out;
}

/// The volume (mass, for one density) of the largest fragment over that of the grain, from the
/// radii and a fragment labelling: the "largest fragment" of a test's result.
template <std::floating_point T>
T largest_fragment_volume_fraction(const std::vector<T>& radii, const components& c) {
  if (radii.size() != c.label.size())
    throw invalid_argument(detail::cat("fragments: ", c.label.size(), " labels for ", radii.size(), " sub-spheres"));
  std::vector<T> vol(c.count, T(0));
  T total = T(0);
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const T v = radii[i] * radii[i] * radii[i];
    vol[c.label[i]] += v;
    total += v;
  }
  return total > T(0) ? *std::max_element(vol.begin(), vol.end()) / total : T(0);
}

/// Throws crush::invalid_argument unless the bonds hold the whole grain together (one fragment):
/// a test on a disconnected agglomerate would measure the strength of its largest piece.
template <std::floating_point T>
void require_connected(const agglomerate<T>& a, const char* what = "agglomerate") {
  if (a.size() == 0) throw invalid_argument(detail::cat(what, " has no sub-spheres"));
  const components c = connected_components(a.size(), a.bonds);
  if (c.count != 1)
    throw invalid_argument(detail::cat(what, " is not connected: ", c.count, " fragments, the largest holds ",
                                       c.largest(), " of ", a.size(), " sub-spheres (", c.singletons(),
                                       " without any bond); raise the interaction factor or keep the "
                                       "largest fragment (crush::keep_largest_fragment)"));
}

/// The agglomerate restricted to its largest fragment (ties: the one with the smallest index),
/// with bonds renumbered; the other sub-spheres are dropped.
template <std::floating_point T>
agglomerate<T> keep_largest_fragment(const agglomerate<T>& a) {
  const components c = connected_components(a.size(), a.bonds);
  if (c.count <= 1) return a;
  std::uint32_t keep = 0;
  for (std::uint32_t k = 1; k < c.count; ++k)
    if (c.sizes[k] > c.sizes[keep]) keep = k;
  agglomerate<T> out;
  out.diameter = a.diameter;
  std::vector<std::uint32_t> index(a.size(), UINT32_MAX);
  for (std::size_t i = 0; i < a.size(); ++i)
    if (c.label[i] == keep) {
      index[i] = static_cast<std::uint32_t>(out.radii.size());
      out.centres.push_back(a.centres[i]);
      out.radii.push_back(a.radii[i]);
    }
  for (std::size_t b = 0; b < a.bonds.size(); ++b) {
    const bond_pair p = a.bonds[b];
    if (index[p.i] != UINT32_MAX) {  // both ends are in the fragment, and the order i < j is kept
      out.bonds.push_back({index[p.i], index[p.j]});
      out.bond_length.push_back(a.bond_length[b]);
    }
  }
  return out;
}

}  // namespace crush
