// Small, fast campaign designs and file helpers for the campaign tests.
#pragma once

#include <crush/campaign/campaign.hpp>
#include <crush/io/agglomerate_csv.hpp>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace crush::test {

#ifdef CRUSH_SANITIZED
inline constexpr std::size_t few_tests = 4;   // sanitizers run 10-50 times slower
#else
inline constexpr std::size_t few_tests = 12;
#endif

/// The 60-sub-sphere test grain (tests/data/grains/README.md), 179 bonds.
template <class T = double>
agglomerate<T> small60() {
  const std::string dir = std::string(CRUSH_TEST_DATA_DIR) + "/grains/";
  agglomerate<T> g = io::read_spheres_csv<T>(dir + "small60_spheres.csv");
  io::read_bonds_csv<T>(dir + "small60_bonds.csv", g);
  return g;
}

/// A fast test: 0.05 m/s, displacement cap 0.05 d (a few thousand steps on small60).
template <class T = double>
test_setup<T> fast_setup() {
  test_setup<T> s;
  s.test.velocity = T(0.05);
  s.test.max_strain = T(0.05);
  return s;
}

/// 60 sub-spheres packed in a 0.3 mm sphere (the recipe of small60), for per-test packings.
template <class T = double>
particle_design<T> packed60() {
  packing_options<T> o;
  o.count = 60;
  o.seed = 7;
  return particle_design<T>::packed_sphere(T(0.3e-3), o);
}

template <class T = double>
rectified_normal<T> paper_law() {
  return rectified_normal<T>(T(500e3), T(700e3));
}

/// A fresh empty directory under the system's temporary folder, removed afterwards.
struct scratch_dir {
  std::filesystem::path path;
  explicit scratch_dir(const std::string& name) {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() /
           ("crush-campaign-" + name + "-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::remove_all(path);
  }
  ~scratch_dir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::filesystem::path operator/(const std::string& s) const { return path / s; }
};

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << s;
}

/// The lines of a CSV file with its data rows sorted by their first field (the index).
inline std::string sorted_by_index(const std::string& text) {
  std::istringstream in(text);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::pair<unsigned long long, std::string>> rows;
  while (std::getline(in, line)) rows.emplace_back(std::stoull(line.substr(0, line.find(','))), line);
  std::sort(rows.begin(), rows.end());
  std::string out = header + "\n";
  for (const auto& [k, l] : rows) out += l + "\n";
  return out;
}

}  // namespace crush::test
