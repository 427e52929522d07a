#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/guidance/path.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("line path: cross-track sign, along-track, tangent", "[guidance][path]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  LinePath<S> line;
  line.a = V(S(100), S(100));
  line.b = V(S(100), S(300));  // toward east
  PathPoint<S> pp;
  REQUIRE_NO_ALLOCATION({ REQUIRE(line.evaluate(V(S(80), S(150)), pp) == Status::ok); });
  // Flying east, south is right: 20 m south of the line is +20.
  CHECK(pp.cross_track == Approx(20.0));
  CHECK(pp.along_track == Approx(50.0));
  CHECK(pp.curvature == S(0));
  CHECK(pp.tangent(0) == Approx(0.0).margin(1e-7));
  CHECK(pp.tangent(1) == Approx(1.0));
  CHECK(pp.closest(0) == Approx(100.0));
  CHECK(pp.closest(1) == Approx(150.0));
  REQUIRE(line.evaluate(V(S(130), S(90)), pp) == Status::ok);  // 30 m north (left), 10 m behind a
  CHECK(pp.cross_track == Approx(-30.0));
  CHECK(pp.along_track == Approx(-10.0));
  line.b = line.a;
  pp.cross_track = S(9);
  CHECK(line.evaluate(V(S(0), S(0)), pp) == Status::degenerate_geometry);
  CHECK(pp.cross_track == S(9));
}

TEMPLATE_TEST_CASE("orbit path: radial error, tangent and curvature in both directions", "[guidance][path]", float,
                   double) {
  using S = TestType;
  using V = Vector2<S>;
  OrbitPath<S> orbit;
  orbit.center = V(S(10), S(-20));
  orbit.radius = S(100);
  orbit.direction = 1;  // clockwise
  PathPoint<S> pp;
  // 130 m north of the centre: 30 m outside. Clockwise there means flying east with the centre
  // on the right, so outside is left of track: cross-track -30.
  REQUIRE_NO_ALLOCATION({ REQUIRE(orbit.evaluate(V(S(140), S(-20)), pp) == Status::ok); });
  CHECK(pp.cross_track == Approx(-30.0));
  CHECK(pp.closest(0) == Approx(110.0));
  CHECK(pp.closest(1) == Approx(-20.0));
  CHECK(pp.tangent(0) == Approx(0.0).margin(1e-7));
  CHECK(pp.tangent(1) == Approx(1.0));
  CHECK(pp.curvature == Approx(0.01));
  CHECK(pp.along_track == Approx(0.0).margin(1e-4));
  // East of the centre, clockwise: a quarter of the circumference along.
  REQUIRE(orbit.evaluate(V(S(10), S(60)), pp) == Status::ok);
  CHECK(pp.cross_track == Approx(20.0));  // inside a clockwise orbit is right of track
  CHECK(pp.along_track == Approx(50.0 * 3.14159265358979));
  CHECK(pp.tangent(0) == Approx(-1.0));  // flying south
  // Counter-clockwise: the same outside point is right of track, flying west.
  orbit.direction = -1;
  REQUIRE(orbit.evaluate(V(S(140), S(-20)), pp) == Status::ok);
  CHECK(pp.cross_track == Approx(30.0));
  CHECK(pp.tangent(1) == Approx(-1.0));
  CHECK(pp.curvature == Approx(-0.01));
  // East of the centre, counter-clockwise: three quarters along (arc measured from north).
  REQUIRE(orbit.evaluate(V(S(10), S(60)), pp) == Status::ok);
  CHECK(pp.along_track == Approx(150.0 * 3.14159265358979));
  // The centre itself and bad orbits are rejected, out untouched.
  pp.cross_track = S(5);
  CHECK(orbit.evaluate(orbit.center, pp) == Status::degenerate_geometry);
  orbit.direction = 0;
  CHECK(orbit.evaluate(V(S(0), S(0)), pp) == Status::invalid_params);
  orbit.direction = 1;
  orbit.radius = S(-1);
  CHECK(orbit.evaluate(V(S(0), S(0)), pp) == Status::invalid_params);
  orbit.radius = S(10);
  CHECK(orbit.evaluate(V(std::numeric_limits<S>::quiet_NaN(), S(0)), pp) == Status::rejected_non_finite);
  CHECK(pp.cross_track == S(5));
}

TEMPLATE_TEST_CASE("arc end points and tangents", "[guidance][path]", float, double) {
  using S = TestType;
  ArcPath<S> arc;
  arc.orbit.center = Vector2<S>(S(0), S(0));
  arc.orbit.radius = S(50);
  arc.orbit.direction = -1;
  arc.start_angle = S(0);  // start north of the centre
  arc.sweep = half_pi<S>;  // a quarter, counter-clockwise: ends west of the centre
  CHECK(arc.end()(0) == Approx(0.0).margin(1e-5));
  CHECK(arc.end()(1) == Approx(-50.0));
  CHECK(arc.tangent_at(S(0))(1) == Approx(-1.0));  // heading west at the start
  CHECK(arc.length() == Approx(25.0 * 3.14159265358979));
}

TEMPLATE_TEST_CASE("minimum turn radius V^2 / (g tan bank)", "[guidance][path]", float, double) {
  using S = TestType;
  S r = S(0);
  // 20 m/s at 45 deg: 400 / 9.80665 = 40.789 m.
  REQUIRE(min_turn_radius(S(20), deg_to_rad(S(45)), r) == Status::ok);
  CHECK(r == Approx(40.7886).epsilon(1e-4));
  CHECK(min_turn_radius(S(0), S(0.5), r) == Status::rejected_out_of_range);
  CHECK(min_turn_radius(S(20), S(0), r) == Status::rejected_out_of_range);
  CHECK(min_turn_radius(S(20), S(1.56), r) == Status::rejected_out_of_range);
  CHECK(min_turn_radius(std::numeric_limits<S>::infinity(), S(0.5), r) == Status::rejected_non_finite);
  CHECK(r == Approx(40.7886).epsilon(1e-4));
}
