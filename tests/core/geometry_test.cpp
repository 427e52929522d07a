#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/geometry.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("cross-track is positive right of track", "[geometry]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  LineProjection<S> pr;
  // Leg from (0,0) toward north; a point 30 m east is 30 m right of track.
  REQUIRE_NO_ALLOCATION({ REQUIRE(project_on_line(V(S(40), S(30)), V(S(0), S(0)), V(S(100), S(0)), pr) == Status::ok); });
  CHECK(pr.cross_track == Approx(30.0));
  CHECK(pr.along_track == Approx(40.0));
  CHECK(pr.length == Approx(100.0));
  CHECK(pr.closest(0) == Approx(40.0));
  CHECK(pr.closest(1) == Approx(0.0).margin(1e-6));
  // The same point seen from the reversed leg is left of track.
  REQUIRE(project_on_line(V(S(40), S(30)), V(S(100), S(0)), V(S(0), S(0)), pr) == Status::ok);
  CHECK(pr.cross_track == Approx(-30.0));
  CHECK(pr.along_track == Approx(60.0));
  // Leg toward east: a point to the south is right of track.
  REQUIRE(project_on_line(V(S(-5), S(7)), V(S(0), S(0)), V(S(0), S(50)), pr) == Status::ok);
  CHECK(pr.cross_track == Approx(5.0));
  CHECK(pr.tangent(1) == Approx(1.0));
  // Behind the start, the along-track distance is negative.
  REQUIRE(project_on_line(V(S(-10), S(0)), V(S(0), S(0)), V(S(10), S(0)), pr) == Status::ok);
  CHECK(pr.along_track == Approx(-10.0));
}

TEMPLATE_TEST_CASE("a diagonal leg: 3-4-5 triangle", "[geometry]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  LineProjection<S> pr;
  // Leg toward north-east along (3, 4)/5; point (0, 5) is at along 4, cross +3 (right of track).
  REQUIRE(project_on_line(V(S(0), S(5)), V(S(0), S(0)), V(S(6), S(8)), pr) == Status::ok);
  CHECK(pr.along_track == Approx(4.0));
  CHECK(pr.cross_track == Approx(3.0));
}

TEMPLATE_TEST_CASE("degenerate legs and bad input are rejected", "[geometry]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  LineProjection<S> pr;
  pr.cross_track = S(7);
  CHECK(project_on_line(V(S(1), S(1)), V(S(5), S(5)), V(S(5), S(5)), pr) == Status::degenerate_geometry);
  CHECK(project_on_line(V(std::numeric_limits<S>::quiet_NaN(), S(1)), V(S(0), S(0)), V(S(5), S(5)), pr) ==
        Status::rejected_non_finite);
  CHECK(pr.cross_track == S(7));
}
