// examples/cli/study_run_impl.hpp: one campaign point of `crush study` for scalar T (made for
// double and float in study_run_double.cpp / study_run_float.cpp).
#pragma once

#include "study_run.hpp"

#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/agglomerate/flaws.hpp>
#include <crush/campaign/campaign.hpp>

#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

namespace crush::cli {

namespace detail {

/// The mean and the sum of the wall times in DIR/timings.csv of tests 0 .. tests-1 (the last
/// line of an index counts: a test run again after a kill replaces its first time).
inline std::pair<double, double> test_times(const std::filesystem::path& dir, std::size_t tests) {
  std::ifstream in(dir / "timings.csv");
  std::map<std::uint64_t, double> t;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::uint64_t k = 0;
    char comma = 0;
    double s = 0;
    if (ls >> k >> comma >> s && k < tests) t[k] = s;
  }
  double sum = 0;
  for (const auto& [k, s] : t) sum += s;
  return {t.empty() ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(t.size()), sum};
}

template <std::floating_point T>
point_outcome outcome_of(const campaign_summary<T>& s, const std::vector<campaign_row<T>>& rows,
                         const std::filesystem::path& dir) {
  point_outcome o;
  o.n_tests = s.n_tests;
  o.n_done = s.n_done;
  o.n_fitted = s.n_fitted;
  o.n_zero = s.n_zero;
  o.complete = s.complete;
  if (s.fit) {
    o.m = static_cast<double>(s.fit->m);
    o.sigma0 = static_cast<double>(s.fit->sigma0);
    o.m_low = static_cast<double>(s.bounds.m_low);
    o.m_high = static_cast<double>(s.bounds.m_high);
    o.sigma0_low = static_cast<double>(s.bounds.sigma0_low);
    o.sigma0_high = static_cast<double>(s.bounds.sigma0_high);
    o.anderson_darling = static_cast<double>(s.anderson_darling);
    o.ks = static_cast<double>(s.ks.statistic);
  } else {
    o.fit_error = s.fit_error;
  }
  for (const auto& p : s.convergence)
    o.convergence.push_back({p.n, static_cast<double>(p.fit.m), static_cast<double>(p.bounds.m_low),
                             static_cast<double>(p.bounds.m_high), static_cast<double>(p.fit.sigma0),
                             static_cast<double>(p.bounds.sigma0_low), static_cast<double>(p.bounds.sigma0_high)});
  for (const auto& r : rows)
    o.rows.push_back({r.index, static_cast<double>(r.peak_force), static_cast<double>(r.sigma),
                      static_cast<double>(r.diameter)});
  std::tie(o.seconds_per_test, o.test_seconds) = test_times(dir, s.n_tests);
  return o;
}

}  // namespace detail

template <std::floating_point T>
point_outcome run_study_point(const study_point& pt, const std::filesystem::path& dir) {
  const campaign_command& c = pt.cmd;
  campaign_command cc = c;
  if (pt.diameter) cc.engine.diameter = *pt.diameter;  // sigma = F/d^2 with the packed d
  const test_setup<T> setup = cc.engine.setup<T>();
  const any_distribution<T> law = cc.strength.make<T>();
  const std::uint64_t packing_seed = c.packing_seed_opt && c.packing_seed_opt->count() > 0 ? c.packing_seed : c.seed;
  const bond_rule<T> rule = bond_rule<T>::interaction_factor(static_cast<T>(c.interaction_factor));
  particle_design<T> design = [&] {
    if (!pt.count) return c.design<T>();
    packing_options<T> p;
    p.radius = static_cast<T>(*pt.radius);
    p.count = *pt.count;
    p.polydispersity = static_cast<T>(c.polydispersity);
    p.seed = packing_seed;
    particle_design<T> d = particle_design<T>::packed_sphere(static_cast<T>(*pt.diameter), p, rule);
    d.new_packing_per_test(c.new_packing).random_orientation(c.orientation);
    return d;
  }();
  campaign_options opt = cc.options();
  opt.out = dir;
  if (pt.count) {
    opt.extra_parameters.set("--diameter", *pt.diameter);
    opt.extra_parameters.set("--radius", *pt.radius);
    opt.extra_parameters.set("--count", static_cast<std::uint64_t>(*pt.count));
  }
  progress_line<T> progress(std::cerr, ::isatty(2) == 1, c.progress_interval);

  if (!pt.omitted_fraction) {
    const campaign_result<T> r = run_campaign(design, law, setup, opt, progress);
    return detail::outcome_of(r.summary, r.rows, dir);
  }

  // Flaws by omission: test k removes its own random set of sub-spheres (stream 3 of s_k) from the
  // shared packing, bonds the rest, keeps the largest fragment, and draws its (constant) bond
  // strengths from stream 0 as every campaign does.
  const double fraction = *pt.omitted_fraction;
  opt.extra_parameters.set("--omitted-fraction", fraction);
  campaign_session<T> session(describe_campaign(design, law, setup, opt), opt);
  const unsigned threads = resolve_threads(opt.threads);
  campaign_control flags;
  if (!session.pending().empty()) {
    const std::shared_ptr<const agglomerate<T>> base = design.base_grain();
    if (!base) throw usage_error("crush study flaws: needs one packed particle (not --new-packing-per-test)");
    auto make_worker = [&](unsigned t) {
      return [&, t, strengths = bond_strengths<T>{}](std::uint64_t k) mutable -> std::optional<campaign_row<T>> {
        const auto t0 = std::chrono::steady_clock::now();
        const std::uint64_t s = stream_seed(c.seed, k);
        random_engine holes = make_stream(s, 3);
        agglomerate<T> g = omit_sub_spheres(*base, fraction, holes);
        detect_bonds(g, rule);
        g = keep_largest_fragment(g);
        const configured_test<T> test(g, setup);
        random_engine e = make_stream(s, 0);
        sample_strengths(law, g, e, strengths, opt.draw);
        const test_result<T> res = test.run(strengths);
        campaign_row<T> row = make_campaign_row(k, s, res, g.size());
        row.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        row.thread = t;
        return row;
      };
    };
    try {
      run_indices<campaign_row<T>>(
          session.pending(), threads, make_worker,
          [&](campaign_row<T>&& r) {
            session.record(r);
            progress.on_result(r, session.progress(threads));
            return control::proceed;
          },
          [&] {
            if (opt.interrupt && opt.interrupt->load()) {
              flags.abandon.store(true);
              flags.stop.store(true);
            }
          },
          flags, opt.poll_period);
    } catch (const campaign_error&) {
      (void)session.finish(threads, 1, true);
      throw;
    }
  }
  const campaign_result<T> r = session.finish(threads, 1, flags.stop.load());
  progress.on_end(r);
  return detail::outcome_of(r.summary, r.rows, dir);
}

}  // namespace crush::cli
