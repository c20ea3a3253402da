// Calibration with synthetic forward models: strengths from a known Weibull law whose modulus is
// a known function of r = SD/Av and whose scale is a known function of Av, drawn with common
// random numbers (the same uniforms for the same seed at every (Av, SD), as a DEM campaign does).
//
// With u_i fixed by the seed, x_i = s(Av) E_i^(1/g(r)), E_i = -ln(1 - u_i) ~ Exp(1). The Weibull
// MLE is equivariant: m_hat(x) = g(r) kappa and sigma0_hat(x) = s(Av) eta^(1/g(r)), where
// (kappa, eta) is the fit of the E_i (true values 1, 1). So the calibration must find
// g(r_hat) kappa = m* and s(Av_hat) eta^(1/g) = sigma_0*, and the distance of (r_hat, Av_hat)
// from the true (r, Av) (those of the exact law) is the sampling error of (kappa, eta):
// sd(ln kappa) = sqrt(6)/pi/sqrt(n), sd(ln eta) = sqrt(1.109/n) (Thoman, Bain & Antle 1969,
// asymptotic; n = 300 here). The tolerances below are 4 of these standard deviations (a false
// failure has probability < 1e-4 over seeds) plus the calibration's own stopping tolerance.
#include <crush/calibrate/calibrate.hpp>
#include <crush/core/random.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

using namespace crush;

namespace {

// g(r) = m1 r^-a (monotone), s(Av) = c Av_ref (Av/Av_ref)^p, optionally m also drifting with Av.
template <class T>
struct synthetic_law {
  double m1 = 3.2;    // m at r = 1
  double a = 0.8;
  double c = 5.8;     // sigma_0 / Av at Av = Av_ref
  double p = 1.0;     // sigma_0 proportional to Av when 1
  double av_ref = 500e3;
  double m_drift = 0; // m multiplied by (Av/Av_ref)^m_drift (a rate-dependent law)
  int calls = 0;

  double g(double r) const { return m1 * std::pow(r, -a); }
  double scale(double av) const { return c * av_ref * std::pow(av / av_ref, p); }

  std::vector<T> operator()(T mean, T sd, std::uint64_t seed, std::size_t n) {
    ++calls;
    const double r = static_cast<double>(sd) / static_cast<double>(mean);
    const double m = g(r) * std::pow(static_cast<double>(mean) / av_ref, m_drift);
    const double s = scale(static_cast<double>(mean));
    random_engine e = make_stream(seed, 0);
    std::vector<T> x(n);
    for (auto& v : x) {
      const double u = uniform01<double>(e);
      v = static_cast<T>(s * std::pow(-std::log1p(-u), 1 / m));
    }
    return x;
  }
  // The exact (r, Av) of the target.
  double true_ratio(double m_star) const { return std::pow(m1 / m_star, 1 / a); }
  double true_mean(double s_star) const { return av_ref * std::pow(s_star / (c * av_ref), 1 / p); }
};

const double se_m300 = std::sqrt(6.0) / 3.14159265358979323846 / std::sqrt(300.0);  // 0.0450
const double se_eta300 = std::sqrt(1.109 / 300.0);                                  // 0.0608

// n strengths of the Weibull law (scale, m) with the uniforms of `seed` (common random numbers).
std::vector<double> weibull_strengths(double scale, double m, std::uint64_t seed, std::size_t n) {
  random_engine e = make_stream(seed, 0);
  std::vector<double> x(n);
  for (auto& v : x) v = scale * std::pow(-std::log1p(-uniform01<double>(e)), 1 / m);
  return x;
}

// The fit (kappa, eta) of seed's n Exp(1) draws, the uniforms every synthetic law above uses.
stats::weibull_fit<double> unit_fit(std::uint64_t seed, std::size_t n) {
  const auto unit = weibull_strengths(1.0, 1.0, seed, n);
  return stats::fit_weibull_mle(std::span<const double>(unit));
}

}  // namespace

TEMPLATE_TEST_CASE("calibrate recovers (Av, SD) of a synthetic law", "[calibrate]", float, double) {
  synthetic_law<TestType> law;
  calibration_options o;  // 300 tests, r in [0.1, 3], 4 scan points
  const calibration_target<TestType> target{TestType(3.2), TestType(2.9e6)};
  std::vector<calibration_evaluation<TestType>> seen;
  const auto r = calibrate(target, o, law, [&](const calibration_evaluation<TestType>& e) { seen.push_back(e); });

  REQUIRE(r.status == calibration_status::converged);
  CHECK(r.monotone);
  CHECK(r.crossings.size() == 1);
  CHECK(seen.size() == r.evaluations.size());
  CHECK(r.model_calls == static_cast<std::size_t>(law.calls));
  // The search seeds' fit meets the targets within the stopping tolerances (no sampling error:
  // the same seeds as the search). Float: the fit itself is exact to ~1e-6 relative.
  CHECK(std::abs(std::log(double(r.search_m) / 3.2)) <= r.tolerance.m);
  CHECK(std::abs(double(r.search_sigma0) / 2.9e6 - 1) <= r.tolerance.sigma0 + 1e-5);
  // The scaling holds for this law: one rescaled evaluation, slope 1.
  CHECK(r.scaling_holds);
  CHECK(r.scale_iterations == 1);
  CHECK(double(r.scale_exponent) == Approx(1.0).margin(1e-4));
  // (r, Av) vs the exact law, within the sampling error: ln(r_hat/r) = ln(kappa)/a (+ tolerance/a),
  // ln(Av_hat/Av) = -ln(eta)/g (+ tolerance), with g >= m* exp(-4 se - tol).
  const double r_true = law.true_ratio(3.2), av_true = law.true_mean(2.9e6);
  CHECK(std::abs(std::log(double(r.ratio) / r_true)) <= (4 * se_m300 + r.tolerance.m) / law.a);
  const double g_low = 3.2 * std::exp(-4 * se_m300 - r.tolerance.m);
  CHECK(std::abs(std::log(double(r.mean) / av_true)) <= 4 * se_eta300 / g_low + r.tolerance.sigma0);
  CHECK(double(r.sd) == Approx(double(r.mean) * double(r.ratio)).epsilon(1e-5));
  // The verification: fresh seeds (seed + 1), so its m and sigma_0 carry their own sampling error
  // plus the search's: |ln(m_v/m*)| <= 4 sqrt(2) se + tol.
  REQUIRE(r.verification);
  CHECK(r.verification->seed == o.seed + 1);
  CHECK(r.verification->phase == calibration_phase::verify);
  CHECK(r.evaluations.back().phase == calibration_phase::verify);
  CHECK(std::abs(std::log(double(r.verification->fit.m) / 3.2)) <= 4 * std::sqrt(2.0) * se_m300 + r.tolerance.m);
  CHECK(std::abs(std::log(double(r.verification->fit.sigma0) / 2.9e6)) <=
        4 * std::sqrt(2.0) * se_eta300 / g_low + r.tolerance.sigma0);
  CHECK(r.verification->bounds.m_low < r.verification->fit.m);
  CHECK(r.verification->bounds.m_high > r.verification->fit.m);
  // The verification's A^2 is that of its strengths (the model again, same seed) against its fit.
  const auto xv = law(r.verification->mean, r.verification->sd, r.verification->seed, r.verification->tests);
  CHECK(double(r.verification->anderson_darling) ==
        Approx(double(stats::anderson_darling(std::span<const TestType>(xv), r.verification->fit))));
}

TEST_CASE("calibrate: common random numbers make the search cheap and repeatable", "[calibrate]") {
  synthetic_law<double> law;
  calibration_options o;
  const calibration_target<double> target{3.2, 2.9e6};
  const auto a = calibrate(target, o, law);
  const auto b = calibrate(target, o, law);
  CHECK(a.mean == b.mean);
  CHECK(a.sd == b.sd);
  CHECK(a.evaluations.size() == b.evaluations.size());
  // The scan (4) + a few TOMS 748 steps on a smooth curve + the scaling check + the verification.
  CHECK(a.evaluations.size() <= 12);
  for (std::size_t i = 0; i < a.evaluations.size(); ++i) CHECK(a.evaluations[i].number == i + 1);
}

TEST_CASE("calibrate: unreachable targets are reported with the achievable range", "[calibrate]") {
  synthetic_law<double> law;
  calibration_options o;
  // g(0.1) = 3.2 * 0.1^-0.8 = 20.2, g(3) = 3.2 * 3^-0.8 = 1.33: the searched range gives m in
  // about [1.33, 20.2] (times kappa, within 4 se of 1).
  for (double m_star : {40.0, 0.8}) {
    const auto r = calibrate(calibration_target<double>{m_star, 2.9e6}, o, law);
    CHECK(r.status == calibration_status::unreachable);
    CHECK_THAT(r.message, Catch::Contains("unreachable"));
    CHECK(std::isnan(r.mean));
    CHECK_FALSE(r.verification);
    CHECK(r.achievable_m_low == Approx(law.g(3.0)).epsilon(4 * se_m300));
    CHECK(r.achievable_m_high == Approx(law.g(0.1)).epsilon(4 * se_m300));
    CHECK(r.evaluations.size() == o.scan_points);  // nothing is searched
  }
}

TEST_CASE("calibrate: the scaling check detects sigma_0 not proportional to Av and iterates", "[calibrate]") {
  synthetic_law<double> law;
  law.p = 0.7;  // sigma_0 ~ Av^0.7: the proportional step misses sigma_0*
  calibration_options o;
  o.initial_mean = 200e3;  // the final Av is ~500 kPa: the proportional step misses by 2.5^-0.3 - 1 = -24 %
  const calibration_target<double> target{3.2, 2.9e6};
  const auto r = calibrate(target, o, law);
  REQUIRE(r.status == calibration_status::converged);
  CHECK_FALSE(r.scaling_holds);
  CHECK(std::abs(double(r.first_scale_error)) > r.tolerance.sigma0);
  CHECK(r.scale_iterations >= 2);
  // Common random numbers: sigma0_hat = s(Av) eta^(1/g) exactly, so the measured slope is p.
  CHECK(double(r.scale_exponent) == Approx(0.7).margin(1e-6));
  CHECK(std::abs(double(r.search_sigma0) / 2.9e6 - 1) <= r.tolerance.sigma0);
  // Av_hat vs the exact law: ln(Av_hat/Av) = -ln(eta)/(g p) (+ tolerance/p).
  const double g_low = 3.2 * std::exp(-4 * se_m300 - r.tolerance.m);
  CHECK(std::abs(std::log(double(r.mean) / law.true_mean(2.9e6))) <=
        (4 * se_eta300 / g_low + r.tolerance.sigma0) / law.p);
}

TEST_CASE("calibrate: m drifting with Av is searched again at the new Av", "[calibrate]") {
  synthetic_law<double> law;
  law.m_drift = 0.1;  // m ~ Av^0.1 (a rate-dependent law)
  calibration_options o;
  o.initial_mean = 200e3;  // the final Av is ~500 kPa: there m is 2.5^0.1 = 1.096 times the searched one
  const auto r = calibrate(calibration_target<double>{3.2, 2.9e6}, o, law);
  REQUIRE(r.status == calibration_status::converged);
  CHECK(r.passes >= 2);
  CHECK(std::abs(std::log(double(r.search_m) / 3.2)) <= r.tolerance.m);
  CHECK(std::abs(double(r.search_sigma0) / 2.9e6 - 1) <= r.tolerance.sigma0);
}

TEST_CASE("calibrate: the joint steps' local model recovers a linear law and refuses points on a line",
          "[calibrate]") {
  // u = (ln m, ln sigma_0) = a + J (x, y) exactly: least squares returns J to rounding.
  const double j[2][2] = {{-0.8, -0.6}, {-1.5, 1.0}};
  auto point = [&](double x, double y) {
    return std::array<double, 4>{x, y, 1.2 + j[0][0] * x + j[0][1] * y, 15.0 + j[1][0] * x + j[1][1] * y};
  };
  std::vector<std::array<double, 4>> pts{point(0, 0), point(0.3, 0.01), point(-0.2, 0.05), point(0.1, -0.04)};
  const auto jm = detail::fit_joint_model(pts, 0.01);
  REQUIRE(jm.ok);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) CHECK(jm.j[a][b] == Approx(j[a][b]).margin(1e-12));
  CHECK(jm.spread > 0.01);
  // An Av iteration's series: one r, several Av. No slope in r can be told from it.
  std::vector<std::array<double, 4>> line{point(0.1, 0), point(0.1, 0.05), point(0.1, 0.1), point(0.1, 0.2)};
  const auto jl = detail::fit_joint_model(line, 0.01);
  CHECK_FALSE(jl.ok);
  CHECK(jl.spread < 1e-12);
  // A short baseline: the least-spread direction spans 0.005 (rms) < 0.01.
  std::vector<std::array<double, 4>> thin{point(0, 0), point(0.3, 0.005), point(0.6, 0), point(0.3, -0.005)};
  const auto jt = detail::fit_joint_model(thin, 0.01);
  CHECK_FALSE(jt.ok);
  CHECK(jt.spread == Approx(std::sqrt(2 * 0.005 * 0.005 / 4)).epsilon(1e-9));
  CHECK_FALSE(detail::fit_joint_model({point(0, 0), point(1, 1)}, 0.0).ok);  // 2 points: 3 unknowns
}

TEST_CASE("calibrate: an evaluation of the passes that met both targets is the answer", "[calibrate]") {
  // m = 3.2 r^-0.8 kappa (Av plays no part), sigma_0 = c Av eta^(1/m), 5 % higher above 500.5 kPa.
  // c puts sigma_0 at the first Av (500 kPa) 0.1 % below sigma_0* (tol_s is 0.48 %: the eta^(1/m)
  // of the searched r differs from eta^(1/m*) by |ln eta| tol_m / m* ~ 2e-4). The search of r
  // meets m* there; the Av step goes 0.1 % up, past the jump: sigma_0 5 % off, and with one Av
  // evaluation allowed the passes end off target. The search's evaluation met both: it is kept,
  // converged, without a joint step.
  const double ln_eta = std::log(unit_fit(1, 300).sigma0);
  const double c = 0.999 * 2.9e6 / (500e3 * std::exp(ln_eta / 3.2));
  auto law = [&](double mean, double sd, std::uint64_t seed, std::size_t n) {
    return weibull_strengths(c * mean * (mean > 500.5e3 ? 1.05 : 1.0), 3.2 * std::pow(sd / mean, -0.8), seed, n);
  };
  calibration_options o;
  o.max_scale_iterations = 1;
  const auto r = calibrate(calibration_target<double>{3.2, 2.9e6}, o, law);
  INFO(r.message);
  REQUIRE(r.status == calibration_status::converged);
  CHECK_THAT(r.message, Catch::Contains("met both targets"));
  CHECK_THAT(r.message, Catch::Contains("sigma_0 did not reach"));  // what the passes said
  CHECK(r.joint_steps == 0);
  CHECK(r.mean == 500e3);
  CHECK(std::abs(std::log(r.search_m / 3.2)) <= r.tolerance.m);
  CHECK(std::abs(r.search_sigma0 / 2.9e6 - 1) <= r.tolerance.sigma0);
  REQUIRE(r.verification);
  CHECK(r.verification->mean == r.mean);
}

TEST_CASE("calibrate: joint steps converge where the alternation of r and Av diverges", "[calibrate]") {
  // m = 3.2 r^-0.8 (Av/500 kPa)^-0.6 kappa and sigma_0 = 5.8 Av r^-1.5 eta^(1/m): both depend on
  // both. Per pass, the search of r at fixed Av and the Av step at fixed r are one Gauss-Seidel
  // sweep on the log-linear system J (ln r, ln Av) = const with J = [[-0.8, -0.6], [-1.5, 1]]:
  // the error is multiplied by J12 J21 / (J11 J22) = (-0.6)(-1.5)/((-0.8)(1)) = -1.125 per pass,
  // so from Av = 200 kPa the passes move away from the answer (r = 1, Av = 500 kPa for
  // kappa = eta = 1). A Newton step on a least-squares model of the evaluations is exact for
  // ln m (ln kappa is a constant) and nearly so for ln sigma_0 (the eta^(1/m) term).
  auto law = [](double mean, double sd, std::uint64_t seed, std::size_t n) {
    const double r = sd / mean;
    return weibull_strengths(5.8 * mean * std::pow(r, -1.5), 3.2 * std::pow(r, -0.8) * std::pow(mean / 500e3, -0.6),
                             seed, n);
  };
  const calibration_target<double> target{3.2, 2.9e6};
  calibration_options o;
  o.initial_mean = 200e3;
  o.max_joint_steps = 0;
  const auto alt = calibrate(target, o, law);
  INFO(alt.message);
  CHECK(alt.status == calibration_status::not_converged);
  CHECK(alt.joint_steps == 0);
  CHECK(alt.passes == o.max_passes);

  o.max_joint_steps = calibration_options{}.max_joint_steps;  // the default
  const auto r = calibrate(target, o, law);
  INFO(r.message);
  REQUIRE(r.status == calibration_status::converged);
  CHECK(r.joint_steps >= 1);
  CHECK(r.joint_steps <= o.max_joint_steps);
  CHECK_THAT(r.message, Catch::Contains("joint step"));
  // The passes are the same evaluations as without joint steps; the joint ones come after them.
  std::size_t joint = 0;
  for (std::size_t i = 0; i < r.evaluations.size(); ++i) {
    const auto& e = r.evaluations[i];
    if (e.phase == calibration_phase::joint) {
      ++joint;
      CHECK(e.seed == o.seed);  // on the search seeds (common random numbers)
    } else if (e.phase != calibration_phase::verify) {
      REQUIRE(i < alt.evaluations.size());
      CHECK(e.mean == alt.evaluations[i].mean);
      CHECK(e.sd == alt.evaluations[i].sd);
    }
  }
  CHECK(joint == r.joint_steps);
  CHECK(std::abs(std::log(r.search_m / 3.2)) <= r.tolerance.m);
  CHECK(std::abs(r.search_sigma0 / 2.9e6 - 1) <= r.tolerance.sigma0);
  // Against the exact answer on the search seeds: with (kappa, eta) the fit of seed 1's Exp(1)
  // sample, ln(3.2 kappa) - 0.8 x - 0.6 y = ln m* and ln(5.8 Av_ref) + y - 1.5 x + ln(eta)/m = ln s*
  // (x = ln r, y = ln(Av/Av_ref), m = m*/kappa at the answer). The calibrated point misses m* and
  // sigma_0* by at most (tol_m, tol_s) in logs, so it is off by |J^-1| (tol_m, tol_s) with
  // J^-1 = [[1, 0.6], [1.5, -0.8]] / (-1.7); 10 % more for the eta term's slope (|ln eta| <= 0.24
  // at 4 sd, times 0.8/m = 0.25: <= 0.06 against J's 1.5).
  const auto fe = unit_fit(o.seed, o.tests);
  const double kappa = fe.m, ln_eta = std::log(fe.sigma0);
  const double b1 = std::log(3.2 / (3.2 * kappa)), b2 = std::log(2.9e6 / (5.8 * 500e3)) - ln_eta * kappa / 3.2;
  // -0.8 x - 0.6 y = b1, -1.5 x + y = b2
  const double x_true = (b1 * 1 - (-0.6) * b2) / -1.7, y_true = ((-0.8) * b2 - (-1.5) * b1) / -1.7;
  const double tm = r.tolerance.m, ts = 1.01 * r.tolerance.sigma0;
  CHECK(std::abs(std::log(r.ratio) - x_true) <= 1.1 * (tm + 0.6 * ts) / 1.7);
  CHECK(std::abs(std::log(r.mean / 500e3) - y_true) <= 1.1 * (1.5 * tm + 0.8 * ts) / 1.7);
  REQUIRE(r.verification);
}

TEST_CASE("calibrate: a non-monotone curve is said so, and a crossing is found", "[calibrate]") {
  // m(r) = 4 + 2 sin(3 ln r): crosses m* = 4.5 several times over [0.1, 3].
  auto wavy = [](double mean, double sd, std::uint64_t seed, std::size_t n) {
    return weibull_strengths(5.8 * mean, 4 + 2 * std::sin(3 * std::log(sd / mean)), seed, n);
  };
  calibration_options o;
  o.scan_points = 9;
  const auto r = calibrate(calibration_target<double>{4.5, 2.9e6}, o, wavy);
  CHECK_FALSE(r.monotone);
  CHECK(r.crossings.size() >= 2);
  REQUIRE(r.status == calibration_status::converged);
  CHECK(std::abs(std::log(double(r.search_m) / 4.5)) <= r.tolerance.m);
  // The first crossing (smallest r) is the one searched.
  CHECK(r.ratio >= r.crossings.front().first);
  CHECK(r.ratio <= r.crossings.front().second);
}

TEST_CASE("calibrate: tolerances derive from the sampling error", "[calibrate]") {
  calibration_options o;
  o.tests = 300;
  const auto t = tolerances_for(o, 3.2);
  CHECK(t.m == Approx(0.25 * 0.7797 / std::sqrt(300.0)).epsilon(1e-3));
  CHECK(t.sigma0 == Approx(0.25 * 1.0531 / (3.2 * std::sqrt(300.0))).epsilon(1e-3));
  CHECK(t.ratio == t.m);  // ln r resolved to the m tolerance
  o.m_tolerance = 0.02;
  CHECK(tolerances_for(o, 3.2).m == 0.02);
  o.ratio_tolerance = 1e-3;
  CHECK(tolerances_for(o, 3.2).ratio == 1e-3);
}

TEST_CASE("calibrate: bad targets and options are refused naming the value", "[calibrate]") {
  synthetic_law<double> law;
  calibration_options o;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(calibrate(calibration_target<double>{0.0, 2.9e6}, o, law), Catch::Contains("target m") && Catch::Contains("0"));
  CHECK_THROWS_WITH(calibrate(calibration_target<double>{-1.0, 2.9e6}, o, law), Catch::Contains("target m") && Catch::Contains("-1"));
  CHECK_THROWS_WITH(calibrate(calibration_target<double>{nan, 2.9e6}, o, law), Catch::Contains("target m") && Catch::Contains("nan"));
  CHECK_THROWS_WITH(calibrate(calibration_target<double>{3.2, -5.0}, o, law), Catch::Contains("target sigma_0") && Catch::Contains("-5"));
  CHECK_THROWS_AS(calibrate(calibration_target<double>{3.2, nan}, o, law), invalid_argument);
  o.ratio_max = 0.05;
  CHECK_THROWS_WITH(calibrate(calibration_target<double>{3.2, 2.9e6}, o, law), Catch::Contains("SD/Av range"));
  o = {};
  o.tests = 2;
  CHECK_THROWS_WITH(calibrate(calibration_target<double>{3.2, 2.9e6}, o, law), Catch::Contains("tests per evaluation"));
  o = {};
  o.confidence = 0.5;
  CHECK_THROWS_WITH(calibrate(calibration_target<double>{3.2, 2.9e6}, o, law), Catch::Contains("0.5"));
  CHECK(law.calls == 0);
}

TEST_CASE("calibrate: a model with no scatter is an error naming the evaluation", "[calibrate]") {
  auto flat = [](double mean, double, std::uint64_t, std::size_t n) { return std::vector<double>(n, mean); };
  CHECK_THROWS_AS(calibrate(calibration_target<double>{3.2, 2.9e6}, calibration_options{}, flat), numerical_error);
  auto negative = [](double, double, std::uint64_t, std::size_t n) { return std::vector<double>(n, -1.0); };
  CHECK_THROWS_WITH(calibrate(calibration_target<double>{3.2, 2.9e6}, calibration_options{}, negative),
                    Catch::Contains("-1"));
}

TEST_CASE("calibrate: sigma_0 that stops growing with Av is reported unreachable, not chased", "[calibrate]") {
  // sigma_0 = min(5.8 Av, 1.5 MPa) (x the sample's eta^(1/g)): the tests "cap" above Av ~ 260 kPa, as
  // DEM tests that reach the displacement cap before they break. Target 2.9 MPa: out of reach.
  auto capped = [](double mean, double sd, std::uint64_t seed, std::size_t n) {
    const double r = sd / mean, m = 3.2 * std::pow(r, -0.8), s = std::min(5.8 * mean, 1.5e6);
    forward_sample<double> out;
    out.strengths = weibull_strengths(s, m, seed, n);
    out.capped = 5.8 * mean > 1.5e6 ? n : 0;
    return out;
  };
  calibration_options o;
  const auto r = calibrate(calibration_target<double>{3.2, 2.9e6}, o, capped);
  CHECK(r.status == calibration_status::unreachable);
  CHECK_THAT(r.message, Catch::Contains("sigma_0") && Catch::Contains("unreachable") && Catch::Contains("displacement cap"));
  CHECK(std::isnan(r.mean));
  CHECK_FALSE(r.verification);
  CHECK(std::abs(double(r.scale_exponent)) < 0.1);
  // One rescaled evaluation showed it (slope 0 between Av_0 and Av_1, both capped); no chase.
  CHECK(r.scale_iterations == 1);
  CHECK(r.evaluations.back().capped == o.tests);
}

TEST_CASE("calibrate: a curve that jumps over the target is not converged, the closer side kept", "[calibrate]") {
  // m = 5 below r = 1, 2 from r = 1 on (x kappa): no r gives m* = 3.
  auto step = [](double mean, double sd, std::uint64_t seed, std::size_t n) {
    return weibull_strengths(5.8 * mean, sd / mean < 1 ? 5.0 : 2.0, seed, n);
  };
  calibration_options o;
  const auto r = calibrate(calibration_target<double>{3.0, 2.9e6}, o, step);
  CHECK(r.status == calibration_status::not_converged);
  CHECK_THAT(r.message, Catch::Contains("jumps over the target"));
  // The search stopped once the bracket of ln r was as narrow as the m tolerance, around r = 1.
  CHECK(std::abs(std::log(double(r.ratio))) <= 2 * r.tolerance.ratio);
  std::size_t searched = 0;
  for (const auto& e : r.evaluations) searched += e.phase == calibration_phase::search;
  CHECK(searched <= 12);
  REQUIRE(r.verification);  // the best point is still verified and reported
}

TEST_CASE("calibrate: a jump at the first Av does not end the search when m moves with Av", "[calibrate]") {
  // m = (5 below r = 1, 2.9 r^-0.8 from r = 1 on) x (Av / 200 kPa)^0.3, sigma_0 = 5.8 Av eta^(1/m).
  // At the first Av (200 kPa) m jumps from 5 to 2.9 over m* = 3.2: the search ends at the jump
  // (r = 1, m 2.9). The Av step then takes Av to about 500 kPa, where m at that r is
  // 2.9 x 2.5^0.3 = 3.82: m moved with Av, so the curve at the new Av is searched again; there
  // m* = 3.2 is met smoothly at r = (3.82 / 3.2)^(1/0.8) = 1.25. (What the DEM model did on the
  // paper's particle, docs/calibration.md: m rose with Av by far more than the jump.)
  auto law = [](double mean, double sd, std::uint64_t seed, std::size_t n) {
    const double r = sd / mean;
    return weibull_strengths(5.8 * mean, (r < 1 ? 5.0 : 2.9 * std::pow(r, -0.8)) * std::pow(mean / 200e3, 0.3), seed, n);
  };
  calibration_options o;
  o.initial_mean = 200e3;
  const auto r = calibrate(calibration_target<double>{3.2, 2.9e6}, o, law);
  INFO(r.message);
  REQUIRE(r.status == calibration_status::converged);
  CHECK(r.passes >= 2);
  // Converged means one evaluation on the search seeds meets both tolerances.
  CHECK(std::abs(std::log(double(r.search_m) / 3.2)) <= r.tolerance.m);
  CHECK(std::abs(double(r.search_sigma0) / 2.9e6 - 1) <= r.tolerance.sigma0);
  CHECK(r.ratio > 1.0);  // on the smooth branch, not at the jump
  // The second pass starts from the Av iteration's last point: no full scan again.
  std::size_t scans = 0;
  for (const auto& e : r.evaluations) scans += e.phase == calibration_phase::scan;
  CHECK(scans < 2 * o.scan_points);
}

TEST_CASE("calibrate: a target that m's drift with Av puts out of reach keeps the closest evaluation", "[calibrate]") {
  // m = (2 + 2/r) (Av / 200 kPa)^0.3 kappa, sigma_0 = 5.8 Av eta^(1/m) (kappa, eta: the fit of the
  // seed's Exp(1) sample, within 4 sd of 1). At Av = 200 kPa m* = 3.2 is met at r = 2/1.2 = 1.67;
  // the Av step takes Av to about 500 kPa, where m >= (2 + 2/3) 2.5^0.3 kappa = 3.51 kappa over
  // r in [0.1, 3]: above 3.2 for kappa > 0.91 (4 sd of kappa at 300 tests: 0.18, so kappa > 0.82
  // only; seed 1's kappa is 0.999). Not "unreachable" (pass 1 reached m*), not converged; the
  // result is the evaluation closest to both targets, which here is pass 2's point at r = 3
  // (m 3.51 kappa, sigma_0 on target), not pass 1's final one (m 3.2 x 2.5^0.3 = 4.2).
  auto law = [](double mean, double sd, std::uint64_t seed, std::size_t n) {
    const double r = sd / mean;
    return weibull_strengths(5.8 * mean, (2 + 2 / r) * std::pow(mean / 200e3, 0.3), seed, n);
  };
  calibration_options o;
  o.initial_mean = 200e3;
  const auto r = calibrate(calibration_target<double>{3.2, 2.9e6}, o, law);
  INFO(r.message);
  CHECK(r.status == calibration_status::not_converged);
  CHECK_THAT(r.message, Catch::Contains("the evaluation closest to both targets is kept"));
  CHECK(r.passes == 2);
  // No joint step either: at sigma_0* (Av ~ 500 kPa) m* needs r beyond the range's end.
  CHECK_THAT(r.message, Catch::Contains("outside the range"));
  CHECK(r.joint_steps == 0);
  auto miss = [&](const calibration_evaluation<double>& e) {
    return std::max(std::abs(std::log(e.fit.m / 3.2)) / r.tolerance.m, std::abs(e.fit.sigma0 / 2.9e6 - 1) / r.tolerance.sigma0);
  };
  const calibration_evaluation<double>* best = nullptr;
  const calibration_evaluation<double>* pass1_final = nullptr;
  for (const auto& e : r.evaluations) {
    if (e.phase == calibration_phase::verify) continue;
    if (!best || miss(e) < miss(*best)) best = &e;
    if (e.pass == 1 && e.phase == calibration_phase::scale) pass1_final = &e;
  }
  REQUIRE(best);
  REQUIRE(pass1_final);
  CHECK(r.mean == best->mean);
  CHECK(r.sd == best->sd);
  CHECK(r.search_m == best->fit.m);
  CHECK(best->pass == 2);
  CHECK(std::abs(std::log(r.search_m / 3.2)) < std::abs(std::log(pass1_final->fit.m / 3.2)));
  CHECK(std::abs(r.search_sigma0 / 2.9e6 - 1) <= r.tolerance.sigma0);
  CHECK(std::abs(double(r.ratio) - 3.0) <= 1e-9);  // the range's end nearest the target
  REQUIRE(r.verification);
  CHECK(r.verification->seed != o.seed);  // fresh seeds
}

TEST_CASE("calibrate: a later pass keeps to the evaluation budget", "[calibrate]") {
  // As above with m ~ Av^0.5 and budgets of 5 to 12 scan and search evaluations: pass 1 takes the
  // 4 scan points and its search, a later pass its steps and scan; together never more than the
  // budget. Some of these budgets leave room for a second pass (checked: the case is exercised).
  auto law = [](double mean, double sd, std::uint64_t seed, std::size_t n) {
    const double r = sd / mean;
    return weibull_strengths(5.8 * mean, (2 + 2 / r) * std::pow(mean / 200e3, 0.5), seed, n);
  };
  std::size_t second_passes = 0;
  for (std::size_t budget = 5; budget <= 12; ++budget) {
    calibration_options o;
    o.initial_mean = 200e3;
    o.max_evaluations = budget;
    const auto r = calibrate(calibration_target<double>{3.2, 2.9e6}, o, law);
    INFO("budget " << budget << ": " << r.message);
    std::size_t counted = 0;
    for (const auto& e : r.evaluations)
      counted += e.phase == calibration_phase::scan || e.phase == calibration_phase::search;
    CHECK(counted <= budget);
    CHECK(r.status == calibration_status::not_converged);
    CHECK(r.verification);
    second_passes += r.passes >= 2;
  }
  CHECK(second_passes > 0);
}
