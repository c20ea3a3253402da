// Failure criteria on hand-made demands.
#include <crush/contact/failure.hpp>

#include <catch2/catch.hpp>

#include <limits>

using namespace crush;
using d = bond_demand<double>;

TEST_CASE("tension_or_shear: tension first, then shear, strict inequalities", "[engine][failure]") {
  const tension_or_shear c;
  CHECK(c(d{1.0, 1.0, 0.5, 1.0}) == failure_mode::intact);   // at capacity: holds (YADE: -Fn > a_n)
  CHECK(c(d{1.1, 1.0, 0.5, 1.0}) == failure_mode::tension);
  CHECK(c(d{-5.0, 1.0, 1.5, 1.0}) == failure_mode::shear);   // compression, shear over capacity
  CHECK(c(d{2.0, 1.0, 3.0, 1.0}) == failure_mode::tension);  // both: tension is checked first
  CHECK(c(d{1e-300, 0.0, 0.0, 1.0}) == failure_mode::tension);  // a flaw breaks at the least tension
  CHECK(c(d{0.0, 0.0, 0.0, 0.0}) == failure_mode::intact);      // ... but not without tension
}

TEST_CASE("tension_and_shear: both capacities must be exceeded", "[engine][failure]") {
  const tension_and_shear c;
  CHECK(c(d{2.0, 1.0, 0.5, 1.0}) == failure_mode::intact);
  CHECK(c(d{0.5, 1.0, 2.0, 1.0}) == failure_mode::intact);
  CHECK(c(d{2.0, 1.0, 1.5, 1.0}) == failure_mode::tension);  // ratio 2 > 1.5
  CHECK(c(d{1.5, 1.0, 3.0, 1.0}) == failure_mode::shear);    // ratio 3 > 1.5
  CHECK(c(d{1.0, 0.0, 1.0, 0.0}) == failure_mode::tension);  // two flaws: a tie goes to tension
}

TEST_CASE("linear interaction sum: t/tc + s/sc >= 1", "[engine][failure]") {
  const linear_interaction_sum c;
  CHECK(c(d{0.6, 1.0, 0.3, 1.0}) == failure_mode::intact);   // 0.9
  CHECK(c(d{0.6, 1.0, 0.5, 1.0}) == failure_mode::tension);  // 1.1, tension term larger
  CHECK(c(d{0.2, 1.0, 0.9, 1.0}) == failure_mode::shear);
  CHECK(c(d{-3.0, 1.0, 0.9, 1.0}) == failure_mode::intact);  // compression adds nothing
  CHECK(c(d{-3.0, 1.0, 1.0, 1.0}) == failure_mode::shear);   // 0 + 1 >= 1
  CHECK(c(d{1e-12, 0.0, 0.0, 1.0}) == failure_mode::tension);  // a flaw in tension
  CHECK(c(d{0.0, 0.0, 0.5, 1.0}) == failure_mode::intact);      // flaw without tension: 0 + 0.5
  // Below both capacities, linear_sum may break a bond: the shortcut of bond laws must be off.
  CHECK_FALSE(detail::holds_below_capacity(c));
  CHECK(detail::holds_below_capacity(tension_or_shear{}));
  CHECK(detail::holds_below_capacity(tension_and_shear{}));
}

TEST_CASE("selectable_criterion dispatches to the named rule", "[engine][failure]") {
  const d demand{0.6, 1.0, 0.5, 1.0};
  CHECK(selectable_criterion{failure_rule::tension_or_shear}(demand) == failure_mode::intact);
  CHECK(selectable_criterion{failure_rule::tension_and_shear}(demand) == failure_mode::intact);
  CHECK(selectable_criterion{failure_rule::linear_interaction_sum}(demand) == failure_mode::tension);
  CHECK_FALSE(detail::holds_below_capacity(selectable_criterion{failure_rule::linear_interaction_sum}));
  CHECK(detail::holds_below_capacity(selectable_criterion{failure_rule::tension_or_shear}));
  CHECK(std::string(to_string(failure_rule::linear_interaction_sum)) == "linear-sum");
}
