// expect-error: needs an engine of full 64-bit output
#include <crush/core/random.hpp>

#include <random>

int main() {
  std::mt19937 narrow(1);  // 32-bit output: uniform01 must refuse it at compile time
  return static_cast<int>(crush::uniform01<double>(narrow));
}
