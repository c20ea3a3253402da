// examples/cli/campaign_command.hpp: the options of `crush campaign` and of the MPI driver
// crush-mpi (the same command line), the particle design they describe, the printed summary,
// the plots and the interruption by SIGINT/SIGTERM. See docs/campaign.md.
#pragma once

#include "cli.hpp"
#include "engine_options.hpp"

#include <crush/agglomerate/bonds.hpp>
#include <crush/campaign/campaign.hpp>
#include <crush/io/agglomerate_csv.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace crush::cli {

/// Set by SIGINT or SIGTERM: the campaign stops, keeps what is done, and says how to resume.
inline std::atomic<bool> campaign_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" inline void crush_campaign_on_signal(int sig) {
  if (campaign_interrupted.load()) {  // a second signal: the default action (terminate)
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  campaign_interrupted.store(true);
}

/// The exit status of an interrupted campaign (128 + SIGINT, the shell's convention).
inline constexpr int interrupted_status = 130;

struct campaign_command {
  // The particle: a packing recipe (default: the paper's) or a bonded grain from files.
  double radius = 0;          // m (0 with --count: the largest that fits)
  std::size_t count = 0;
  double polydispersity = 0;
  double interaction_factor = 1.1;
  std::uint64_t packing_seed = 0;
  std::string spheres, bonds;
  bool new_packing = false;
  bool orientation = false;
  // The campaign.
  std::size_t tests = 600;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  std::string out;
  bool resume = false;
  bool json = false;
  bool no_plots = false;
  std::size_t every = 50;
  double progress_interval = -1;
  engine_options engine = engine_options::for_campaigns();  // event solver with moments
  strength_options strength;
  std::vector<std::string> command_line;

  CLI::Option* radius_opt = nullptr;
  CLI::Option* count_opt = nullptr;
  CLI::Option* packing_seed_opt = nullptr;
  CLI::Option* spheres_opt = nullptr;

  static constexpr double default_diameter = 0.6e-3;  // m: the paper's particle
  static constexpr double default_radius = 0.03e-3;   // m
  static constexpr std::size_t default_count = 500;

  void add_to(CLI::App* sub) {
    engine.add_to(sub);
    if (CLI::Option* d = sub->get_option_no_throw("--diameter"))
      d->description("Grain diameter d (m): the sphere that is packed (default 0.6e-3), and the d of "
                     "sigma = F/d^2 (default with --spheres: the platen gap)");
    strength.add_to(sub, false);
    radius_opt = sub->add_option("--radius", radius,
                                 "Sub-sphere radius (m); default with neither --radius nor --count: 0.03e-3 and 500");
    count_opt = sub->add_option("--count", count, "Number of sub-spheres (alone: the largest radius that fits)");
    CLI::Option* poly = sub->add_option("--polydispersity", polydispersity, "Radii uniform in [R(1-p), R(1+p)]")
                            ->capture_default_str();
    CLI::Option* factor = sub->add_option("--interaction-factor", interaction_factor,
                                          "Bond pairs closer than f (R1 + R2) (YADE's interaction factor)")
                              ->capture_default_str();
    packing_seed_opt = sub->add_option("--packing-seed", packing_seed,
                                       "Seed of the particle's packing (default: --seed); same as crush pack --seed");
    CLI::Option* per_test = sub->add_flag("--new-packing-per-test", new_packing,
                                          "Pack a new particle for every test (packing seed from the test's stream)");
    spheres_opt = sub->add_option("--spheres", spheres, "Sub-spheres CSV (x,y,z,r in m) of a bonded grain")
                      ->check(CLI::ExistingFile);
    CLI::Option* bonds_opt =
        sub->add_option("--bonds", bonds, "Bonds CSV (i,j[,...]) of that grain; its strengths, if any, are not used")
            ->check(CLI::ExistingFile);
    spheres_opt->needs(bonds_opt);
    bonds_opt->needs(spheres_opt);
    for (CLI::Option* o : {radius_opt, count_opt, poly, factor, packing_seed_opt, per_test}) spheres_opt->excludes(o);
    packing_seed_opt->excludes(per_test);  // each test packs with its own seed then
    sub->add_flag("--random-orientation", orientation, "Rotate the particle uniformly at random for every test");
    sub->add_option("--tests", tests, "Number of tests")->capture_default_str()->check(CLI::PositiveNumber);
    sub->add_option("--seed", seed, "Master seed: test k draws from streams of stream_seed(seed, k)")
        ->capture_default_str();
    sub->add_option("--threads", threads, "Worker threads (0: every core)")->capture_default_str();
    sub->add_option("--out", out, "Campaign directory (results.csv, summary.json, ...)")->required();
    sub->add_flag("--resume", resume, "Continue the campaign in --out, skipping finished tests (same parameters)");
    sub->add_option("--every", every, "Tests between the checkpoints of the convergence table")
        ->capture_default_str()
        ->check(CLI::Range(std::size_t{2}, std::numeric_limits<std::size_t>::max()));
    sub->add_option("--progress-interval", progress_interval,
                    "Seconds between progress lines (default: 0.25 on a terminal, 30 otherwise)");
    sub->add_flag("--no-plots", no_plots, "Do not run scripts/plot_campaign.py at the end");
    sub->add_flag("--json", json, "Print summary.json on stdout");
  }

  bool from_files() const { return !spheres.empty(); }

  template <std::floating_point T>
  particle_design<T> design() const {
    particle_design<T> d = [&] {
      if (from_files()) {
        agglomerate<T> g = io::read_spheres_csv<T>(spheres);
        (void)io::read_bonds_csv<T>(bonds, g);
        if (g.bond_count() == 0) throw input_error(bonds, 0, 0, "no bonds: a campaign needs a bonded grain");
        return particle_design<T>::from_grain(std::move(g));
      }
      packing_options<T> p;
      const bool given = radius_opt->count() > 0 || count_opt->count() > 0;
      p.radius = static_cast<T>(given ? radius : default_radius);
      p.count = given ? count : default_count;
      p.polydispersity = static_cast<T>(polydispersity);
      p.seed = packing_seed_opt->count() > 0 ? packing_seed : seed;
      const double diameter = engine.diameter > 0 ? engine.diameter : default_diameter;
      return particle_design<T>::packed_sphere(static_cast<T>(diameter), p,
                                               bond_rule<T>::interaction_factor(static_cast<T>(interaction_factor)));
    }();
    d.new_packing_per_test(new_packing).random_orientation(orientation);
    return d;
  }

  /// The options that define the results, by their names on the command line: a resumed
  /// campaign with another value is refused with the option named.
  campaign_parameters option_parameters() const {
    campaign_parameters p;
    p.set("--precision", engine.precision);
    p.set("--seed", seed);
    if (from_files()) {
      p.set("--diameter", engine.diameter);
    } else {
      const bool given = radius_opt->count() > 0 || count_opt->count() > 0;
      p.set("--diameter", engine.diameter > 0 ? engine.diameter : default_diameter);
      p.set("--radius", given ? radius : default_radius);
      p.set("--count", static_cast<std::uint64_t>(given ? count : default_count));
      p.set("--polydispersity", polydispersity);
      p.set("--interaction-factor", interaction_factor);
      if (!new_packing) p.set("--packing-seed", packing_seed_opt->count() > 0 ? packing_seed : seed);
    }
    p.set("--new-packing-per-test", new_packing);
    p.set("--random-orientation", orientation);
    p.set("--distribution", strength.distribution);
    p.set("--mean", strength.mean);
    p.set("--sd", strength.sd);
    p.set("--one-draw", strength.one_draw);
    p.set("--solver", engine.solver);
    p.set("--velocity", engine.velocity);
    p.set("--damping", engine.damping);
    p.set("--dt-factor", engine.dt_factor);
    p.set("--dt", engine.dt);
    p.set("--young", engine.young);
    p.set("--poisson", engine.poisson);
    p.set("--friction-deg", engine.friction_deg);
    p.set("--density", engine.density);
    p.set("--platen-young", engine.platen_young);
    p.set("--stop-drop", engine.stop_drop);
    p.set("--max-strain", engine.max_strain);
    p.set("--max-steps", engine.max_steps);
    p.set("--failure", engine.failure);
    p.set("--bond-reference", engine.reference);
    p.set("--moments", engine.moments);
    p.set("--seat", engine.seat);
    if (engine.solver == "fire") {
      p.set("--fire-increment", engine.fire_increment);
      p.set("--fire-tolerance", engine.fire_tolerance);
      p.set("--fire-avalanche", engine.fire_avalanche);
      p.set("--fire-history", engine.fire_history);
      p.set("--fire-quiet-steps", static_cast<std::uint64_t>(engine.fire_quiet_steps));
    }
    if (engine.solver == "event") {
      p.set("--event-avalanche", engine.event_avalanche);
      p.set("--event-broken", engine.event_broken);
      p.set("--event-loose", engine.event_loose);
    }
    return p;
  }

  campaign_parameters info() const {
    campaign_parameters p;
    std::string line;
    for (const auto& a : command_line) line += (line.empty() ? "" : " ") + a;
    p.set("command", line);
    if (from_files()) {
      p.set("spheres_file", std::filesystem::absolute(spheres).string());
      p.set("bonds_file", std::filesystem::absolute(bonds).string());
    }
    return p;
  }

  campaign_options options() const {
    campaign_options o;
    o.tests = tests;
    o.seed = seed;
    o.threads = threads;
    o.out = out;
    o.resume = resume;
    o.draw = strength.one_draw ? strength_draw::one_draw : strength_draw::independent;
    o.convergence_every = every;
    o.extra_parameters = option_parameters();
    o.info = info();
    o.interrupt = &campaign_interrupted;
    return o;
  }

  /// SIGINT and SIGTERM stop the campaign cleanly (a second one terminates at once).
  static void install_signal_handlers() {
    std::signal(SIGINT, crush_campaign_on_signal);
    std::signal(SIGTERM, crush_campaign_on_signal);
  }
};

/// `value .. value` with 6 significant digits.
inline std::string g6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// The human-readable end of a campaign on stdout.
template <std::floating_point T>
void print_campaign_summary(std::ostream& os, const campaign_result<T>& r, const std::string& dir) {
  const campaign_summary<T>& s = r.summary;
  os << "crush campaign: " << s.n_done << " of " << s.n_tests << " tests done (" << s.new_tests << " in this run, "
     << s.resumed_tests << " before) in " << format_duration(s.wall_seconds) << " on " << s.threads << " thread"
     << (s.threads == 1 ? "" : "s");
  if (s.ranks > 1) os << " x " << s.ranks << " ranks";
  os << "\n";
  if (!r.resume.discarded_line.empty())
    os << "  (a half-written last line of results.csv, left by a killed run, was discarded and its test run again)\n";
  os << "  particle: " << g6(s.n_spheres_mean) << " sub-spheres, " << g6(s.bonds_initial_mean) << " bonds (mean)\n"
     << "  strength sigma = F/d^2: mean " << g6(static_cast<double>(s.sigma_mean)) << " Pa, sd "
     << g6(static_cast<double>(s.sigma_sd)) << " Pa";
  if (s.n_zero > 0) os << "; " << s.n_zero << " tests carried no force (not in the fit)";
  os << "\n";
  if (!s.fit) {
    os << "  no Weibull fit: " << s.fit_error << "\n";
  } else {
    const double c = 100 * static_cast<double>(s.confidence);
    os << "\nWeibull fit (maximum likelihood, " << s.fit->n << " strengths)\n"
       << "  m        " << g6(static_cast<double>(s.fit->m));
    if (std::isfinite(s.m_unbiased)) os << "   (unbiased " << g6(static_cast<double>(s.m_unbiased)) << ")";
    os << "   " << g6(c) << " % bounds " << g6(static_cast<double>(s.bounds.m_low)) << " .. "
       << g6(static_cast<double>(s.bounds.m_high)) << "\n"
       << "  sigma_0  " << g6(static_cast<double>(s.fit->sigma0)) << " Pa   " << g6(c) << " % bounds "
       << g6(static_cast<double>(s.bounds.sigma0_low)) << " .. " << g6(static_cast<double>(s.bounds.sigma0_high))
       << " Pa\n"
       << "  fit quality: Anderson-Darling A^2 " << g6(static_cast<double>(s.anderson_darling))
       << ", Kolmogorov-Smirnov D " << g6(static_cast<double>(s.ks.statistic)) << " (p = "
       << g6(static_cast<double>(s.ks.p_value)) << " for a fixed law: conservative)\n";
    os << "  " << weibull_verdict_text(weibull_test_5pct(static_cast<double>(s.anderson_darling), s.fit->n)) << "\n";
    os << "\nconvergence (running fit every " << s.convergence_every << " tests)\n"
       << "      n          m   m bounds                  sigma_0 (Pa)   sigma_0 bounds\n";
    for (const auto& p : s.convergence) {
      char line[200];
      std::snprintf(line, sizeof line, "  %5zu %10s   %-25s %-14s %s\n", p.n, g6(static_cast<double>(p.fit.m)).c_str(),
                    (g6(static_cast<double>(p.bounds.m_low)) + " .. " + g6(static_cast<double>(p.bounds.m_high))).c_str(),
                    g6(static_cast<double>(p.fit.sigma0)).c_str(),
                    (g6(static_cast<double>(p.bounds.sigma0_low)) + " .. " +
                     g6(static_cast<double>(p.bounds.sigma0_high)))
                        .c_str());
      os << line;
    }
    os << "  stabilised at n = " << s.stabilised_at << (s.stabilised ? "" : " (not before the last checkpoint)")
       << "\n";
  }
  os << "\nwrote " << dir << "/results.csv, summary.json, convergence.csv, survival.csv, timings.csv\n";
}

namespace detail {
/// Runs argv with stdout sent to stderr (so that --json output stays clean); the exit status,
/// or -1 if it could not be started.
inline int run_program(const std::vector<std::string>& argv) {
  std::cout.flush();
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::dup2(2, 1);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The Python that has matplotlib on Debian (/usr/bin/python3), else the first python3 on PATH;
/// $CRUSH_PYTHON overrides both.
inline std::string find_python() {
  if (const char* env = std::getenv("CRUSH_PYTHON")) return env;
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  if (const char* path = std::getenv("PATH")) {
    std::string p = path;
    for (std::size_t start = 0; start <= p.size();) {
      const std::size_t end = std::min(p.find(':', start), p.size());
      const std::string cand = p.substr(start, end - start) + "/python3";
      if (end > start && ::access(cand.c_str(), X_OK) == 0) return cand;
      start = end + 1;
    }
  }
  return "";
}
}  // namespace detail

/// Makes the plots of a campaign with scripts/plot_campaign.py; never fails the campaign: when
/// Python or matplotlib is missing it says how to make them later.
inline void make_campaign_plots(const std::string& dir) {
  const std::string script = std::string(CRUSH_SOURCE_DIR) + "/scripts/plot_campaign.py";
  const std::string python = detail::find_python();
  const std::string how = "/usr/bin/python3 " + script + " " + dir;
  if (::access(script.c_str(), R_OK) != 0) {
    std::cerr << "crush campaign: plots skipped: " << script << " not found\n";
    return;
  }
  if (python.empty() || ::access(python.c_str(), X_OK) != 0) {
    std::cerr << "crush campaign: plots skipped: no python3 found; with python3-matplotlib installed, run: " << how
              << "\n";
    return;
  }
  const int rc = detail::run_program({python, script, dir});
  if (rc == 0) std::cerr << "crush campaign: plots " << dir << "/weibull.png, survival.png, convergence.png\n";
  else if (rc == 4)
    std::cerr << "crush campaign: plots skipped: " << python
              << " has no matplotlib (Debian: apt-get install python3-matplotlib); then run: " << how << "\n";
  else
    std::cerr << "crush campaign: plots failed (" << python << " exited " << rc << "); run: " << how << "\n";
}

/// Prints the end of a campaign (summary.json on stdout with --json, else the text), makes the
/// plots, and returns the exit status (interrupted_status after SIGINT/SIGTERM).
template <std::floating_point T>
int finish_campaign_command(const campaign_command& c, const campaign_result<T>& r) {
  if (c.json) std::cout << summary_json(r.summary).dump(2) << '\n';
  else print_campaign_summary(std::cout, r, c.out);
  std::cout.flush();
  if (!c.no_plots && r.summary.fit) make_campaign_plots(c.out);
  if (campaign_interrupted.load() && !r.complete) {
    std::cerr << "crush campaign: interrupted: " << r.summary.n_done << " of " << r.summary.n_tests
              << " tests are in " << c.out << "/results.csv; continue with the same command and --resume\n";
    return interrupted_status;
  }
  return success;
}

/// Runs the threaded campaign of the command for scalar T (campaign_run_double.cpp, _float.cpp).
template <std::floating_point T>
int run_campaign_command(const campaign_command& c);

extern template int run_campaign_command<double>(const campaign_command&);
extern template int run_campaign_command<float>(const campaign_command&);

}  // namespace crush::cli
