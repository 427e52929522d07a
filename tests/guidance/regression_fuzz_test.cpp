// Regression tests from the fuzz harnesses (tests/fuzz): each case is an input class a harness
// found, reduced by hand to one call, with the fix's expected result.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/guidance/l1_guidance.hpp"
#include "leeway/guidance/npfg.hpp"
#include "leeway/guidance/vector_field.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("fuzz_l1_guidance: the L1 direction is a unit vector at positions near the float limit",
                   "[l1][fuzz]", float, double) {
  using S = TestType;
  // Found by fuzz_l1_guidance: past B with turn_back at (-max, -max), the direction to B came out
  // (0, 0): Eigen's stableNormalized overflows computing the norm of (-max, -max). Scaled by
  // the larger component first it is (1, 1) / sqrt 2.
  const S big = std::numeric_limits<S>::max();
  L1Guidance<S> g;
  typename L1Guidance<S>::Params p;
  p.past_end = L1PastEnd::turn_back;
  REQUIRE(g.set_params(p) == Status::ok);
  LinePath<S> line;
  line.a = Vector2<S>(S(0), S(0));
  line.b = Vector2<S>(S(1000), S(0));
  L1Output<S> out;
  REQUIRE_NO_ALLOCATION(
      { REQUIRE(g.update_line(Vector2<S>(-big, -big), Vector2<S>(S(1e-3f), S(1e-3f)), line, S(0.1), out) == Status::ok); });
  CHECK(double(out.nav_direction(0)) == Approx(std::sqrt(0.5)).epsilon(1e-6));
  CHECK(double(out.nav_direction(1)) == Approx(std::sqrt(0.5)).epsilon(1e-6));
}

TEMPLATE_TEST_CASE("fuzz_l1_guidance: a ground speed that overflows is rejected, not turned into a NaN command",
                   "[l1][fuzz]", float, double) {
  using S = TestType;
  // Found by fuzz_l1_guidance: finite velocity components near the largest value. |v|^2
  // overflows, so V_g = L1 = inf and a = k V_g^2 / L1 sin(eta) = inf / inf: NaN, with Status::ok.
  const S big = std::numeric_limits<S>::max();
  L1Guidance<S> g;
  LinePath<S> line;
  line.a = Vector2<S>(S(0), S(0));
  line.b = Vector2<S>(S(1), S(0));
  L1Output<S> out;
  out.lateral_accel = S(123);
  REQUIRE_NO_ALLOCATION({
    CHECK(g.update_line(Vector2<S>(S(0), S(1)), Vector2<S>(big, S(0)), line, S(0.1), out) ==
          Status::rejected_out_of_range);
  });
  CHECK(out.lateral_accel == S(123));
  CHECK(g.integrator() == S(0));
  OrbitPath<S> orbit;
  REQUIRE_NO_ALLOCATION({
    CHECK(g.update_orbit(Vector2<S>(S(200), S(0)), Vector2<S>(big, S(0)), orbit, S(0.1), out) ==
          Status::rejected_out_of_range);
  });
  CHECK(out.lateral_accel == S(123));
  // An ordinary step is unaffected: 20 m/s along the line, 1 m left of it.
  REQUIRE(g.update_line(Vector2<S>(S(0), S(-1)), Vector2<S>(S(20), S(0)), line, S(0.1), out) == Status::ok);
  CHECK(std::isfinite(out.lateral_accel));
  CHECK(out.lateral_accel > S(0));  // left of track: turn right
}

TEMPLATE_TEST_CASE("fuzz_vector_field: a course rate that overflows is rejected, not returned as inf",
                   "[vector_field][fuzz]", float, double) {
  using S = TestType;
  // Found by fuzz_vector_field: on a line at 45 deg, a velocity of (-max, max) has a cross-track
  // rate t x v = sqrt(2) max = inf, so the course-rate feed-forward was -inf with Status::ok.
  const S big = std::numeric_limits<S>::max();
  VectorFieldGuidance<S> g;
  LinePath<S> line;
  line.a = Vector2<S>(S(0), S(0));
  line.b = Vector2<S>(S(1), S(1));
  VectorFieldOutput<S> out;
  out.course_command = S(123);
  REQUIRE_NO_ALLOCATION({
    CHECK(g.update_line(Vector2<S>(S(0), S(0)), Vector2<S>(-big, big), line, S(20), Vector2<S>::Zero(), out) ==
          Status::rejected_out_of_range);
  });
  CHECK(out.course_command == S(123));
  // On the line, flying along it in still air: course = track angle 45 deg, no rate.
  REQUIRE(g.update_line(Vector2<S>(S(0), S(0)), Vector2<S>(S(10), S(10)), line, S(20), Vector2<S>::Zero(), out) ==
          Status::ok);
  CHECK(out.course_command == Approx(std::atan2(1.0, 1.0)).epsilon(1e-6));
  CHECK(out.course_rate == S(0));
}

TEST_CASE("fuzz_npfg: an infeasible wind near sqrt(float max) still gives a unit heading direction", "[npfg][fuzz]") {
  using S = float;
  // Found by fuzz_npfg: wind (1e-45, sqrt(max)) across a course north. The course is infeasible
  // and the heading stage normalizes (sqrt(w^2 - Va^2) b - w), whose squared norm overflows:
  // normalized() returned (0, 0), a heading of atan2(0, 0) = 0 with Status::ok.
  Npfg<S> g;
  NpfgHeading<S> h;
  const Vector2<S> wind(std::numeric_limits<S>::denorm_min(), std::sqrt(std::numeric_limits<S>::max()));
  REQUIRE_NO_ALLOCATION({ REQUIRE(g.course_to_heading(S(0), wind, h) == Status::ok); });
  CHECK_FALSE(h.feasible);
  CHECK(h.air_direction.norm() == Approx(1.0).epsilon(1e-5));
  // sqrt(w^2 - Va^2) ~ |w|: the air vector is (|w|, -|w|)/sqrt 2 up to 1e-18 relative.
  CHECK(h.air_direction(0) == Approx(std::sqrt(0.5)).epsilon(1e-5));
  CHECK(h.air_direction(1) == Approx(-std::sqrt(0.5)).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("fuzz_npfg: a heading-loop gain that overflows is rejected", "[npfg][fuzz]", float, double) {
  using S = TestType;
  // Found by fuzz_npfg: a period of the smallest subnormal makes the gain 4 pi damping / period
  // infinite, and the acceleration inf (or NaN at zero error) with Status::ok.
  Npfg<S> g;
  S accel = S(123);
  REQUIRE_NO_ALLOCATION({
    CHECK(g.heading_to_lateral_accel(S(1), S(0), S(20), std::numeric_limits<S>::denorm_min(), accel) ==
          Status::rejected_out_of_range);
  });
  CHECK(accel == S(123));
  // The ordinary case: (4 pi 0.7 / 10) x 20 x sin(1) m/s^2.
  REQUIRE(g.heading_to_lateral_accel(S(1), S(0), S(20), S(10), accel) == Status::ok);
  CHECK(accel == Approx(4.0 * 3.14159265358979 * 0.7 / 10.0 * 20.0 * std::sin(1.0)).epsilon(1e-5));
}
