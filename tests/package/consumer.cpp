// A consumer of crush: includes the umbrella header and runs a small computation end to end.
#include <crush/crush.hpp>

#include <cstdio>
#include <cstring>

int main() {
  if (std::strcmp(crush::version_string, CRUSH_VERSION_STRING) != 0) return 1;
  auto engine = crush::make_stream(42, 7);
  double sum = 0;
  for (int i = 0; i < 1000; ++i) sum += crush::uniform01<double>(engine);
  const double mean = sum / 1000;  // U(0,1): mean 0.5, sd of the mean 0.0091; 5 sd = 0.046
  if (mean < 0.5 - 0.046 || mean > 0.5 + 0.046) return 2;
  std::printf("crush %s consumer ok (mean of 1000 uniforms %.4f)\n", crush::version_string, mean);
  return 0;
}
