// Static checks of the engine: the shipped laws satisfy their concepts, and the main templates
// instantiate (every member) for float, double and long double.
#include <crush/contact/concepts.hpp>
#include <crush/contact/failure.hpp>
#include <crush/contact/hertz_mindlin.hpp>
#include <crush/contact/linear_friction.hpp>
#include <crush/contact/parallel_bond.hpp>
#include <crush/contact/yade_cohesive.hpp>
#include <crush/fixture/configured_test.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/solve/integrators.hpp>
#include <crush/solve/scene.hpp>

namespace c = crush;

template <class T>
constexpr bool laws_ok() {
  static_assert(c::BondLaw<c::yade_cohesive<T>>);
  static_assert(c::BondLaw<c::yade_cohesive<T, true>>);
  static_assert(c::BondLaw<c::parallel_bond<T>>);
  static_assert(c::ContactLaw<c::linear_friction<T>>);
  static_assert(c::ContactLaw<c::hertz_mindlin<T>>);
  static_assert(!c::BondLaw<c::linear_friction<T>>);
  static_assert(c::FailureCriterion<c::tension_or_shear, T>);
  static_assert(c::FailureCriterion<c::tension_and_shear, T>);
  static_assert(c::FailureCriterion<c::linear_interaction_sum, T>);
  static_assert(c::FailureCriterion<c::selectable_criterion, T>);
  static_assert(c::FailureCriterion<c::unbreakable, T>);
  return true;
}
static_assert(laws_ok<float>() && laws_ok<double>() && laws_ok<long double>());

#define CRUSH_INSTANTIATE_ENGINE(T)                                                                        \
  template class c::scene<T, c::yade_features, c::yade_cohesive<T>, c::tension_or_shear>;                 \
  template class c::scene<T, c::minimal_features, c::yade_cohesive<T>, c::tension_or_shear>;              \
  template class c::scene<T, c::scene_features{true, true, true, true}, c::yade_cohesive<T, true>,        \
                          c::selectable_criterion, c::hertz_mindlin<T>>;                                   \
  template class c::scene<T, c::scene_features{true, false, false, false}, c::parallel_bond<T>,           \
                          c::linear_interaction_sum>;                                                      \
  template class c::diametral_test<c::scene<T, c::yade_features, c::yade_cohesive<T>, c::tension_or_shear>>; \
  template class c::configured_test<T>;

CRUSH_INSTANTIATE_ENGINE(float)
CRUSH_INSTANTIATE_ENGINE(double)
CRUSH_INSTANTIATE_ENGINE(long double)

int main() { return 0; }
