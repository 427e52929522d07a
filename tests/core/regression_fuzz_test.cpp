// Regression tests from the fuzz harnesses (tests/fuzz): each case is an input a harness found,
// reduced by hand to the call that went wrong, with the fix's expected result.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/geometry.hpp"
#include "leeway/core/velocity_triangle.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("fuzz_velocity_triangle: a ground speed that overflows is rejected, not returned as inf",
                   "[triangle][fuzz]", float, double) {
  using S = TestType;
  // Found by fuzz_velocity_triangle (float): course = airspeed = wind north = the largest
  // finite value. The crosswind ratio is finite and small, but V_a cos(crab) + w_along adds two
  // numbers near the largest finite value: +inf, which passed the "ground speed > 0" test.
  const S big = std::numeric_limits<S>::max();
  CourseSolution<S> sol;
  sol.ground_speed = S(-7);
  // cos(big) differs between float and double, so pick the wind along the course itself: the
  // along-course wind is then exactly big and the crosswind zero.
  const S course = S(0);
  REQUIRE_NO_ALLOCATION({ CHECK(heading_for_course(course, big, Vector2<S>(big, S(0)), sol) == Status::rejected_out_of_range); });
  CHECK(sol.ground_speed == S(-7));  // not written on rejection
  // Just below the limit the same call is fine: half the largest value twice is finite.
  REQUIRE_NO_ALLOCATION({ CHECK(heading_for_course(course, big / S(4), Vector2<S>(big / S(4), S(0)), sol) == Status::ok); });
  CHECK(sol.ground_speed == big / S(2));
  CHECK(sol.heading == S(0));
}

TEMPLATE_TEST_CASE("fuzz_npfg: a leg whose length overflows is rejected, not given a non-unit tangent",
                   "[geometry][fuzz]", float, double) {
  using S = TestType;
  // Found by fuzz_npfg (tests/fuzz/findings/fuzz_npfg-bearing-not-unit): waypoints near -max
  // and +max, so b - a overflows and the "unit" tangent was inf / inf.
  const S big = std::numeric_limits<S>::max();
  LineProjection<S> pr;
  pr.cross_track = S(3);
  CHECK(project_on_line(Vector2<S>(S(0), S(0)), Vector2<S>(-big, S(0)), Vector2<S>(big, S(0)), pr) ==
        Status::rejected_out_of_range);
  CHECK(pr.cross_track == S(3));
  // A long but representable leg (1e15 m each way: its squared length fits in float) is fine.
  REQUIRE(project_on_line(Vector2<S>(S(0), S(1)), Vector2<S>(S(-1e15f), S(0)), Vector2<S>(S(1e15f), S(0)), pr) ==
          Status::ok);
  CHECK(pr.tangent.norm() == Approx(S(1)));
}
