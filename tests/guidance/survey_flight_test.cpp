// End to end: a survey plan flown by NPFG on the kinematic plane, segment after segment (lines
// with update_line, turn-arounds with update_orbit), and a waypoint route flown by L1 with the
// route's bisector switching. Checks that the planned turns are flyable and the lines held.
#include <cmath>

#include <catch2/catch.hpp>

#include "law_runner.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;
using leeway::test::KinematicPlane;

namespace {

// Progress along a segment in [0, 1] for position p (lines: along-track over length; arcs:
// swept angle over the sweep).
template <class S>
double progress(const SurveySegment<S>& seg, const Vector2<double>& p) {
  if (seg.kind == SurveySegment<S>::Kind::line) {
    const Vector2<double> a = seg.line.a.template cast<double>(), b = seg.line.b.template cast<double>();
    return (p - a).dot(b - a) / (b - a).squaredNorm();
  }
  const Vector2<double> r = p - seg.arc.orbit.center.template cast<double>();
  const double ang = std::atan2(r(1), r(0));
  double swept = seg.arc.orbit.direction * std::remainder(ang - double(seg.arc.start_angle), 2.0 * 3.14159265358979);
  if (swept < -0.5) swept += 2.0 * 3.14159265358979;  // past half a turn backwards: wrapped
  return swept / double(seg.arc.sweep);
}

}  // namespace

TEMPLATE_TEST_CASE("NPFG flies a survey plan: turns flyable, lines held", "[guidance][survey][npfg]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  SurveyParams<S> sp;
  sp.line_spacing = S(120);
  sp.line_heading = deg_to_rad(S(30));
  sp.ground_speed = S(18);                // planned with margin above the 15 m/s flown
  sp.bank_limit = deg_to_rad(S(30));      // R_min = 57.2 m; NPFG may bank to 50 deg
  sp.overshoot = S(60);
  SurveyPlan<S, 64> plan;
  REQUIRE(plan_survey_rectangle(V(S(0), S(0)), S(600), S(590), sp, plan) == Status::ok);
  Npfg<S> npfg;
  RollSetpoint<S> roll;
  KinematicPlane p;
  p.airspeed = 15.0;
  p.wind = Vector2<double>(2.0, -3.0);  // 3.6 m/s, known to the guidance
  const Vector2<double> start = plan.segments[0].line.a.template cast<double>();
  p.north = start(0);
  p.east = start(1);
  p.heading = double(sp.line_heading);
  int seg = 0;
  double worst_line = 0.0, worst_arc = 0.0;
  int steps = 0;
  REQUIRE_NO_ALLOCATION({
    while (seg < plan.count && steps < 200000) {
      ++steps;
      const SurveySegment<S>& s = plan.segments[seg];
      NpfgOutput<S> o;
      const V pos = p.position().cast<S>();
      const V vel = p.ground_velocity().cast<S>();
      const Status st = s.kind == SurveySegment<S>::Kind::line
                            ? npfg.update_line(pos, vel, p.wind.cast<S>(), s.line, o)
                            : npfg.update_orbit(pos, vel, p.wind.cast<S>(), s.arc.orbit, o);
      REQUIRE(st == Status::ok);
      S cmd = S(0);
      REQUIRE(roll.from_roll(o.roll_setpoint, S(0.02), cmd) == Status::ok);
      const double pr = progress(s, p.position());
      // Imaging lines: judged past their first 20 % (the run-in after a turn); arcs: throughout.
      if (s.imaging && pr > 0.2) worst_line = std::fmax(worst_line, std::abs(double(o.course.cross_track)));
      if (!s.imaging && s.kind == SurveySegment<S>::Kind::arc) {
        worst_arc = std::fmax(worst_arc, std::abs(double(o.course.cross_track)));
      }
      if (pr >= 1.0) ++seg;
      p.step(double(cmd), 0.02, double(o.heading.airspeed_reference));
    }
  });
  WARN("survey by NPFG: worst line error " << worst_line << " m, worst arc error " << worst_arc << " m");
  CHECK(seg == plan.count);  // every segment flown to its end
  // Turns of 57 m radius at 15 m/s need 22 deg of bank in calm air (up to 30 deg with the
  // 3.6 m/s wind): flyable well inside the 50 deg limit; the error is the entry transient of
  // the curvature step. Measured: arcs 2.26 m, lines (after the run-in) 0.05 m; bounds 5 m and
  // 0.5 m.
  CHECK(worst_arc < 5.0);
  CHECK(worst_line < 0.5);
}

TEMPLATE_TEST_CASE("L1 flies a route with bisector switching", "[guidance][route][l1]", float, double) {
  using S = TestType;
  Route<S, 8> route;
  const double pts[][2] = {{0, 0}, {800, 0}, {800, 700}, {100, 900}, {-300, 300}};
  for (const auto& q : pts) {
    REQUIRE(route.add(Vector3<S>(static_cast<S>(q[0]), static_cast<S>(q[1]), S(-100))) == Status::ok);
  }
  L1Guidance<S> l1;
  RollSetpoint<S> roll;
  KinematicPlane p;
  p.airspeed = 18.0;
  p.wind = Vector2<double>(0.0, 4.0);
  double worst = 0.0;
  int switches = 0, steps = 0;
  REQUIRE_NO_ALLOCATION({
    while (!route.finished() && steps < 100000) {
      ++steps;
      LinePath<S> leg;
      REQUIRE(route.active_leg(leg) == Status::ok);
      L1Output<S> o;
      REQUIRE(l1.update_line(p.position().cast<S>(), p.ground_velocity().cast<S>(), leg, S(0.02), o) == Status::ok);
      S cmd = S(0);
      REQUIRE(roll.from_lateral_accel(o.lateral_accel, S(0.02), cmd) == Status::ok);
      p.step(double(cmd), 0.02);
      bool switched = false;
      REQUIRE(route.update(p.position().cast<S>(), switched) == Status::ok);
      switches += switched ? 1 : 0;
      // Mid-leg error (between 30 % and 70 % of the leg): corners are cut by design.
      const Vector2<double> a = leg.a.template cast<double>(), b = leg.b.template cast<double>();
      const double u = (p.position() - a).dot(b - a) / (b - a).squaredNorm();
      if (u > 0.3 && u < 0.7) worst = std::fmax(worst, std::abs(double(o.cross_track)));
    }
  });
  WARN("route by L1: worst mid-leg error " << worst << " m, " << switches << " switches");
  CHECK(route.finished());
  CHECK(switches == 4);
  // Legs of 700-900 m with turns of 90-130 deg: settled again by mid-leg (L1 settles in about
  // 20 s = 360 m) but for the 4 m/s wind's transients. Measured 1.54 m; bound 2 m.
  CHECK(worst < 2.0);
}
