// NPFG (PX4's newer split: course command, course to heading and airspeed reference, heading
// loop) closed around the kinematic plane: roll lag 0.5 s, airspeed lag 1 s, roll through
// RollSetpoint (50 deg, 90 deg/s), nominal airspeed 15 m/s, maximum 20 m/s, minimum ground
// speed 5 m/s (PX4 defaults), guidance at 50 Hz. Bounds stated beside each check.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "law_runner.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;
using leeway::test::KinematicPlane;
using leeway::test::NpfgRun;

namespace {

template <class S>
LinePath<S> north_line() {
  LinePath<S> line;
  line.a = Vector2<S>(S(0), S(0));
  line.b = Vector2<S>(S(1000), S(0));
  return line;
}

template <class S>
OrbitPath<S> orbit150() {
  OrbitPath<S> o;
  o.center = Vector2<S>(S(0), S(0));
  o.radius = S(150);
  o.direction = 1;
  return o;
}

KinematicPlane plane(double east, double heading, double wn, double we) {
  KinematicPlane p;
  p.east = east;
  p.heading = heading;
  p.airspeed = 15.0;
  p.wind = Vector2<double>(wn, we);
  return p;
}

}  // namespace

TEMPLATE_TEST_CASE("NPFG known answers: bound, look-ahead, triangle, heading loop", "[guidance][npfg]", float,
                   double) {
  using S = TestType;
  using V = Vector2<S>;
  Npfg<S> npfg;
  NpfgCourse<S> c;
  PathPoint<S> pp;
  pp.tangent = V(S(1), S(0));
  // Flying north at 15 m/s in calm air: e_b = 15 x 10 x 0.7 = 105 m.
  pp.cross_track = S(0);
  REQUIRE_NO_ALLOCATION({ REQUIRE(npfg.guide(pp, V(S(15), S(0)), V(S(0), S(0)), c) == Status::ok); });
  CHECK(double(c.track_error_bound) == Approx(105.0).epsilon(1e-6));
  CHECK(double(c.course_command()) == Approx(0.0).margin(1e-7));  // on track: along the tangent
  CHECK(double(c.track_proximity) == Approx(1.0).epsilon(1e-6));
  // Half the bound to the right: look-ahead (pi/2)(1/2)^2 = pi/8 from the normal, so the
  // course is -(pi/2 - pi/8) = -3 pi / 8 (toward the path, on the left).
  pp.cross_track = S(52.5);
  REQUIRE(npfg.guide(pp, V(S(15), S(0)), V(S(0), S(0)), c) == Status::ok);
  CHECK(double(c.look_ahead_angle) == Approx(3.14159265358979 / 8.0).epsilon(1e-5));
  CHECK(double(c.course_command()) == Approx(-3.0 * 3.14159265358979 / 8.0).epsilon(1e-5));
  // Beyond the bound: straight at the path.
  pp.cross_track = S(-300);
  REQUIRE(npfg.guide(pp, V(S(15), S(0)), V(S(0), S(0)), c) == Status::ok);
  CHECK(double(c.course_command()) == Approx(3.14159265358979 / 2.0).epsilon(1e-6));
  CHECK(double(c.track_proximity) == Approx(0.0).margin(1e-12));
  // Period lower bound: roll time constant 2 s gives pi x 2 / 0.7 x 1.5 = 13.46 s > 10 s.
  typename Npfg<S>::Params p;
  p.roll_time_constant = S(2);
  REQUIRE(npfg.set_params(p) == Status::ok);
  pp.cross_track = S(0);
  REQUIRE(npfg.guide(pp, V(S(15), S(0)), V(S(0), S(0)), c) == Status::ok);
  CHECK(double(c.adapted_period) == Approx(3.14159265358979 * 2.0 / 0.7 * 1.5).epsilon(1e-5));
  REQUIRE(npfg.set_params(typename Npfg<S>::Params{}) == Status::ok);
  REQUIRE(npfg.guide(pp, V(S(15), S(0)), V(S(0), S(0)), c) == Status::ok);
  CHECK(double(c.adapted_period) == Approx(10.0).epsilon(1e-6));  // 0.5 s: bound 3.37 s < 10 s

  // Period bounds on a curve in wind. Clockwise orbit of 30 m, on the circle north of the
  // centre (tangent east), airspeed 20 m/s east, wind 15 m/s east (along the tangent: on-track
  // feasibility 1): wind factor 2 (1 - sqrt(1 - 15/20)) = 1, turn rate 20/30 rad/s.
  // Upper bound 4 pi 0.7 / (2/3) = 13.19 s: with a 30 s period the adapted period is 13.19 s.
  // With a 2 s roll time constant the curved lower bound 4 pi 2 0.7 x 1.5 = 26.39 s wins.
  {
    PathPoint<S> op;
    OrbitPath<S> small;
    small.radius = S(30);
    REQUIRE(small.evaluate(V(S(30), S(0)), op) == Status::ok);
    typename Npfg<S>::Params q;
    q.period = S(30);
    REQUIRE(npfg.set_params(q) == Status::ok);
    REQUIRE(npfg.guide(op, V(S(0), S(35)), V(S(0), S(15)), c) == Status::ok);
    CHECK(double(c.adapted_period) == Approx(4.0 * 3.14159265358979 * 0.7 / (20.0 / 30.0)).epsilon(1e-4));
    q.period = S(10);
    q.roll_time_constant = S(2);
    REQUIRE(npfg.set_params(q) == Status::ok);
    REQUIRE(npfg.guide(op, V(S(0), S(35)), V(S(0), S(15)), c) == Status::ok);
    CHECK(double(c.adapted_period) == Approx(4.0 * 3.14159265358979 * 2.0 * 0.7 * 1.5).epsilon(1e-4));
    // Curvature feed-forward on the circle: V_a x (1 + w_along / V_a) x V_g,tangent / r
    // = 20 x 1.75 x 35 / 30 = 40.83 m/s^2 (the ground-relative centripetal V_g^2 / r).
    CHECK(double(c.lateral_accel_ff) == Approx(35.0 * 35.0 / 30.0).epsilon(1e-4));
    // The heading loop's gain: 4 pi damping / NPFG_PERIOD by default (the newer split), over
    // the adapted period with gain_period adapted (v1.14): the feedback part scales by
    // 30 / 13.19. Air velocity (3, 20), 8.5 deg left of the tangent.
    q.roll_time_constant = S(0.5);
    q.period = S(30);
    REQUIRE(npfg.set_params(q) == Status::ok);
    NpfgOutput<S> nominal, adapted;
    REQUIRE(npfg.update(op, V(S(3), S(35)), V(S(0), S(15)), nominal) == Status::ok);
    q.gain_period = NpfgGainPeriod::adapted;
    REQUIRE(npfg.set_params(q) == Status::ok);
    REQUIRE(npfg.update(op, V(S(3), S(35)), V(S(0), S(15)), adapted) == Status::ok);
    const double fb_nominal = double(nominal.lateral_accel - nominal.course.lateral_accel_ff);
    const double fb_adapted = double(adapted.lateral_accel - adapted.course.lateral_accel_ff);
    // On the track, the reference east: (4 pi 0.7 / 30) x (air x east) = 0.2932 x 3 (right).
    CHECK(fb_nominal == Approx(4.0 * 3.14159265358979 * 0.7 / 30.0 * 3.0).epsilon(1e-4));
    CHECK(fb_adapted == Approx(fb_nominal * 30.0 / double(adapted.course.adapted_period)).epsilon(1e-4));
    CHECK(double(adapted.course.adapted_period) == Approx(4.0 * 3.14159265358979 * 0.7 / (20.0 / 30.0)).epsilon(2e-2));
    q.gain_period = static_cast<NpfgGainPeriod>(2);
    CHECK(npfg.set_params(q) == Status::invalid_params);
    REQUIRE(npfg.set_params(typename Npfg<S>::Params{}) == Status::ok);
  }

  // Stage 2. Excess wind: course north, wind 18.4 m/s toward the west. The airspeed that keeps
  // 5 m/s forward is sqrt(5^2 + 18.4^2) = 19.067 m/s (< 20 m/s), heading into the wind by
  // asin(18.4 / 19.067) = 74.8 deg (east of north).
  NpfgHeading<S> h;
  REQUIRE_NO_ALLOCATION({ REQUIRE(npfg.course_to_heading(S(0), V(S(0), S(-18.4)), h) == Status::ok); });
  CHECK(double(h.airspeed_reference) == Approx(std::sqrt(25.0 + 18.4 * 18.4)).epsilon(1e-5));
  CHECK(double(h.heading_command()) == Approx(std::asin(18.4 / std::sqrt(25.0 + 18.4 * 18.4))).epsilon(1e-4));
  CHECK(h.feasible);
  // Calm: nominal airspeed, heading = course.
  REQUIRE(npfg.course_to_heading(S(1), V(S(0), S(0)), h) == Status::ok);
  CHECK(double(h.airspeed_reference) == Approx(15.0));
  CHECK(double(h.heading_command()) == Approx(1.0).epsilon(1e-6));
  // Head wind 25 m/s: even 20 m/s cannot make way; infeasible, nose into the wind at 20 m/s.
  REQUIRE(npfg.course_to_heading(S(0), V(S(-25), S(0)), h) == Status::ok);
  CHECK_FALSE(h.feasible);
  CHECK(double(h.airspeed_reference) == Approx(20.0));
  CHECK(double(h.heading_command()) == Approx(0.0).margin(1e-6));
  // Stage 3: 10 deg heading error at 15 m/s: (4 pi 0.7 / 10) x 15 x sin 10 deg = 2.2912 m/s^2.
  S a = S(0);
  REQUIRE(npfg.heading_to_lateral_accel(deg_to_rad(S(10)), S(0), S(15), S(10), a) == Status::ok);
  CHECK(double(a) == Approx(4.0 * 3.14159265358979 * 0.7 / 10.0 * 15.0 * std::sin(0.174532925)).epsilon(1e-5));
  REQUIRE(npfg.heading_to_lateral_accel(deg_to_rad(S(-120)), S(0), S(15), S(10), a) == Status::ok);
  CHECK(double(a) == Approx(-4.0 * 3.14159265358979 * 0.7 / 10.0 * 15.0).epsilon(1e-5));  // held at max

  // Rejections leave the output untouched.
  NpfgOutput<S> o;
  o.lateral_accel = S(7);
  const S nan = std::numeric_limits<S>::quiet_NaN();
  CHECK(npfg.update_line(V(S(0), S(0)), V(nan, S(0)), V(S(0), S(0)), north_line<S>(), o) ==
        Status::rejected_non_finite);
  CHECK(npfg.update_line(V(S(0), S(0)), V(S(15), S(0)), V(S(0), nan), north_line<S>(), o) ==
        Status::rejected_non_finite);
  CHECK(npfg.update_orbit(V(S(0), S(0)), V(S(15), S(0)), V(S(0), S(0)), orbit150<S>(), o) ==
        Status::degenerate_geometry);
  CHECK(o.lateral_accel == S(7));
  // No air velocity (ground velocity = wind): the heading loop has nothing to turn, a = 0 on a
  // line (PX4: the error term is the cross product with the air velocity).
  REQUIRE(npfg.update_line(V(S(0), S(30)), V(S(3), S(-4)), V(S(3), S(-4)), north_line<S>(), o) == Status::ok);
  CHECK(o.lateral_accel == S(0));
  p.damping = S(1.5);
  CHECK(npfg.set_params(p) == Status::invalid_params);
  p.damping = S(0.7);
  p.airspeed_max = S(10);
  CHECK(npfg.set_params(p) == Status::invalid_params);
}

TEMPLATE_TEST_CASE("NPFG airspeed parameters are bounded to flyable values (fuzz_npfg finding)", "[guidance][npfg]",
                   float, double) {
  // fuzz_npfg found a nominal airspeed of 2.2e-308 m/s (accepted while > 0): its square
  // underflows, the still-air bearing counts as infeasible, and the heading stage returned ok
  // with a zero air direction. Valid airspeeds are now 1 to 300 m/s.
  using S = TestType;
  using V = Vector2<S>;
  leeway::Npfg<S> npfg;
  typename leeway::Npfg<S>::Params p;
  p.airspeed_nominal = std::numeric_limits<S>::denorm_min();
  CHECK(npfg.set_params(p) == Status::invalid_params);
  p.airspeed_nominal = S(0.999f);
  CHECK(npfg.set_params(p) == Status::invalid_params);
  p.airspeed_nominal = S(15);
  p.airspeed_max = S(301);
  CHECK(npfg.set_params(p) == Status::invalid_params);
  p.airspeed_max = S(20);
  p.min_ground_speed = S(301);
  CHECK(npfg.set_params(p) == Status::invalid_params);
  CHECK(npfg.params().airspeed_nominal == S(15));  // the defaults stayed
  // The smallest valid nominal airspeed, in still air: a unit air direction along the bearing.
  p.min_ground_speed = S(0);
  p.airspeed_nominal = S(1);
  p.airspeed_max = S(1);
  REQUIRE(npfg.set_params(p) == Status::ok);
  leeway::NpfgHeading<S> h;
  REQUIRE_NO_ALLOCATION({ REQUIRE(npfg.course_to_heading(S(0.5f), V(S(0), S(0)), h) == Status::ok); });
  CHECK(h.feasible);
  CHECK(h.air_direction(0) == Approx(std::cos(0.5)).margin(1e-6));
  CHECK(h.air_direction(1) == Approx(std::sin(0.5)).margin(1e-6));
  CHECK(h.airspeed_reference == S(1));
}

TEMPLATE_TEST_CASE("NPFG update accepts inputs up to kInputLimit and names the cause beyond", "[guidance][npfg]",
                   float, double) {
  // Within the limit every output is finite (reasoned in npfg.hpp, searched by fuzz_npfg);
  // beyond it, or for a NaN / infinity, the result stays as it was.
  using S = TestType;
  using V = Vector2<S>;
  leeway::Npfg<S> npfg;
  leeway::PathPoint<S> pp;
  pp.tangent = V(S(1), S(0));
  pp.cross_track = S(-9e5f);  // 900 km off: still within 1e6 with the other inputs
  leeway::NpfgOutput<S> o;
  // Ground velocity (18, -4) in the wind (3, -4): air velocity 15 m/s along the track.
  REQUIRE_NO_ALLOCATION({ REQUIRE(npfg.update(pp, V(S(18), S(-4)), V(S(3), S(-4)), o) == Status::ok); });
  CHECK(std::isfinite(o.roll_setpoint));
  // Far left of the track, heading along it: a 90 deg turn to the right less the 0.2 rad crab
  // into the wind, at the roll limit (4 pi 0.7 / 10 x 15 x 0.98 = 12.9 m/s^2 asks for 53 deg).
  CHECK(o.roll_setpoint == Approx(npfg.params().roll_limit));
  o.roll_setpoint = S(7);
  pp.cross_track = S(1.1e6f);
  CHECK(npfg.update(pp, V(S(15), S(0)), V(S(3), S(-4)), o) == Status::rejected_out_of_range);
  pp.cross_track = S(10);
  CHECK(npfg.update(pp, V(S(15), S(0)), V(S(7e5f), S(-8e5f)), o) ==
        Status::rejected_out_of_range);  // each below 1e6, their root sum of squares above
  CHECK(npfg.update(pp, V(std::numeric_limits<S>::quiet_NaN(), S(0)), V(S(3), S(-4)), o) ==
        Status::rejected_non_finite);
  CHECK(npfg.update(pp, V(S(15), S(0)), V(S(3), std::numeric_limits<S>::infinity()), o) ==
        Status::rejected_non_finite);
  CHECK(o.roll_setpoint == S(7));
  // The parameter ranges that keep the outputs finite: one value just outside each, on the
  // defaults (which are valid).
  using P = typename leeway::Npfg<S>::Params;
  struct Outside {
    S P::*field;
    S value;
  };
  const Outside outside[] = {{&P::period, S(0.005f)},         {&P::damping, S(0.005f)},
                             {&P::roll_time_constant, S(11)}, {&P::period_safety_factor, S(11)},
                             {&P::airspeed_buffer, S(101)}};
  for (const Outside& c : outside) {
    P bad;
    bad.*c.field = c.value;
    CHECK(npfg.set_params(bad) == Status::invalid_params);
  }
  const P p;
  CHECK(npfg.set_params(p) == Status::ok);
}

TEMPLATE_TEST_CASE("NPFG converges to a line and an orbit from 150 m off", "[guidance][npfg]", float, double) {
  using S = TestType;
  NpfgRun line, orbit, orbit_wind;
  REQUIRE_NO_ALLOCATION({
    line = leeway::test::fly_npfg<S, false>(plane(150.0, 0.0, 0.0, 0.0), north_line<S>(), orbit150<S>(),
                                            Vector2<double>::Zero(), 150.0, 3.0);
    orbit = leeway::test::fly_npfg<S, true>(plane(300.0, 3.14159265, 0.0, 0.0), north_line<S>(), orbit150<S>(),
                                            Vector2<double>::Zero(), 200.0, 3.0);
    orbit_wind = leeway::test::fly_npfg<S, true>(plane(300.0, 3.14159265, 3.0, -4.0), north_line<S>(),
                                                 orbit150<S>(), Vector2<double>(3.0, -4.0), 300.0, 3.0);
  });
  REQUIRE_FALSE(line.m.failed);
  REQUIRE_FALSE(orbit.m.failed);
  REQUIRE_FALSE(orbit_wind.m.failed);
  CAPTURE(line.m.overshoot, line.m.settling_time, orbit.m.overshoot, orbit.m.settling_time,
          orbit_wind.m.max_late_error);
  // Beyond e_b = 105 m the bearing points straight at the line (90 deg intercept, 45 m at
  // 15 m/s: 3 s); inside, the look-ahead law behaves like a second-order loop of period 10 s,
  // damping 0.7 (overshoot 4.6 % of the error at the entry of its near-linear region, a few
  // tens of metres): bound 3 m (2 % of 150 m). Settling to 3 m within about one period after
  // the approach: bound 25 s. Measured: line 1.05 m / 12.5 s; orbit 0.61 m / 12.9 s.
  CHECK(line.m.overshoot < 3.0);
  CHECK(line.m.settling_time < 25.0);
  CHECK(line.m.max_late_error < 0.05);
  CHECK(orbit.m.overshoot < 3.0);
  CHECK(orbit.m.settling_time < 25.0);
  CHECK(orbit.m.max_late_error < 0.05);  // the curvature feed-forward holds the circle exactly
  // Orbit in 5 m/s of wind (0.33 x airspeed) with the true wind: the feed-forward and the
  // triangle leave only the roll-lag error of the changing turn rate. Measured 0.15 m; bound 0.5 m.
  CHECK(orbit_wind.m.max_late_error < 0.5);
}

TEMPLATE_TEST_CASE("NPFG in excess wind raises the airspeed reference and holds the line; L1 cannot",
                   "[guidance][npfg][l1]", float, double) {
  using S = TestType;
  // Line north; wind 18.4 m/s toward the west (pure crosswind, 1.23 x the 15 m/s nominal
  // airspeed); true wind given. From on the line, and from 150 m either side.
  for (double east : {0.0, 150.0, -150.0}) {
    NpfgRun r;
    REQUIRE_NO_ALLOCATION({
      r = leeway::test::fly_npfg<S, false>(plane(east, 1.3, 0.0, -18.4), north_line<S>(), orbit150<S>(),
                                           Vector2<double>(0.0, -18.4), 300.0, 3.0);
    });
    CAPTURE(east, r.m.max_late_error, r.airspeed_ref_late, r.min_ground_speed_late, r.m.settling_time);
    REQUIRE_FALSE(r.m.failed);
    // Reference = sqrt(5^2 + 18.4^2) = 19.07 m/s (within the 20 m/s maximum), ground speed
    // 5 m/s along the line, steady error 0 (measured 0.000 m); bound 0.1 m.
    CHECK(r.airspeed_ref_late == Approx(std::sqrt(25.0 + 18.4 * 18.4)).epsilon(1e-4));
    CHECK(r.min_ground_speed_late > 4.95);
    CHECK(r.m.max_late_error < 0.1);
  }
  // L1 at a fixed 15 m/s cannot: the crosswind exceeds the airspeed, so no heading keeps the
  // aircraft on the line. Measured: 4.0 km off after 300 s (the error grows without bound).
  leeway::test::ResponseMetrics l1;
  REQUIRE_NO_ALLOCATION({
    l1 = leeway::test::fly<S, false>(leeway::test::Law::l1, plane(0.0, 1.3, 0.0, -18.4), north_line<S>(),
                                     orbit150<S>(), Vector2<double>::Zero(), 300.0, 3.0);
  });
  CAPTURE(l1.final_error);
  REQUIRE_FALSE(l1.failed);
  CHECK(l1.final_error > 1000.0);  // at least the 3.4 m/s net drift x 300 s
}

TEMPLATE_TEST_CASE("NPFG in a head wind of 0.9 x airspeed keeps a positive ground speed", "[guidance][npfg]", float,
                   double) {
  using S = TestType;
  // 13.5 m/s straight against the northbound line: at 15 m/s the ground speed would be 1.5 m/s;
  // the reference rises to 13.5 + 5 = 18.5 m/s for the 5 m/s minimum ground speed.
  NpfgRun r;
  REQUIRE_NO_ALLOCATION({
    r = leeway::test::fly_npfg<S, false>(plane(50.0, 0.0, -13.5, 0.0), north_line<S>(), orbit150<S>(),
                                         Vector2<double>(-13.5, 0.0), 300.0, 3.0);
  });
  CAPTURE(r.airspeed_ref_late, r.min_ground_speed_late, r.m.max_late_error);
  REQUIRE_FALSE(r.m.failed);
  CHECK(r.airspeed_ref_late == Approx(18.5).epsilon(1e-4));
  CHECK(r.min_ground_speed_late > 4.95);
  CHECK(r.m.max_late_error < 0.1);
}

namespace {
// Steady cross-track error of NPFG with PX4's closure on a straight line, for a true wind w and
// an estimate w_hat (north, east; line north, airspeed held at the 15 m/s reference). In the
// steady state v_g = (g, 0), g = w_n + sqrt(15^2 - w_e^2), along the line; the heading loop is
// at rest when v_g - w_hat points along the reference air direction r, which with w_hat makes
// the bearing b: 15 r + w_hat || b. So the bearing's angle from the track is
// beta = atan2((1 - 15/D) w_hat_e, (15/D) g + (1 - 15/D) w_hat_n), D = |v_g - w_hat|, and the
// look-ahead law (angle from the track (pi/2)(2x - x^2), x = |e| / e_b, e_b = g x 10 x 0.7)
// gives |e| = e_b (1 - sqrt(1 - 2 |beta| / pi)), on the side the bearing turns away from.
double steady_offset(double wn, double we, double wn_hat, double we_hat) {
  const double va = 15.0;
  const double g = std::sqrt(va * va - we * we) + wn;
  const double dn = g - wn_hat, de = -we_hat;
  const double d = std::sqrt(dn * dn + de * de);
  const double k = va / d;
  const double beta = std::atan2((1.0 - k) * we_hat, k * g + (1.0 - k) * wn_hat);
  const double eb = g * 10.0 * 0.7;
  const double e = eb * (1.0 - std::sqrt(1.0 - 2.0 * std::abs(beta) / 3.14159265358979));
  return beta > 0.0 ? -e : e;  // a bearing turned right (east) means the aircraft is left
}
}  // namespace

TEMPLATE_TEST_CASE("NPFG with a wrong wind estimate, and without one", "[guidance][npfg]", float, double) {
  using S = TestType;
  // True wind 8 m/s toward the east across the northbound line. PX4's closure compares the
  // reference air direction with v_g - w_hat, the measured ground velocity less the estimate,
  // so an estimate error enters only through the airspeed it implies (|v_g - w_hat| against
  // the 15 m/s reference): steady_offset above. 5 m/s short across the track: 0.88 m (with a
  // closure on the true heading it was dw period damping / pi = 11.1 m); 5 m/s long: -6.2 m;
  // 5 m/s along: 5.3 m. Without an estimate (zero wind) the loop closes on the course over
  // ground: no steady error; an estimate of 1 mm/s gives the same within a millimetre (the
  // law is continuous in w_hat).
  const KinematicPlane start = plane(0.0, -0.5, 0.0, 8.0);
  NpfgRun cross_short, cross_long, along, none, tiny;
  REQUIRE_NO_ALLOCATION({
    cross_short = leeway::test::fly_npfg<S, false>(start, north_line<S>(), orbit150<S>(), Vector2<double>(0.0, 3.0),
                                                   300.0, 3.0);
    cross_long = leeway::test::fly_npfg<S, false>(start, north_line<S>(), orbit150<S>(), Vector2<double>(0.0, 13.0),
                                                  300.0, 3.0);
    along = leeway::test::fly_npfg<S, false>(start, north_line<S>(), orbit150<S>(), Vector2<double>(5.0, 8.0),
                                             300.0, 3.0);
    none = leeway::test::fly_npfg<S, false>(start, north_line<S>(), orbit150<S>(), Vector2<double>(0.0, 0.0),
                                            300.0, 3.0);
    tiny = leeway::test::fly_npfg<S, false>(start, north_line<S>(), orbit150<S>(), Vector2<double>(0.0, 1e-3),
                                            300.0, 3.0);
  });
  CAPTURE(cross_short.mean_late_error, cross_long.mean_late_error, along.mean_late_error, none.m.max_late_error,
          tiny.m.max_late_error);
  REQUIRE_FALSE(cross_short.m.failed);
  REQUIRE_FALSE(cross_long.m.failed);
  REQUIRE_FALSE(along.m.failed);
  REQUIRE_FALSE(none.m.failed);
  REQUIRE_FALSE(tiny.m.failed);
  // Within 5 % of the prediction (the roll lag and the 50 Hz step are not in it).
  CHECK(cross_short.mean_late_error == Approx(steady_offset(0.0, 8.0, 0.0, 3.0)).epsilon(0.05));
  CHECK(cross_long.mean_late_error == Approx(steady_offset(0.0, 8.0, 0.0, 13.0)).epsilon(0.05));
  CHECK(along.mean_late_error == Approx(steady_offset(0.0, 8.0, 5.0, 8.0)).epsilon(0.05));
  // The predictions themselves, against the figures above (a check of the formula's signs).
  CHECK(steady_offset(0.0, 8.0, 0.0, 3.0) == Approx(0.88).epsilon(0.05));
  CHECK(steady_offset(0.0, 8.0, 0.0, 13.0) < -3.0);
  CHECK(steady_offset(0.0, 8.0, 5.0, 8.0) > 3.0);
  // Steady, not drifting: the last quarter stays within 1 cm of its mean.
  CHECK(cross_short.m.max_late_error - std::abs(cross_short.mean_late_error) < 0.01);
  CHECK(none.m.max_late_error < 0.05);
  CHECK(none.airspeed_ref_late == Approx(15.0));
  CHECK(tiny.m.max_late_error < 0.05);
  CHECK(std::abs(tiny.mean_late_error - none.mean_late_error) < 1e-3);
}
