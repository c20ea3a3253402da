// expect-error: RealSample|floating_point
// Strengths are real numbers: a sample of integers does not instantiate the estimators.
#include <crush/stats/mle.hpp>

#include <vector>

int main() {
  const std::vector<int> x = {1, 2, 3};
  return static_cast<int>(crush::stats::fit_weibull_mle(x).m);
}
