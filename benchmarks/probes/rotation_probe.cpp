// Probe (not built by CMake): crush::detail::rotate_orientations (its exact-branch flag an int,
// so the loop vectorises) against the loop before 911d813 (a bool flag; kept below as the
// reference), side by side in one run: time per
// call for 500 spheres (median of rounds, the two alternating) and whether the orientations are
// the same to the bit after every round. docs/performance.md, "FIRE's force evaluations".
// Reproduce with (generic, then native; gnu++20 as CMake builds crush, which lets GCC contract
// products into FMA where the target has it):
//   g++ -std=gnu++20 -O3 -fno-math-errno -Iinclude -isystem /usr/include/eigen3 benchmarks/probes/rotation_probe.cpp -o /tmp/rp && /tmp/rp
//   g++ -std=gnu++20 -O3 -fno-math-errno -march=native -Iinclude -isystem /usr/include/eigen3 benchmarks/probes/rotation_probe.cpp -o /tmp/rpn && /tmp/rpn
#include <crush/solve/integrators.hpp>
#include <crush/solve/scene.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using P = crush::particle_state<double, true, true>;

// The loop of rotate_orientations before 911d813, with its flag for the exact branch (the probe's
// rotations stay below 1e-2 rad, so neither takes that branch; the flag is returned so that the
// compiler keeps it, as the old function did).
static bool scalar_reference(P& p, double dt) {
  bool large = false;
  const std::size_t n = p.size();
  double* __restrict q = p.q[0].coeffs().data();
  const double* __restrict w = p.w[0].data();
  for (std::size_t s = 0; s < n; ++s) {
    const double wx = w[3 * s] * dt, wy = w[3 * s + 1] * dt, wz = w[3 * s + 2] * dt;
    const double a2 = wx * wx + wy * wy + wz * wz;
    large = large | (a2 > 1e-4);
    const double c = 1.0 - a2 * (1.0 / 8.0 - a2 * (1.0 / 384.0));
    const double k = 0.5 - a2 * (1.0 / 48.0 - a2 * (1.0 / 3840.0));
    const double rx = k * wx, ry = k * wy, rz = k * wz;
    const double x = q[4 * s], y = q[4 * s + 1], z = q[4 * s + 2], qw = q[4 * s + 3];
    const double nw = c * qw - rx * x - ry * y - rz * z;
    const double nx = c * x + rx * qw + ry * z - rz * y;
    const double ny = c * y - rx * z + ry * qw + rz * x;
    const double nz = c * z + rx * y - ry * x + rz * qw;
    const double inv = 1.0 / std::sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
    q[4 * s] = nx * inv, q[4 * s + 1] = ny * inv, q[4 * s + 2] = nz * inv, q[4 * s + 3] = nw * inv;
  }
  return large;
}

int main() {
  constexpr std::size_t n = 500, calls = 20000, rounds = 7;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss;
  P a;
  a.x0.assign(n, crush::vec3<double>::Zero());
  a.w.resize(n);
  a.q.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    a.w[s] = crush::vec3<double>(gauss(rng), gauss(rng), gauss(rng));
    a.q[s] = Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
  }
  P b = a;
  const double dt = 1e-4;  // |w| dt about 2e-4 rad: the series branch
  std::vector<double> t_new, t_old;
  bool same = true, large = false;
  using clock = std::chrono::steady_clock;
  for (std::size_t r = 0; r < rounds; ++r) {
    auto t0 = clock::now();
    for (std::size_t k = 0; k < calls; ++k) crush::detail::rotate_orientations(a, dt);
    auto t1 = clock::now();
    for (std::size_t k = 0; k < calls; ++k) large = scalar_reference(b, dt) || large;
    auto t2 = clock::now();
    t_new.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / calls);
    t_old.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count() / calls);
    for (std::size_t s = 0; s < n; ++s) same = same && a.q[s].coeffs() == b.q[s].coeffs();
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("500 spheres, median of %zu rounds: current %.2f us, bool-flag loop %.2f us per call, ratio %.2fx\n",
              rounds, median(t_new), median(t_old), median(t_old) / median(t_new));
  std::printf("orientations the same to the bit after %zu steps: %s%s\n", rounds * calls, same ? "yes" : "no",
              large ? " (a rotation above 1e-2 rad: not the series branch)" : "");
}
