// examples/cli/cmd_test.cpp: `crush test`, one virtual diametral compression test of a grain read
// from CSV files, with its curve, break log and VTK frames on request.
#include "cli.hpp"
#include "engine_options.hpp"
#include "test_runner.hpp"

#include <crush/agglomerate/connectivity.hpp>
#include <crush/fixture/rate_convergence.hpp>
#include <crush/io/agglomerate_csv.hpp>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>

namespace crush::cli {
namespace {

struct test_command {
  std::string spheres, bonds;
  engine_options engine;
  strength_options strength;
  bool unbreakable = false;
  std::string curve_path, events_path, vtk_dir;
  std::uint64_t vtk_every = 10000, curve_every = 0;
  bool json = false;
  bool converge = false;
  double rate_tolerance = 0.02, rate_start = 0;
  int rate_samples = 1, rate_halvings = 6;
  CLI::Option* distribution_opt = nullptr;
  CLI::Option* seed_opt = nullptr;

  template <std::floating_point T>
  int run() const {
    agglomerate<T> grain = io::read_spheres_csv<T>(spheres);
    const io::bond_table<T> table = io::read_bonds_csv<T>(bonds, grain);
    if (grain.bond_count() == 0) throw input_error(bonds, 0, 0, "no bonds: a test needs a bonded grain");
    require_connected(grain, "the grain of --spheres/--bonds");

    bond_strengths<T> st;
    const bool sample = distribution_opt->count() > 0 || seed_opt->count() > 0 || table.kind == io::bond_values::none;
    std::string source;
    if (unbreakable) {
      const T huge = std::numeric_limits<T>::max() / T(16);
      st.normal.assign(grain.bond_count(), huge);
      st.shear.assign(grain.bond_count(), huge);
      source = "unbreakable";
    } else if (sample) {
      random_engine g = make_stream(strength.seed, 0);
      strength.sample(grain, g, st);
      source = strength.distribution;
    } else {
      st.normal = table.normal;
      st.shear = table.shear;
      if (table.kind == io::bond_values::cohesion)
        for (std::size_t b = 0; b < grain.bond_count(); ++b) {
          const T area = yade_bond_area(grain.radii[grain.bonds[b].i], grain.radii[grain.bonds[b].j]);
          st.normal[b] *= area;
          st.shear[b] *= area;
        }
      source = "file";
    }

    test_setup<T> setup = engine.setup<T>();
    if (converge) return run_converge(grain, st, setup, sample);
    test_recorders<T> rec;
    rec.want_curve = !curve_path.empty();
    rec.curve_every = curve_every;
    rec.events = !events_path.empty();
    rec.vtk_dir = vtk_dir;
    rec.vtk_every = vtk_every;
    if (!vtk_dir.empty()) std::filesystem::create_directories(vtk_dir);
    T dt = 0, limit = 0;
    const test_result<T> r = run_recorded_test(grain, st, setup, rec, dt, limit);

    if (!curve_path.empty()) {
      std::ofstream os(curve_path);
      if (!os) throw input_error(curve_path, 0, 0, "cannot open for writing");
      os << "step,time_s,displacement_m,force_top_N,force_bottom_N,bonds_intact\n" << std::setprecision(17);
      for (const auto& p : rec.curve.points)
        os << p.step << ',' << p.time << ',' << p.displacement << ',' << p.force_top << ',' << p.force_bottom << ','
           << p.bonds_intact << '\n';
    }
    if (!events_path.empty()) {
      std::ofstream os(events_path);
      if (!os) throw input_error(events_path, 0, 0, "cannot open for writing");
      os << "bond,i,j,step,time_s,displacement_m,mode,x_m,y_m,z_m\n" << std::setprecision(17);
      for (const auto& e : rec.log.events)
        os << e.bond << ',' << grain.bonds[e.bond].i << ',' << grain.bonds[e.bond].j << ',' << e.step << ','
           << e.time << ',' << e.displacement << ',' << to_string(e.mode) << ',' << e.position.x() << ','
           << e.position.y() << ',' << e.position.z() << '\n';
    }

    if (json) {
      nlohmann::json j;
      j["peak_force"] = number(static_cast<double>(r.peak_force));
      j["sigma"] = number(static_cast<double>(r.sigma));
      j["displacement_at_peak"] = number(static_cast<double>(r.displacement_at_peak));
      j["diameter"] = number(static_cast<double>(r.diameter));
      j["bonds_initial"] = r.bonds_initial;
      j["bonds_broken"] = r.bonds_broken;
      j["bonds_broken_tension"] = r.bonds_broken_tension;
      j["bonds_broken_shear"] = r.bonds_broken_shear;
      j["fragments"] = r.fragments;
      j["largest_fragment_fraction"] = number(static_cast<double>(r.largest_fragment_fraction));
      j["steps"] = r.steps;
      j["dt"] = number(static_cast<double>(r.dt));
      j["stability_limit"] = number(static_cast<double>(r.stability_limit));
      j["wall_seconds"] = r.wall_seconds;
      j["stop_reason"] = to_string(r.reason);
      if (!r.stop_detail.empty()) j["stop_detail"] = r.stop_detail;
      if (engine.solver == "fire") {  // force evaluations: what a FIRE test costs
        j["solver_iterations"] = r.solver_iterations;
        j["solver_dynamic_steps"] = r.solver_dynamic_steps;
        j["solver_unconverged"] = r.solver_unconverged;
      }
      j["strengths"] = source;
      j["precision"] = engine.precision;
      j["solver"] = engine.solver;
      j["n_spheres"] = grain.size();
      if (!vtk_dir.empty()) j["vtk_frames"] = rec.frames_written;
      std::cout << j.dump(2) << '\n';
    } else {
      std::cout << std::setprecision(6) << "diametral test of " << grain.size() << " sub-spheres, " << r.bonds_initial
                << " bonds (strengths: " << source << ")\n"
                << "  peak force            " << r.peak_force << " N at " << r.displacement_at_peak << " m\n"
                << "  tensile strength      " << r.sigma << " Pa  (F / d^2, d = " << r.diameter << " m)\n"
                << "  bonds broken          " << r.bonds_broken << " (" << r.bonds_broken_tension << " tension, "
                << r.bonds_broken_shear << " shear)\n"
                << "  fragments             " << r.fragments << ", largest " << r.largest_fragment_fraction
                << " of the mass\n"
                << (engine.solver == "event" ? "  equilibrium states    " : "  steps                 ") << r.steps;
      if (engine.solver != "event" && engine.solver != "fire")
        std::cout << " of dt = " << r.dt << " s (stability limit " << r.stability_limit << " s)";
      std::cout << "\n"
                << "  stopped by            " << to_string(r.reason) << " after " << r.wall_seconds << " s\n";
      if (!r.stop_detail.empty()) std::cout << "  " << r.stop_detail << "\n";
    }
    return success;
  }

  // --converge-rate: halve the speed until the median peak moves less than the tolerance.
  template <std::floating_point T>
  int run_converge(const agglomerate<T>& grain, const bond_strengths<T>& first, const test_setup<T>& setup,
                   bool sampled) const {
    std::vector<bond_strengths<T>> samples{first};
    for (int k = 1; k < rate_samples; ++k) {
      if (!sampled && k == 1)
        throw usage_error("--rate-samples > 1 needs sampled strengths (--distribution or --seed), not the file's");
      random_engine g = make_stream(strength.seed, static_cast<std::uint64_t>(k));
      bond_strengths<T> st;
      strength.sample(grain, g, st);
      samples.push_back(std::move(st));
    }
    const T v0 = rate_start > 0 ? static_cast<T>(rate_start) : setup.test.velocity;
    const rate_convergence<T> rc =
        converge_rate(grain, samples, setup, v0, static_cast<T>(rate_tolerance), rate_halvings);
    if (json) {
      nlohmann::json j;
      j["converged"] = rc.converged;
      j["converged_velocity"] = number(static_cast<double>(rc.converged_velocity));
      j["tolerance"] = rate_tolerance;
      j["samples"] = samples.size();
      for (const auto& p : rc.points)
        j["curve"].push_back({{"velocity", number(static_cast<double>(p.velocity))},
                              {"peak_force", number(static_cast<double>(p.peak_force))},
                              {"relative_change", number(static_cast<double>(p.relative_change))},
                              {"steps", p.steps},
                              {"wall_seconds", p.wall_seconds}});
      std::cout << j.dump(2) << '\n';
    } else {
      std::cout << "rate convergence (median peak over " << samples.size() << " sample(s), tolerance " << rate_tolerance
                << ")\n  velocity_m_s  peak_force_N  relative_change  steps  wall_s\n";
      for (const auto& p : rc.points)
        std::cout << "  " << p.velocity << "  " << p.peak_force << "  " << p.relative_change << "  " << p.steps << "  "
                  << p.wall_seconds << '\n';
      std::cout << (rc.converged ? "converged at " : "not converged; slowest ")
                << (rc.converged ? rc.converged_velocity : rc.points.back().velocity) << " m/s\n";
    }
    return rc.converged ? success : failure;
  }
};

}  // namespace

CLI::App* add_test(CLI::App& root, int& status) {
  auto cmd = std::make_shared<test_command>();
  CLI::App* sub = root.add_subcommand("test", "One virtual diametral compression test");
  sub->add_option("--spheres", cmd->spheres, "Sub-spheres CSV (x,y,z,r in m)")->required();
  sub->add_option("--bonds", cmd->bonds,
                  "Bonds CSV (i,j[,normal_strength_N,shear_strength_N | normal_cohesion_Pa,shear_cohesion_Pa])")
      ->required();
  cmd->engine.add_to(sub);
  cmd->strength.add_to(sub);
  cmd->distribution_opt = sub->get_option("--distribution");
  cmd->seed_opt = sub->get_option("--seed");
  sub->add_flag("--unbreakable", cmd->unbreakable, "No bond ever breaks (elastic checks)");
  sub->add_option("--curve", cmd->curve_path, "Write the force-displacement curve (CSV)");
  sub->add_option("--curve-every", cmd->curve_every, "Steps between curve points (default: about 4000 points)")
      ->check(non_negative_integer);
  sub->add_option("--events", cmd->events_path, "Write the break log (CSV)");
  sub->add_option("--vtk-dir", cmd->vtk_dir, "Write VTK frames (.vtp) into this folder");
  sub->add_option("--vtk-every", cmd->vtk_every, "Steps between VTK frames")
      ->check(non_negative_integer)
      ->capture_default_str();
  sub->add_flag("--json", cmd->json, "Print the result as JSON");
  sub->add_flag("--converge-rate", cmd->converge,
                "Halve the platen speed from --rate-start (default --velocity) until the median peak force "
                "changes by less than --rate-tolerance; exit 1 if it never does");
  sub->add_option("--rate-tolerance", cmd->rate_tolerance, "Relative change of the peak force")->capture_default_str();
  sub->add_option("--rate-start", cmd->rate_start, "First platen speed (m/s)");
  sub->add_option("--rate-samples", cmd->rate_samples, "Strength samples per speed (median)")->capture_default_str();
  sub->add_option("--rate-halvings", cmd->rate_halvings, "At most this many halvings")->capture_default_str();
  sub->callback([cmd, &status] {
    // Values the options' types accept but the command cannot use (--vtk-every 0 divided by zero).
    if (cmd->vtk_every == 0) throw usage_error("--vtk-every must be >= 1 step, got 0");
    if (cmd->rate_samples < 1)
      throw usage_error("--rate-samples must be >= 1, got " + std::to_string(cmd->rate_samples));
    if (!(cmd->rate_start >= 0 && std::isfinite(cmd->rate_start)))
      throw usage_error("--rate-start must be > 0 m/s (or 0: --velocity), got " + detail::format_value(cmd->rate_start));
    status = cmd->engine.precision == "float" ? cmd->run<float>() : cmd->run<double>();
  });
  return sub;
}

}  // namespace crush::cli
