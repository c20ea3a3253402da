// Static checks of the event-driven solver: the sparse LDL^T and the solver instantiate (every
// member) for float, double and long double, with the shipped criteria where they matter.
#include <crush/contact/failure.hpp>
#include <crush/fixture/observers.hpp>
#include <crush/solve/event_driven.hpp>
#include <crush/solve/event_driven_load_factor.hpp>
#include <crush/solve/sparse_ldlt.hpp>

#include <type_traits>

namespace c = crush;

template class c::sparse_ldlt<float>;
template class c::sparse_ldlt<double>;
template class c::sparse_ldlt<long double>;

template class c::event_driven_test<float>;
template class c::event_driven_test<double>;
template class c::event_driven_test<long double>;
template class c::event_driven_test<double, c::selectable_criterion>;
template class c::event_driven_test<double, c::linear_interaction_sum>;
template class c::event_driven_test<long double, c::tension_and_shear>;

// run() is a member template: instantiate it with the recorders for each scalar.
template <class T>
constexpr bool runs() {
  using E = c::event_driven_test<T>;
  using R = decltype(std::declval<const E&>().run(std::declval<const c::bond_strengths<T>&>(),
                                                   std::declval<c::force_curve<T>&>()));
  static_assert(std::is_same_v<R, c::test_result<T>>);
  return true;
}
static_assert(runs<float>() && runs<double>() && runs<long double>());

template c::test_result<float> c::event_driven_test<float>::run(const c::bond_strengths<float>&, c::force_curve<float>&) const;
template c::event_result<double> c::event_driven_test<double>::run_detailed(const c::bond_strengths<double>&,
                                                                            c::break_log<double>&) const;
template c::test_result<long double> c::event_driven_test<long double>::run(const c::bond_strengths<long double>&,
                                                                            c::null_observer&&) const;

static_assert(c::FailureCriterion<c::tension_or_shear, long double>);

int main() { return 0; }
