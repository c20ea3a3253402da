// crush/solve/neighbors.hpp: close-pair search with a uniform cell list (Allen & Tildesley,
// "Computer Simulation of Liquids", linked cells): O(N) for spheres of similar size.
#pragma once

#include <crush/core/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <utility>
#include <vector>

namespace crush {

/// All pairs i < j whose surfaces are closer than `gap`: |x_i - x_j| < r_i + r_j + gap, sorted
/// by (i, j). The cells have the side of the largest reach, so only adjacent cells are searched.
template <std::floating_point T>
void find_close_pairs(const std::vector<vec3<T>>& x, const std::vector<T>& r, T gap,
                      std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) {
  out.clear();
  const std::size_t n = x.size();
  if (n < 2) return;
  vec3<T> lo = x[0], hi = x[0];
  T rmax = r[0];
  for (std::size_t i = 1; i < n; ++i) {
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
    rmax = std::max(rmax, r[i]);
  }
  const T cell = T(2) * rmax + gap;
  const vec3<T> size = (hi - lo).cwiseMax(vec3<T>::Constant(cell));
  // floor(size / cell) cells per axis, so that every cell is at least `cell` wide.
  std::int64_t dims[3];
  for (int a = 0; a < 3; ++a)
    dims[a] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(size[a] / cell)));
  // Keep the grid bounded for scattered inputs: at most ~8 cells per sphere.
  while (dims[0] * dims[1] * dims[2] > static_cast<std::int64_t>(8 * n + 64))
    for (auto& d : dims) d = std::max<std::int64_t>(1, d / 2);
  auto cell_of = [&](const vec3<T>& p, int a) {
    const auto c = static_cast<std::int64_t>((p[a] - lo[a]) / size[a] * static_cast<T>(dims[a]));
    return std::clamp<std::int64_t>(c, 0, dims[a] - 1);
  };
  const std::size_t ncells = static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);
  std::vector<std::uint32_t> start(ncells + 1, 0), order(n), cell_index(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t c = (cell_of(x[i], 2) * dims[1] + cell_of(x[i], 1)) * dims[0] + cell_of(x[i], 0);
    cell_index[i] = static_cast<std::uint32_t>(c);
    ++start[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) start[c + 1] += start[c];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_index[i]]++] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t cx = cell_of(x[i], 0), cy = cell_of(x[i], 1), cz = cell_of(x[i], 2);
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
      const std::int64_t z = cz + dz;
      if (z < 0 || z >= dims[2]) continue;
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t y = cy + dy;
        if (y < 0 || y >= dims[1]) continue;
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::int64_t xx = cx + dx;
          if (xx < 0 || xx >= dims[0]) continue;
          const auto c = static_cast<std::size_t>((z * dims[1] + y) * dims[0] + xx);
          for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
            const std::uint32_t j = order[k];
            if (j <= i) continue;
            const T reach = r[i] + r[j] + gap;
            if ((x[j] - x[i]).squaredNorm() < reach * reach)
              out.emplace_back(static_cast<std::uint32_t>(i), j);
          }
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
}

}  // namespace crush
