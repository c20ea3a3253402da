// examples/cli/test_runner.hpp: one diametral test run for the CLI, with the recorders the
// options ask for (curve, break log, VTK frames). Instantiated for float and double in
// test_runner_float.cpp / test_runner_double.cpp so the two compile in parallel.
#pragma once

#include <crush/fixture/configured_test.hpp>
#include <crush/fixture/observers.hpp>
#include <crush/io/vtk.hpp>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

namespace crush::cli {

template <std::floating_point T>
struct test_recorders {
  bool want_curve = false;
  std::uint64_t curve_every = 0;  // 0 with want_curve: about 4000 points up to the displacement cap
  bool events = false;
  std::string vtk_dir;            // empty: no frames
  std::uint64_t vtk_every = 10000;

  force_curve<T> curve{};
  break_log<T> log{};
  std::size_t frames_written = 0;
  const agglomerate<T>* grain = nullptr;

  template <class Scene>
  void on_step(const Scene& scene, const step_info<T>& s) {
    if (want_curve) curve.on_step(s);  // curve.every is curve_every (set before the run)
    if (!vtk_dir.empty() && s.step % vtk_every == 0) write_frame(scene, s.step);
  }
  void on_break(const break_info<T>& b) {
    if (events) log.on_break(b);
  }
  template <class Scene>
  void on_end(const Scene& scene, const test_result<T>& r) {
    if (want_curve) curve.on_end(r);
    if (!vtk_dir.empty()) write_frame(scene, r.steps);
  }

  template <class Scene>
  void write_frame(const Scene& scene, std::uint64_t step) {
    agglomerate<T> now = *grain;
    const auto& p = scene.particles();
    for (std::size_t s = 0; s < p.size(); ++s) now.centres[s] = p.position(s);
    io::vtp_state state;
    state.bond_intact = scene.bond_intact_mask();
    std::vector<std::uint32_t> labels;
    fragment_statistics(*grain, state.bond_intact, &labels);
    state.fragment_id = labels;
    char name[64];
    std::snprintf(name, sizeof name, "frame_%09llu.vtp", static_cast<unsigned long long>(step));
    io::write_vtp((std::filesystem::path(vtk_dir) / name).string(), now, state);
    ++frames_written;
  }
};

template <std::floating_point T>
test_result<T> run_recorded_test(const agglomerate<T>& grain, const bond_strengths<T>& strengths,
                                 const test_setup<T>& setup, test_recorders<T>& rec, T& dt_out, T& limit_out);

extern template test_result<float> run_recorded_test<float>(const agglomerate<float>&, const bond_strengths<float>&,
                                                            const test_setup<float>&, test_recorders<float>&, float&, float&);
extern template test_result<double> run_recorded_test<double>(const agglomerate<double>&, const bond_strengths<double>&,
                                                              const test_setup<double>&, test_recorders<double>&, double&,
                                                              double&);

}  // namespace crush::cli
