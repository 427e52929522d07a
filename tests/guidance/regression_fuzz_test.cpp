// Regression tests from the fuzz harnesses (tests/fuzz): each case is an input class a harness
// found, reduced by hand to one call, with the fix's expected result.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/guidance/l1_guidance.hpp"
#include "leeway/guidance/vector_field.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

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
