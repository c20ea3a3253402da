// crush/agglomerate/cell_list.hpp: a uniform grid of cells (linked-cell method) for finding all
// pairs of points closer than a cutoff in O(N) (Allen & Tildesley, "Computer Simulation of Liquids", 5.3).
#pragma once

#include <crush/core/error.hpp>
#include <crush/core/vec3.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace crush {

/// Points binned into cubic cells of side >= cutoff, so that every pair closer than the cutoff
/// lies in the same or in adjacent cells. Rebuilding reuses the storage (no allocation once warm).
template <std::floating_point T>
class cell_list {
 public:
  /// Bins `points` into cells of side at least `cell_size`; throws crush::invalid_argument unless
  /// it is finite and > 0 (the grid search grows the side by 1.25 until the grid is small enough:
  /// from 0 it never would).
  void build(const std::vector<vec3<T>>& points, T cell_size) {
    require_positive("cell list cell size", cell_size, "m");
    n_ = points.size();
    lo_ = vec3<T>::Constant(T(0));
    vec3<T> hi = lo_;
    if (n_ > 0) {
      lo_ = points[0];
      hi = points[0];
      for (const auto& p : points) {
        lo_ = lo_.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    // Cap the grid at about 2 cells per point so that sparse clouds do not allocate huge grids.
    const double max_cells = std::max(64.0, 2.0 * static_cast<double>(n_));
    T side = cell_size;
    for (;;) {
      for (int k = 0; k < 3; ++k)
        dims_[k] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor((hi[k] - lo_[k]) / side)) + 1);
      if (static_cast<double>(dims_[0]) * static_cast<double>(dims_[1]) * static_cast<double>(dims_[2]) <= max_cells) break;
      side *= T(1.25);
    }
    side_ = side;
    const std::size_t ncell = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
    start_.assign(ncell + 1, 0);
    cell_of_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      cell_of_[i] = cell_index(points[i]);
      ++start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
    sorted_.resize(n_);
    fill_.assign(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n_; ++i) sorted_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  /// Calls f(i, j) once for every unordered pair i != j in the same or neighbouring cells
  /// (a superset of the pairs closer than the cell size); the caller tests the distance.
  template <class F>
  void for_each_candidate_pair(F&& f) const {
    for (std::int64_t cz = 0; cz < dims_[2]; ++cz)
      for (std::int64_t cy = 0; cy < dims_[1]; ++cy)
        for (std::int64_t cx = 0; cx < dims_[0]; ++cx) {
          const std::size_t c = flat(cx, cy, cz);
          for (std::size_t a = start_[c]; a < start_[c + 1]; ++a) {
            const std::uint32_t i = sorted_[a];
            for (std::size_t b = a + 1; b < start_[c + 1]; ++b) f(i, sorted_[b]);
          }
          // Half of the 26 neighbours, so that each pair of cells is visited once.
          for (const auto& o : half_shell()) {
            const std::int64_t nx = cx + o[0], ny = cy + o[1], nz = cz + o[2];
            if (nx < 0 || ny < 0 || nz < 0 || nx >= dims_[0] || ny >= dims_[1] || nz >= dims_[2]) continue;
            const std::size_t d = flat(nx, ny, nz);
            for (std::size_t a = start_[c]; a < start_[c + 1]; ++a)
              for (std::size_t b = start_[d]; b < start_[d + 1]; ++b) f(sorted_[a], sorted_[b]);
          }
        }
  }

  /// The side of the cells actually used (unit of the points): >= the requested size, larger
  /// when the grid had to be capped at about 2 cells per point.
  T cell_side() const noexcept { return side_; }

 private:
  static const std::array<std::array<int, 3>, 13>& half_shell() {
    static const std::array<std::array<int, 3>, 13> s = {{{1, 0, 0}, {-1, 1, 0}, {0, 1, 0}, {1, 1, 0},
                                                           {-1, -1, 1}, {0, -1, 1}, {1, -1, 1},
                                                           {-1, 0, 1}, {0, 0, 1}, {1, 0, 1},
                                                           {-1, 1, 1}, {0, 1, 1}, {1, 1, 1}}};
    return s;
  }
  std::size_t flat(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return static_cast<std::size_t>((z * dims_[1] + y) * dims_[0] + x);
  }
  std::size_t cell_index(const vec3<T>& p) const {
    std::array<std::int64_t, 3> c{};
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((p[k] - lo_[k]) / side_)), 0, dims_[k] - 1);
    return flat(c[0], c[1], c[2]);
  }

  std::size_t n_ = 0;
  vec3<T> lo_ = vec3<T>::Zero();
  T side_ = T(1);
  std::array<std::int64_t, 3> dims_{1, 1, 1};
  std::vector<std::size_t> start_, fill_, cell_of_;
  std::vector<std::uint32_t> sorted_;
};

}  // namespace crush
