// expect-error: must satisfy crush::BondLaw
// A bond law without step(): the scene must refuse it and name the concept.
#include <crush/solve/scene.hpp>

struct not_a_law {
  using value_type = double;
  struct params_type {};
  struct bond_type {};
  struct state_type {};
};

int main() {
  using S = crush::scene<double, crush::yade_features, not_a_law, crush::tension_or_shear>;
  return sizeof(S) > 0 ? 0 : 1;
}
