// Guidance layer self-tests in float: path geometry, bisector switching, one L1, one
// vector-field and one NPFG call with hand-derived results.
#include "checks.hpp"
#include "leeway/guidance.hpp"

namespace leeway::selftest {

void checks_guidance(Runner& r) {
  using S = float;
  using V = Vector2<S>;
  r.section("guidance/path");
  OrbitPath<S> orbit;
  orbit.center = V(0.0f, 0.0f);
  orbit.radius = 150.0f;
  orbit.direction = 1;
  PathPoint<S> pp;
  r.check(orbit.evaluate(V(180.0f, 0.0f), pp) == Status::ok, "orbit evaluates");
  r.near(pp.cross_track, -30.0f, 1e-4f, "outside a clockwise orbit is left of track");
  r.near(pp.tangent(1), 1.0f, 1e-6f, "clockwise tangent north of the centre points east");
  S rmin = 0.0f;
  r.check(min_turn_radius(20.0f, deg_to_rad(45.0f), rmin) == Status::ok, "minimum turn radius");
  r.near(rmin, 40.78864f, 1e-3f, "R_min = V^2 / (g tan 45 deg)");

  r.section("guidance/route");
  Route<S, 4> route;
  typename Route<S, 4>::Params rp;
  rp.acceptance_radius = 0.0f;
  bool ok = route.set_params(rp) == Status::ok;
  ok = ok && route.add(Vector3<S>(0.0f, 0.0f, -100.0f)) == Status::ok;
  ok = ok && route.add(Vector3<S>(1000.0f, 0.0f, -100.0f)) == Status::ok;
  ok = ok && route.add(Vector3<S>(1000.0f, 1000.0f, -100.0f)) == Status::ok;
  bool switched = true;
  ok = ok && route.update(V(969.0f, 30.0f), switched) == Status::ok;
  r.check(ok && !switched, "before the bisector: no switch");
  ok = ok && route.update(V(970.0f, 30.0f), switched) == Status::ok;
  r.check(ok && switched && route.target_index() == 2, "on the bisector: switch");

  r.section("guidance/l1");
  L1Guidance<S> l1;
  LinePath<S> line;
  line.a = V(0.0f, 0.0f);
  line.b = V(1000.0f, 0.0f);
  L1Output<S> lo;
  r.check(l1.update_line(V(50.0f, 10.0f), V(20.0f, 0.0f), line, 0.1f, lo) == Status::ok, "L1 line step");
  // L1 = 0.75 x 17 x 20 / pi = 81.169 m; a = 2.25 x 400 / L1 x (-10 / L1) = -1.36604 m/s^2.
  r.near(lo.l1_distance, 81.16902f, 1e-3f, "L1 distance");
  r.near(lo.lateral_accel, -1.366042f, 1e-4f, "L1 lateral acceleration");

  r.section("guidance/vector_field");
  VectorFieldGuidance<S> vf;
  VectorFieldOutput<S> vo;
  r.check(vf.update_line(V(100.0f, 50.0f), V(20.0f, 0.0f), line, 20.0f, V(0.0f, 10.0f), vo) == Status::ok,
          "vector field line step");
  r.near(vo.course_command, deg_to_rad(-30.0f), 1e-5f, "course command -30 deg at k e = 1");
  r.near(vo.heading_command, deg_to_rad(-55.65891f), 1e-5f, "heading crabs into the wind");

  r.section("guidance/npfg");
  Npfg<S> npfg;
  NpfgOutput<S> no;
  // Excess wind: on the northbound line, wind 18.4 m/s toward the west, flying north-east-ish.
  // Airspeed reference sqrt(5^2 + 18.4^2) = 19.0672 m/s; heading asin(18.4 / 19.0672) = 1.30546 rad.
  r.check(npfg.update_line(V(100.0f, 0.0f), V(5.0f, 0.0f), V(0.0f, -18.4f), line, no) == Status::ok,
          "NPFG line step");
  r.near(no.heading.airspeed_reference, 19.06725f, 1e-3f, "airspeed raised for 5 m/s over ground");
  r.near(no.heading.heading_command(), 1.305464f, 1e-4f, "heading into the excess wind");
  r.near(no.course.track_error_bound, 35.0f, 1e-4f, "e_b = 5 m/s x 10 s x 0.7");
  r.check(no.heading.feasible, "course feasible at the raised airspeed");
}

}  // namespace leeway::selftest
