// expect-error: WeibullEstimator
// A bootstrap estimator must map a sample to a weibull_fit: a callable returning a number is refused
// with the concept's name in the diagnostic.
#include <crush/stats/bootstrap.hpp>

#include <span>
#include <vector>

struct not_an_estimator {
  double operator()(std::span<const double> x) const { return x[0]; }
};

int main() {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  return static_cast<int>(crush::stats::bootstrap_bounds<double>(x, 0.9, 100, 1, not_an_estimator{}).m_low);
}
