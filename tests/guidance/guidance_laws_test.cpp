// L1 and the vector field closed around the kinematic coordinated-turn plane (roll lag 0.5 s,
// airspeed 18 m/s, guidance at 50 Hz). Bounds are stated beside each check with their reason.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "law_runner.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;
using leeway::test::KinematicPlane;
using leeway::test::Law;
using leeway::test::ResponseMetrics;

namespace {

template <class S>
LinePath<S> north_line() {
  LinePath<S> line;
  line.a = Vector2<S>(S(0), S(0));
  line.b = Vector2<S>(S(1000), S(0));
  return line;
}

template <class S>
OrbitPath<S> orbit150(int direction) {
  OrbitPath<S> o;
  o.center = Vector2<S>(S(0), S(0));
  o.radius = S(150);
  o.direction = direction;
  return o;
}

KinematicPlane start_150_right() {
  KinematicPlane p;
  p.east = 150.0;  // 150 m right of the northbound line, flying parallel to it
  p.airspeed = 18.0;
  return p;
}

}  // namespace

TEMPLATE_TEST_CASE("L1 converges to a line from 150 m off", "[guidance][l1]", float, double) {
  using S = TestType;
  ResponseMetrics m;
  REQUIRE_NO_ALLOCATION({
    m = leeway::test::fly<S, false>(Law::l1, start_150_right(), north_line<S>(), orbit150<S>(1),
                                    Vector2<double>::Zero(), 120.0, 3.0);
  });
  REQUIRE_FALSE(m.failed);
  // Linearized, the L1 law is a second-order loop of period 17 s and damping 0.75: overshoot
  // exp(-pi 0.75 / sqrt(1 - 0.5625)) = 2.8 % of the error entering the linear region
  // (|e| < L1 sin 45 deg = 52 m at 18 m/s), i.e. under 1.5 m; bound 5 m for the roll lag and
  // the saturated entry. Settling to 3 m (2 % of 150 m): 98 m at the 45 deg intercept
  // (7.7 s) plus 4 / (damping omega) = 14.4 s in the linear region = 22 s; bound 30 s.
  // Measured: overshoot 1.87 m, settling 20.2 s.
  CHECK(m.overshoot < 5.0);
  CHECK(m.settling_time < 30.0);
  CHECK(m.settling_time > 10.0);  // the 45 deg intercept alone takes 7.7 s
  CHECK(m.max_late_error < 0.05);
}

TEMPLATE_TEST_CASE("vector field converges to a line from 150 m off", "[guidance][vector_field]", float, double) {
  using S = TestType;
  ResponseMetrics m;
  REQUIRE_NO_ALLOCATION({
    m = leeway::test::fly<S, false>(Law::vector_field, start_150_right(), north_line<S>(), orbit150<S>(1),
                                    Vector2<double>::Zero(), 120.0, 3.0);
  });
  REQUIRE_FALSE(m.failed);
  // Near the line the field is first order: e' = -V chi_inf (2/pi) k e, time constant
  // tau_e = pi / (2 chi_inf k V) = 4.2 s at 18 m/s; the 2 s heading loop (damping 1 with the
  // roll lag) adds no oscillation, so the approach is monotone: overshoot bound 1% of 150 m.
  // Settling to 3 m: from about 50 m, ln(50 / 3) tau_e = 11.8 s, plus 100 m at the 60 deg
  // approach (6.4 s) and the heading-loop lag (a few s): about 22 s; bound 35 s.
  // Measured: overshoot 0 m, settling 26.7 s.
  CHECK(m.overshoot < 1.5);
  CHECK(m.settling_time < 35.0);
  CHECK(m.max_late_error < 0.05);
}

TEMPLATE_TEST_CASE("zero steady-state error in a crosswind of 0.5 x airspeed", "[guidance][l1][vector_field]", float,
                   double) {
  using S = TestType;
  // 9 m/s of crosswind at 18 m/s airspeed (a 30 deg crab), blowing toward the line and away
  // from it. L1 needs no wind (ground velocity only), with and without its integrator; the
  // vector field is given the true wind. At equilibrium on the line the roll is 0, so
  // eta = 0 (L1) and chi_c = chi_q (vector field): zero error. Bound: 5 cm over the last 50 s.
  const double winds[] = {-9.0, 9.0};
  for (double w : winds) {
    KinematicPlane p = start_150_right();
    p.wind = Vector2<double>(0.0, w);
    p.heading = std::asin(-w / 18.0);  // start crabbed, tracking north
    ResponseMetrics l1, l1i, vf;
    REQUIRE_NO_ALLOCATION({
      l1 = leeway::test::fly<S, false>(Law::l1, p, north_line<S>(), orbit150<S>(1), p.wind, 200.0, 3.0);
      l1i = leeway::test::fly<S, false>(Law::l1, p, north_line<S>(), orbit150<S>(1), p.wind, 200.0, 3.0, 0.02, true);
      vf = leeway::test::fly<S, false>(Law::vector_field, p, north_line<S>(), orbit150<S>(1), p.wind, 200.0, 3.0);
    });
    CAPTURE(w, l1.max_late_error, l1i.max_late_error, vf.max_late_error, l1.settling_time, vf.settling_time);
    REQUIRE_FALSE(l1.failed);
    REQUIRE_FALSE(l1i.failed);
    REQUIRE_FALSE(vf.failed);
    CHECK(l1.max_late_error < 0.05);
    CHECK(l1i.max_late_error < 0.05);
    CHECK(vf.max_late_error < 0.05);
    // Wind away from the line slows the approach; both still settle within 60 s.
    CHECK(l1.settling_time < 60.0);
    CHECK(vf.settling_time < 60.0);
  }
}

TEMPLATE_TEST_CASE("both laws hold an orbit, both directions, in calm and in wind", "[guidance][l1][vector_field]",
                   float, double) {
  using S = TestType;
  for (int dir : {1, -1}) {
    KinematicPlane p;
    p.east = 300.0;  // 150 m outside a 150 m orbit
    p.heading = dir > 0 ? 3.14159265 : 0.0;  // flying the orbit's way
    ResponseMetrics l1, vf, l1w, vfw;
    REQUIRE_NO_ALLOCATION({
      l1 = leeway::test::fly<S, true>(Law::l1, p, north_line<S>(), orbit150<S>(dir), Vector2<double>::Zero(), 200.0,
                                      3.0);
      vf = leeway::test::fly<S, true>(Law::vector_field, p, north_line<S>(), orbit150<S>(dir),
                                      Vector2<double>::Zero(), 200.0, 3.0);
    });
    p.wind = Vector2<double>(3.0, -4.0);  // 5 m/s, 0.28 x airspeed
    REQUIRE_NO_ALLOCATION({
      l1w = leeway::test::fly<S, true>(Law::l1, p, north_line<S>(), orbit150<S>(dir), p.wind, 300.0, 3.0);
      vfw = leeway::test::fly<S, true>(Law::vector_field, p, north_line<S>(), orbit150<S>(dir), p.wind, 300.0, 3.0);
    });
    CAPTURE(dir, l1.max_late_error, vf.max_late_error, l1w.max_late_error, vfw.max_late_error, l1.overshoot,
            vf.overshoot);
    REQUIRE_FALSE(l1.failed);
    REQUIRE_FALSE(vf.failed);
    REQUIRE_FALSE(l1w.failed);
    REQUIRE_FALSE(vfw.failed);
    // Calm: both laws have an exact equilibrium on the circle (L1: the centripetal term V^2/r
    // with zero PD; vector field: chi_c = tangent with the heading-rate feed-forward V/r).
    CHECK(l1.max_late_error < 0.05);
    CHECK(vf.max_late_error < 0.05);
    CHECK(l1.settling_time < 40.0);
    CHECK(vf.settling_time < 40.0);
    // Capture overshoot inside the circle: L1 switches to the circle law late (measured 10 m).
    CHECK(l1.overshoot < 15.0);
    CHECK(vf.overshoot < 3.0);
    // 5 m/s wind: the ground speed swings 13..23 m/s around the circle, so the lateral
    // acceleration changes along it and the roll lag leaves a periodic error. L1 (no wind
    // model) measured 1.20 m, the vector field given the true wind 0.55 m; bounds 2 m and 1 m.
    CHECK(l1w.max_late_error < 2.0);
    CHECK(vfw.max_late_error < 1.0);
  }
}

TEMPLATE_TEST_CASE("L1 known answer and rejections", "[guidance][l1]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  L1Guidance<S> l1;
  L1Output<S> o;
  // Northbound line, 10 m right of it, flying north at 20 m/s: L1 = 0.75 x 17 x 20 / pi =
  // 81.17 m; eta = asin(-10 / L1); a = 4 x 0.75^2 x 400 / L1 x sin(eta) = -1.3658 m/s^2 (left).
  REQUIRE_NO_ALLOCATION(
      { REQUIRE(l1.update_line(V(S(50), S(10)), V(S(20), S(0)), north_line<S>(), S(0.1), o) == Status::ok); });
  const double l1d = 0.75 * 17.0 * 20.0 / 3.14159265358979;
  CHECK(double(o.l1_distance) == Approx(l1d).epsilon(1e-5));
  CHECK(double(o.eta) == Approx(std::asin(-10.0 / l1d)).epsilon(1e-5));
  CHECK(double(o.lateral_accel) == Approx(2.25 * 400.0 / l1d * (-10.0 / l1d)).epsilon(1e-5));
  CHECK(o.cross_track == Approx(10.0));
  // The integrator (0.02/s) integrates eta_1 only while |eta_1| < 5 deg: not at 10 m
  // (eta_1 = -7.1 deg); at 5 m (eta_1 = -3.5 deg) one 0.1 s step adds 0.02 x 0.1 x eta_1.
  CHECK(l1.integrator() == S(0));
  REQUIRE(l1.update_line(V(S(50), S(5)), V(S(20), S(0)), north_line<S>(), S(0.1), o) == Status::ok);
  CHECK(double(l1.integrator()) == Approx(0.002 * std::asin(-5.0 / l1d)).epsilon(1e-4));
  CHECK(double(o.eta) == Approx(std::asin(-5.0 / l1d) + 0.002 * std::asin(-5.0 / l1d)).epsilon(1e-4));
  const S integ = l1.integrator();
  const S nan = std::numeric_limits<S>::quiet_NaN();
  CHECK(l1.update_line(V(nan, S(0)), V(S(20), S(0)), north_line<S>(), S(0.1), o) == Status::rejected_non_finite);
  CHECK(l1.update_line(V(S(0), S(0)), V(S(20), S(0)), north_line<S>(), S(0), o) == Status::rejected_bad_dt);
  CHECK(l1.update_line(V(S(0), S(0)), V(S(20), S(0)), north_line<S>(), S(2), o) == Status::rejected_bad_dt);
  LinePath<S> bad = north_line<S>();
  bad.b = bad.a;
  CHECK(l1.update_line(V(S(0), S(0)), V(S(20), S(0)), bad, S(0.1), o) == Status::degenerate_geometry);
  CHECK(l1.integrator() == integ);
  CHECK(o.cross_track == Approx(5.0));
  CHECK(l1.update_orbit(V(S(0), S(0)), V(S(20), S(0)), orbit150<S>(1), S(0.1), o) == Status::degenerate_geometry);
  CHECK(l1.update_orbit(V(S(0), S(10)), V(S(20), S(0)), orbit150<S>(0), S(0.1), o) == Status::invalid_params);
  typename L1Guidance<S>::Params p;
  p.period = S(0);
  CHECK(l1.set_params(p) == Status::invalid_params);
  CHECK(l1.params().period == S(17));
  // Far behind the start (more than L1 away, more than 45 deg behind): fly toward a. At
  // (-500, 0) flying east, the start is due north: eta = -90 deg, a hard left.
  REQUIRE(l1.update_line(V(S(-500), S(0)), V(S(0), S(20)), north_line<S>(), S(0.1), o) == Status::ok);
  CHECK(double(o.eta) == Approx(-1.5707963).epsilon(1e-5));
  // Flying north-east there, a is 45 deg to the left: eta = -45 deg.
  REQUIRE(l1.update_line(V(S(-500), S(0)), V(S(10), S(10)), north_line<S>(), S(0.1), o) == Status::ok);
  CHECK(double(o.eta) == Approx(-0.78539816).epsilon(1e-5));
  // On a clockwise orbit, on the circle with the tangent velocity: the centripetal term alone,
  // V^2 / r = 400 / 150 to the right.
  REQUIRE(l1.update_orbit(V(S(150), S(0)), V(S(0), S(20)), orbit150<S>(1), S(0.1), o) == Status::ok);
  CHECK(o.orbit_captured);
  CHECK(double(o.lateral_accel) == Approx(400.0 / 150.0).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("L1 options: wrong-way loiter clamp, past the end, capture angle", "[guidance][l1]", float,
                   double) {
  using S = TestType;
  using V = Vector2<S>;
  L1Guidance<S> l1;
  L1Output<S> o;
  // Clockwise orbit of 150 m, 50 m inside it north of the centre, flying west (against the
  // orbit) at 20 m/s: the PD term (-50 m x (2 pi / 17)^2 = -6.83 m/s^2, no radial velocity)
  // would turn left, further the wrong way; clamped to 0, the centripetal term alone remains,
  // V_t^2 / max(r / 2, distance) = 400 / 100 = 4 m/s^2 to the right.
  REQUIRE_NO_ALLOCATION(
      { REQUIRE(l1.update_orbit(V(S(100), S(0)), V(S(0), S(-20)), orbit150<S>(1), S(0.1), o) == Status::ok); });
  CHECK(o.orbit_captured);
  CHECK(double(o.lateral_accel) == Approx(4.0).epsilon(1e-5));
  CHECK(double(o.nav_direction(0)) == Approx(-1.0).epsilon(1e-6));  // toward the centre
  // Flying east (with the orbit) there, the PD term is not clamped: -6.83 + 4.
  REQUIRE(l1.update_orbit(V(S(100), S(0)), V(S(0), S(20)), orbit150<S>(1), S(0.1), o) == Status::ok);
  const double omega = 2.0 * 3.14159265358979 / 17.0;
  CHECK(double(o.lateral_accel) == Approx(-50.0 * omega * omega + 4.0).epsilon(1e-5));

  // 100 m right of the northbound line, flying north at 20 m/s: L1 = 81.17 m, |e| / L1 > 0.7071.
  // Default (ArduPlane) eta_1 = -45 deg: a = 2.25 x 400 / L1 x sin(-45 deg) = -7.84 m/s^2, L1
  // point 45 deg left; at 90 deg (ECL) eta_1 = -90 deg: a = -11.09 m/s^2, L1 point due west.
  const double l1d = 0.75 * 17.0 * 20.0 / 3.14159265358979;
  REQUIRE(l1.update_line(V(S(500), S(100)), V(S(20), S(0)), north_line<S>(), S(0.1), o) == Status::ok);
  CHECK(double(o.lateral_accel) == Approx(-2.25 * 400.0 / l1d * std::sqrt(0.5)).epsilon(1e-5));
  CHECK(double(o.nav_direction(0)) == Approx(std::sqrt(0.5)).epsilon(1e-5));
  CHECK(double(o.nav_direction(1)) == Approx(-std::sqrt(0.5)).epsilon(1e-5));
  typename L1Guidance<S>::Params p;
  p.max_capture_angle = half_pi<S>;
  REQUIRE(l1.set_params(p) == Status::ok);
  REQUIRE(l1.update_line(V(S(500), S(100)), V(S(20), S(0)), north_line<S>(), S(0.1), o) == Status::ok);
  CHECK(double(o.lateral_accel) == Approx(-2.25 * 400.0 / l1d).epsilon(1e-5));
  CHECK(double(o.nav_direction(0)) == Approx(0.0).margin(1e-6));
  CHECK(double(o.nav_direction(1)) == Approx(-1.0).epsilon(1e-6));

  // 100 m past B = (1000, 0), 10 m right, flying north: by default the line goes on (eta_1 of
  // 10 m, a = 2.25 x 400 / L1 x (-10 / L1)); with turn_back, B is behind: eta clamps to -90 deg,
  // a hard left, the L1 point is B.
  p = typename L1Guidance<S>::Params{};
  REQUIRE(l1.set_params(p) == Status::ok);
  REQUIRE(l1.update_line(V(S(1100), S(10)), V(S(20), S(0)), north_line<S>(), S(0.1), o) == Status::ok);
  CHECK(double(o.lateral_accel) == Approx(2.25 * 400.0 / l1d * (-10.0 / l1d)).epsilon(1e-5));
  p.past_end = L1PastEnd::turn_back;
  REQUIRE(l1.set_params(p) == Status::ok);
  REQUIRE(l1.update_line(V(S(1100), S(10)), V(S(20), S(0)), north_line<S>(), S(0.1), o) == Status::ok);
  CHECK(double(o.eta) == Approx(-1.5707963).epsilon(1e-6));
  CHECK(double(o.lateral_accel) == Approx(-2.25 * 400.0 / l1d).epsilon(1e-5));
  CHECK(double(o.nav_direction(0)) == Approx(-100.0 / std::sqrt(10100.0)).epsilon(1e-5));
  CHECK(double(o.nav_direction(1)) == Approx(-10.0 / std::sqrt(10100.0)).epsilon(1e-5));
  // Before B (100 m short) the line is followed with either option.
  REQUIRE(l1.update_line(V(S(900), S(10)), V(S(20), S(0)), north_line<S>(), S(0.1), o) == Status::ok);
  CHECK(double(o.lateral_accel) == Approx(2.25 * 400.0 / l1d * (-10.0 / l1d)).epsilon(1e-5));

  // Out-of-range options are refused, the old parameters kept.
  p.max_capture_angle = S(0);
  CHECK(l1.set_params(p) == Status::invalid_params);
  p.max_capture_angle = S(1.6);
  CHECK(l1.set_params(p) == Status::invalid_params);
  p.max_capture_angle = S(0.5);
  p.past_end = static_cast<L1PastEnd>(2);
  CHECK(l1.set_params(p) == Status::invalid_params);
  CHECK(l1.params().past_end == L1PastEnd::turn_back);
}

TEMPLATE_TEST_CASE("vector field known answers and rejections", "[guidance][vector_field]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  VectorFieldGuidance<S> vf;
  VectorFieldOutput<S> o;
  // 50 m right of the northbound line: k e = 1, atan = pi/4, chi_c = -chi_inf / 2 = -30 deg.
  // Wind 10 m/s toward the east at 20 m/s airspeed: crosswind right of the course
  // 10 cos 30 deg = 8.66 m/s, crab asin(-8.66 / 20) = -25.66 deg, heading -55.66 deg.
  REQUIRE_NO_ALLOCATION({
    REQUIRE(vf.update_line(V(S(100), S(50)), V(S(20), S(0)), north_line<S>(), S(20), V(S(0), S(10)), o) ==
            Status::ok);
  });
  CHECK(double(o.course_command) == Approx(-30.0 * 3.14159265358979 / 180.0).epsilon(1e-5));
  CHECK(double(o.crab) == Approx(std::asin(-10.0 * std::cos(0.5235987756) / 20.0)).epsilon(1e-5));
  CHECK(double(o.heading_command) == Approx(-0.5235987756 + std::asin(-10.0 * std::cos(0.5235987756) / 20.0))
                                         .epsilon(1e-5));
  CHECK(o.feasible);
  // Flying north the cross-track does not change: no course rate.
  CHECK(double(o.course_rate) == Approx(0.0).margin(1e-7));
  // Orbit: on the clockwise circle, north of the centre: course east (+90 deg), course rate V/r.
  REQUIRE(vf.update_orbit(V(S(150), S(0)), V(S(0), S(18)), orbit150<S>(1), S(18), V(S(0), S(0)), o) == Status::ok);
  CHECK(double(o.course_command) == Approx(1.5707963).epsilon(1e-6));
  CHECK(double(o.course_rate) == Approx(18.0 / 150.0).epsilon(1e-5));
  CHECK(double(o.heading_rate) == Approx(18.0 / 150.0).epsilon(1e-5));
  // 150 m outside a clockwise orbit, k_orbit = 2: chi_c = gamma + pi/2 + atan(2) (turned in).
  REQUIRE(vf.update_orbit(V(S(300), S(0)), V(S(0), S(18)), orbit150<S>(1), S(18), V(S(0), S(0)), o) == Status::ok);
  CHECK(double(o.course_command) == Approx(1.5707963 + std::atan(2.0)).epsilon(1e-6));
  // Wind above airspeed: infeasible, best-effort heading (full crab into the crosswind).
  REQUIRE(vf.update_line(V(S(0), S(0)), V(S(20), S(0)), north_line<S>(), S(15), V(S(0), S(-18.4)), o) == Status::ok);
  CHECK_FALSE(o.feasible);
  CHECK(double(o.heading_command) == Approx(1.5707963).epsilon(1e-6));  // nose east, into the wind
  // Rejections leave the output untouched.
  o.course_command = S(7);
  CHECK(vf.update_line(V(S(0), S(0)), V(S(20), S(0)), north_line<S>(), S(0), V(S(0), S(0)), o) ==
        Status::rejected_out_of_range);
  CHECK(vf.update_orbit(V(S(0), S(0)), V(S(20), S(0)), orbit150<S>(1), S(18), V(S(0), S(0)), o) ==
        Status::degenerate_geometry);
  CHECK(vf.update_line(V(S(0), S(0)), V(S(20), S(0)), north_line<S>(), S(18),
                       V(std::numeric_limits<S>::infinity(), S(0)), o) == Status::rejected_non_finite);
  CHECK(o.course_command == S(7));
  typename VectorFieldGuidance<S>::Params p;
  p.course_inf = S(2);
  CHECK(vf.set_params(p) == Status::invalid_params);
}
