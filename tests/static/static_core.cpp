// Static checks of the core: the scalar concept and uniform01 instantiated for each scalar.
#include <crush/core/random.hpp>
#include <crush/core/vec3.hpp>

static_assert(crush::real_scalar<float> && crush::real_scalar<double> &&
              crush::real_scalar<long double>);
static_assert(!crush::real_scalar<int>);
static_assert(crush::stream_seed(1, 2) == crush::stream_seed(1, 2));  // constexpr and pure

template float crush::uniform01<float, crush::random_engine>(crush::random_engine&);
template double crush::uniform01<double, crush::random_engine>(crush::random_engine&);
template long double crush::uniform01<long double, crush::random_engine>(crush::random_engine&);

int main() { return 0; }
