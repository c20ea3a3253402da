// expect-error: StrengthDistribution
// A type with sample() but no free cdf/mean is not a bond-strength distribution: sampling bond
// strengths with it must not compile, and the diagnostic must name the concept.
#include <crush/strength/sampling.hpp>

struct fixed_strength {
  using value_type = double;
  double sample(crush::random_engine&) const { return 1e6; }
};

int main() {
  crush::agglomerate<double> a;
  crush::random_engine g(1);
  auto s = crush::sample_bond_strengths(a, fixed_strength{}, fixed_strength{}, g);
  return static_cast<int>(s.size());
}
