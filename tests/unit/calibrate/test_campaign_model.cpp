// The DEM forward model of a calibration on the 60-sub-sphere grain (event-driven solver with
// moments, a few tests): one resumable campaign directory per evaluation, read back when asked
// again, common random numbers across (Av, SD), and an interruption that keeps what is done.
#include <crush/calibrate/campaign_model.hpp>
#include <crush/io/agglomerate_csv.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <random>
#include <string>

using namespace crush;

namespace {

agglomerate<double> small60() {
  const std::string dir = std::string(CRUSH_TEST_DATA_DIR) + "/grains/";
  agglomerate<double> g = io::read_spheres_csv<double>(dir + "small60_spheres.csv");
  io::read_bonds_csv<double>(dir + "small60_bonds.csv", g);
  return g;
}

test_setup<double> event_setup() {
  test_setup<double> s;
  s.integrator = integrator_kind::event;
  s.moments = true;
  return s;
}

struct scratch {
  std::filesystem::path path;
  scratch() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() / ("crush-calibrate-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::remove_all(path);
  }
  ~scratch() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

#ifdef CRUSH_SANITIZED
constexpr std::size_t n_tests = 3;
#else
constexpr std::size_t n_tests = 6;
#endif

}  // namespace

TEST_CASE("campaign_model: a campaign directory per evaluation, read back when asked again", "[calibrate][dem]") {
  scratch dir;
  campaign_options base;
  base.threads = 2;
  campaign_model<double> model(particle_design<double>::from_grain(small60()), event_setup(), base, dir.path);
  const forward_sample<double> a = model(500e3, 700e3, 1, n_tests);
  CHECK_FALSE(a.reused);
  CHECK(a.strengths.size() == n_tests);
  CHECK(std::filesystem::exists(model.directory(500e3, 700e3, 1) / "results.csv"));
  CHECK(std::filesystem::exists(model.directory(500e3, 700e3, 1) / "summary.json"));
  CHECK(a.location == model.directory(500e3, 700e3, 1).string());

  const forward_sample<double> again = model(500e3, 700e3, 1, n_tests);
  CHECK(again.reused);
  CHECK(again.strengths == a.strengths);

  // Another seed is another campaign with other strengths; another SD/Av at the same seed uses the
  // same standard normal draws (common random numbers), so its strengths differ but are not new
  // random numbers: the same seed twice gives the same sample (above).
  const forward_sample<double> b = model(500e3, 700e3, 2, n_tests);
  CHECK_FALSE(b.reused);
  CHECK(b.strengths != a.strengths);
  CHECK(model.directory(500e3, 700e3, 2) != model.directory(500e3, 700e3, 1));
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator()) == 2);
}

TEST_CASE("campaign_model: an interrupted evaluation throws and is continued", "[calibrate][dem]") {
  scratch dir;
  campaign_options base;
  base.threads = 1;
  base.max_new_tests = 2;  // a simulated interruption after 2 tests
  campaign_model<double> cut(particle_design<double>::from_grain(small60()), event_setup(), base, dir.path);
  CHECK_THROWS_AS(cut(500e3, 700e3, 1, n_tests), calibration_interrupted);
  base.max_new_tests = 0;
  campaign_model<double> model(particle_design<double>::from_grain(small60()), event_setup(), base, dir.path);
  const forward_sample<double> s = model(500e3, 700e3, 1, n_tests);
  CHECK_FALSE(s.reused);  // 4 tests run now, 2 read back
  CHECK(s.strengths.size() == n_tests);
}
