// The 2-D velocity triangle: known answers, the inverse against the forward form, and the
// infeasible cases.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/core/rotation.hpp"
#include "leeway/core/velocity_triangle.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("crosswind known answer: 10 m/s across a 20 m/s airspeed", "[triangle]", float, double) {
  using S = TestType;
  // Course north, wind blowing toward east at 10 m/s: head asin(10/20) = 30 deg west of north.
  CourseSolution<S> sol;
  REQUIRE_NO_ALLOCATION({ REQUIRE(heading_for_course(S(0), S(20), Vector2<S>(S(0), S(10)), sol) == Status::ok); });
  CHECK(rad_to_deg(sol.heading) == Approx(-30.0).epsilon(1e-6));
  CHECK(rad_to_deg(sol.crab) == Approx(-30.0).epsilon(1e-6));
  CHECK(sol.ground_speed == Approx(17.320508).epsilon(1e-6));  // 20 cos 30 deg
  // The forward triangle with that heading gives a ground velocity due north at that speed.
  const Vector2<S> vg = ground_velocity(sol.heading, S(20), Vector2<S>(S(0), S(10)));
  CHECK(vg(0) == Approx(sol.ground_speed).epsilon(1e-6));
  CHECK(vg(1) == Approx(0.0).margin(1e-5));
}

TEMPLATE_TEST_CASE("head and tail winds change only the ground speed", "[triangle]", float, double) {
  using S = TestType;
  CourseSolution<S> sol;
  // Course east, wind blowing toward west at 5 m/s: head wind.
  REQUIRE(heading_for_course(half_pi<S>, S(16), Vector2<S>(S(0), S(-5)), sol) == Status::ok);
  CHECK(sol.heading == Approx(half_pi<S>));
  CHECK(sol.ground_speed == Approx(11.0));
  REQUIRE(heading_for_course(half_pi<S>, S(16), Vector2<S>(S(0), S(5)), sol) == Status::ok);
  CHECK(sol.ground_speed == Approx(21.0));
}

TEMPLATE_TEST_CASE("the wind from the triangle inverts the forward triangle", "[triangle]", float, double) {
  using S = TestType;
  const Vector2<S> wind(S(-5), S(0));  // blowing south
  // Flying north at 20 m/s airspeed with 15 m/s ground speed north: 5 m/s blowing south.
  const Vector2<S> w = wind_from_triangle(Vector2<S>(S(15), S(0)), S(0), S(20));
  CHECK(w(0) == Approx(-5.0));
  CHECK(w(1) == Approx(0.0).margin(1e-6));
  const Vector2<S> g = ground_velocity(S(0.7), S(18), wind);
  CHECK((wind_from_triangle(g, S(0.7), S(18)) - wind).norm() < S(1e-5f));
}

TEMPLATE_TEST_CASE("inverse and forward triangle round-trip at random", "[triangle]", float, double) {
  using S = TestType;
  Pcg32 gen(77u);
  int solved = 0;
  for (int i = 0; i < 5000; ++i) {
    const S course = uniform(gen, -pi<S>, pi<S>);
    const S va = uniform(gen, S(10), S(30));
    const Vector2<S> wind(uniform(gen, S(-25), S(25)), uniform(gen, S(-25), S(25)));
    CourseSolution<S> sol;
    const Status st = heading_for_course(course, va, wind, sol);
    // Feasible exactly when the crosswind is below airspeed and the along-track speed positive.
    const S wc = -wind(0) * std::sin(course) + wind(1) * std::cos(course);
    const S wa = wind(0) * std::cos(course) + wind(1) * std::sin(course);
    const bool feasible = std::abs(wc) <= va && std::sqrt(va * va - wc * wc) + wa > S(0);
    if (std::abs(std::abs(wc) - va) < S(1e-3f)) continue;  // too close to the boundary to judge
    REQUIRE((st == Status::ok) == feasible);
    if (st != Status::ok) {
      REQUIRE(st == Status::infeasible);
      continue;
    }
    ++solved;
    const Vector2<S> vg = ground_velocity(sol.heading, va, wind);
    const double t = std::is_same_v<S, float> ? 2e-4 : 1e-10;
    REQUIRE(std::abs(static_cast<double>(angle_diff(course_of(vg), course))) < t * 10);
    REQUIRE(std::abs(static_cast<double>(vg.norm() - sol.ground_speed)) < t * 100);
    REQUIRE(std::abs(static_cast<double>(angle_diff(sol.heading, course) - sol.crab)) < t);
  }
  CHECK(solved > 2000);
}

TEMPLATE_TEST_CASE("inverse triangle rejects what cannot be flown", "[triangle]", float, double) {
  using S = TestType;
  CourseSolution<S> sol;
  sol.heading = S(0.123);
  const CourseSolution<S> before = sol;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  // Crosswind above airspeed.
  CHECK(heading_for_course(S(0), S(15), Vector2<S>(S(0), S(18.4)), sol) == Status::infeasible);
  // Head wind at or above airspeed: no forward ground speed.
  CHECK(heading_for_course(S(0), S(15), Vector2<S>(S(-15), S(0)), sol) == Status::infeasible);
  CHECK(heading_for_course(S(0), S(15), Vector2<S>(S(-20), S(0)), sol) == Status::infeasible);
  // Bad airspeed and non-finite input.
  CHECK(heading_for_course(S(0), S(0), Vector2<S>(S(1), S(0)), sol) == Status::rejected_out_of_range);
  CHECK(heading_for_course(S(0), S(-3), Vector2<S>(S(1), S(0)), sol) == Status::rejected_out_of_range);
  CHECK(heading_for_course(nan, S(15), Vector2<S>(S(1), S(0)), sol) == Status::rejected_non_finite);
  CHECK(heading_for_course(S(0), S(15), Vector2<S>(nan, S(0)), sol) == Status::rejected_non_finite);
  CHECK(heading_for_course(S(0), std::numeric_limits<S>::infinity(), Vector2<S>(S(1), S(0)), sol) ==
        Status::rejected_non_finite);
  CHECK(sol.heading == before.heading);
  CHECK(sol.ground_speed == before.ground_speed);
  // A tail wind above airspeed is flyable.
  REQUIRE(heading_for_course(S(0), S(15), Vector2<S>(S(20), S(0)), sol) == Status::ok);
  CHECK(sol.ground_speed == Approx(35.0));
}
