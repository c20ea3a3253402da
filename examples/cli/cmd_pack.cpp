// examples/cli/cmd_pack.cpp: the `crush pack` subcommand: fill a grain shape with a dense random
// packing of sub-spheres, bond them, and write spheres.csv, bonds.csv and agglomerate.vtp.
#include "cli.hpp"

#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/agglomerate/flaws.hpp>
#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/agglomerate/orientation.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/io/agglomerate_csv.hpp>
#include <crush/io/mesh_io.hpp>
#include <crush/io/vtk.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace crush::cli {

namespace {

struct pack_args {
  double diameter = 0;
  double radius = 0;
  std::size_t count = 0;
  std::string shape = "sphere";
  std::string axes;
  std::string mesh;
  double polydispersity = 0;
  double interaction_factor = 0;
  double bond_gap = -1;
  std::uint64_t seed = 1;
  bool jam = false;
  bool orient = false;
  double omit = 0;
  bool keep_largest = false;
  std::string out;
  bool json = false;
};

std::vector<double> parse_axes(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(x > 0) || !std::isfinite(x))
      throw usage_error("--axes: expected three positive numbers a,b,c, got '" + s + "'");
    v.push_back(x);
  }
  if (v.size() != 3) throw usage_error("--axes: expected three positive numbers a,b,c, got '" + s + "'");
  return v;
}

template <class S>
int run_pack(const S& shape, const pack_args& a, const std::string& shape_name) {
  const auto t0 = std::chrono::steady_clock::now();
  packing_options<double> opt;
  opt.count = a.count;
  opt.radius = a.radius;
  opt.polydispersity = a.polydispersity;
  opt.seed = a.seed;
  opt.jam = a.jam;
  packing_result<double> p = pack(shape, opt);
  const double pack_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  agglomerate<double> g = std::move(p.grain);
  std::size_t omitted = 0;
  if (a.omit > 0) {
    random_engine e = make_stream(a.seed, 2);  // stream 2: flaws by omission
    const std::size_t before = g.size();
    g = omit_sub_spheres(g, a.omit, e);
    omitted = before - g.size();
    if (g.size() == 0)
      throw usage_error("--omit " + detail::format_value(a.omit) + " removes all " + std::to_string(before) +
                        " sub-spheres: nothing is left to bond");
  }
  if (a.orient) {
    random_engine e = make_stream(a.seed, 1);  // stream 1: orientation
    randomly_orient(g, e);
  }
  const bond_rule<double> rule = a.bond_gap >= 0 ? bond_rule<double>::gap(a.bond_gap)
                                                 : bond_rule<double>::interaction_factor(a.interaction_factor);
  detect_bonds(g, rule);
  std::size_t dropped = 0;
  if (a.keep_largest) {
    const std::size_t before = g.size();
    g = keep_largest_fragment(g);
    dropped = before - g.size();
  }
  const bond_report<double> b = describe_bonds(g);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::filesystem::create_directories(a.out);
  const std::string dir = a.out + "/";
  io::write_spheres_csv(dir + "spheres.csv", g);
  io::write_bonds_csv(dir + "bonds.csv", g);
  io::write_vtp(dir + "agglomerate.vtp", g);

  double vol = 0;
  for (double r : g.radii) vol += 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
  nlohmann::json j;
  j["shape"] = shape_name;
  j["diameter_m"] = number(g.diameter);
  j["n_spheres"] = g.size();
  j["radius_m"] = number(p.report.mean_radius);
  j["solid_fraction"] = number(vol / shape.volume());
  j["packed_solid_fraction"] = number(p.report.solid_fraction);
  j["polydispersity"] = a.polydispersity;
  j["n_bonds"] = b.n_bonds;
  j["coordination"] = number(b.coordination);
  j["connected"] = b.connected;
  j["n_fragments"] = b.n_fragments;
  j["largest_fragment"] = b.largest_fragment;
  j["unbonded_spheres"] = b.unbonded;
  j["max_overlap"] = number(p.report.max_overlap);
  j["max_overlap_over_radius"] = number(p.report.max_overlap / p.report.mean_radius);
  j["min_clearance_m"] = number(p.report.min_clearance);
  if (a.bond_gap >= 0) j["bond_gap_m"] = a.bond_gap;
  else j["interaction_factor"] = a.interaction_factor;
  if (a.jam) j["jamming_scale"] = number(p.report.jamming_scale);
  j["omitted_spheres"] = omitted;
  j["dropped_spheres"] = dropped;
  j["randomly_oriented"] = a.orient;
  j["seed"] = a.seed;
  j["iterations"] = p.report.iterations;
  j["relaxations"] = p.report.relaxations;
  j["pack_seconds"] = pack_seconds;
  j["seconds"] = seconds;
  j["files"] = {dir + "spheres.csv", dir + "bonds.csv", dir + "agglomerate.vtp"};
  if (a.json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << "packed " << g.size() << " sub-spheres of radius " << p.report.mean_radius << " m in a " << shape_name
              << " of diameter " << g.diameter << " m: solid fraction " << vol / shape.volume() << ", max overlap "
              << p.report.max_overlap / p.report.mean_radius << " R (negative: smallest gap)\n"
              << "bonds: " << b.n_bonds << ", coordination " << b.coordination << ", "
              << (b.connected ? "connected" : "NOT connected: " + std::to_string(b.n_fragments) + " fragments, " +
                                                  std::to_string(b.unbonded) + " sub-sphere(s) without a bond")
              << "\nwrote " << dir << "spheres.csv, bonds.csv, agglomerate.vtp (" << seconds << " s)\n";
  }
  return success;
}

}  // namespace

CLI::App* add_pack(CLI::App& root, int& status) {
  CLI::App* sub = root.add_subcommand("pack", "Fill a grain shape with a dense bonded packing of sub-spheres");
  auto a = std::make_shared<pack_args>();
  sub->add_option("--diameter", a->diameter, "grain diameter d in m (ellipsoid, mesh: volume-equivalent diameter)")->required();
  auto* r = sub->add_option("--radius", a->radius, "sub-sphere (mean) radius in m; alone: as many as fit");
  auto* n = sub->add_option("--count", a->count, "number of sub-spheres; alone: the largest radius that fits")
                ->check(non_negative_integer);
  sub->add_option("--shape", a->shape, "sphere (default), ellipsoid or mesh")->check(CLI::IsMember({"sphere", "ellipsoid", "mesh"}));
  sub->add_option("--axes", a->axes, "ellipsoid axis ratios a,b,c (scaled to the volume-equivalent --diameter)");
  sub->add_option("--mesh", a->mesh, "closed triangle mesh, .stl (ASCII or binary) or .obj; scaled to --diameter");
  sub->add_option("--polydispersity", a->polydispersity, "radii uniform in [R(1-p), R(1+p)], 0 <= p <= 0.9 (default 0)");
  auto* f = sub->add_option("--interaction-factor", a->interaction_factor,
                            "bond pairs closer than f (R1 + R2) (YADE's interaction factor; default 1.1)");
  auto* gap = sub->add_option("--bond-gap", a->bond_gap, "bond pairs whose gap is below g (m)");
  f->excludes(gap);
  gap->excludes(f);
  sub->add_option("--seed", a->seed, "seed of the packing (default 1)");
  sub->add_flag("--jam", a->jam, "compress to jamming and scale the radii back (slower; see docs/agglomerates.md)");
  sub->add_flag("--random-orientation", a->orient, "rotate the grain uniformly at random (seed stream 1)");
  sub->add_option("--omit", a->omit, "flaws by omission: remove this fraction of sub-spheres before bonding");
  sub->add_flag("--keep-largest", a->keep_largest, "keep only the largest bonded fragment");
  sub->add_option("--out", a->out, "output directory (created)")->required();
  sub->add_flag("--json", a->json, "print a JSON summary");
  sub->callback([a, r, n, f, gap, &status] {
    pack_args& x = *a;
    if (!(x.diameter > 0) || !std::isfinite(x.diameter))
      throw usage_error("--diameter must be > 0 m, got " + detail::format_value(x.diameter));
    if (r->count() == 0 && n->count() == 0) throw usage_error("crush pack: give --radius, --count or both");
    if (x.out.empty()) throw usage_error("--out must name a directory, got ''");  // "" + "/" is the root
    // 0 means "not given" inside pack_args; given explicitly it is a value out of the domain.
    if (r->count() > 0 && !(x.radius > 0 && std::isfinite(x.radius)))
      throw usage_error("--radius must be > 0 m, got " + detail::format_value(x.radius));
    if (n->count() > 0 && x.count == 0) throw usage_error("--count must be >= 1, got 0");
    if (gap->count() > 0 && !(x.bond_gap >= 0))
      throw usage_error("--bond-gap must be a finite gap >= 0 m, got " + detail::format_value(x.bond_gap));
    if (f->count() > 0 && !(x.interaction_factor >= 1 && x.interaction_factor <= 2))
      throw usage_error("--interaction-factor must be in [1, 2], got " + detail::format_value(x.interaction_factor));
    if (!(x.polydispersity >= 0 && x.polydispersity <= 0.9))
      throw usage_error("--polydispersity must be in [0, 0.9], got " + detail::format_value(x.polydispersity));
    if (!(x.omit >= 0 && x.omit < 1)) throw usage_error("--omit must be in [0, 1), got " + detail::format_value(x.omit));
    if (x.bond_gap < 0) {
      if (x.interaction_factor == 0) x.interaction_factor = 1.1;
      if (!(x.interaction_factor >= 1 && x.interaction_factor <= 2))
        throw usage_error("--interaction-factor must be in [1, 2], got " + detail::format_value(x.interaction_factor));
    } else if (!std::isfinite(x.bond_gap)) {
      throw usage_error("--bond-gap must be a finite gap >= 0 m, got " + detail::format_value(x.bond_gap));
    }
    if (!x.mesh.empty() && x.shape == "sphere") x.shape = "mesh";
    if (x.shape == "mesh" && x.mesh.empty()) throw usage_error("--shape mesh needs --mesh FILE");
    if (x.shape != "mesh" && !x.mesh.empty()) throw usage_error("--mesh FILE needs --shape mesh, got --shape " + x.shape);
    if (x.shape != "ellipsoid" && !x.axes.empty()) throw usage_error("--axes needs --shape ellipsoid, got --shape " + x.shape);
    if (x.shape == "sphere") {
      status = run_pack(sphere_shape<double>(x.diameter), x, "sphere");
    } else if (x.shape == "ellipsoid") {
      if (x.axes.empty()) throw usage_error("--shape ellipsoid needs --axes a,b,c");
      const auto ax = parse_axes(x.axes);
      status = run_pack(ellipsoid_shape<double>::from_ratios(x.diameter, ax[0], ax[1], ax[2]), x, "ellipsoid");
    } else {
      const auto m = io::read_mesh<double>(x.mesh);
      status = run_pack(mesh_shape<double>::with_volume_diameter(m, x.diameter), x, "mesh");
    }
  });
  return sub;
}

}  // namespace crush::cli
