// Bad-input rows of the guidance layer: paths, route, survey planner, LocalFrame, L1, vector
// field, NPFG.
#include "leeway/guidance/geodetic.hpp"
#include "leeway/guidance/l1_guidance.hpp"
#include "leeway/guidance/npfg.hpp"
#include "leeway/guidance/path.hpp"
#include "leeway/guidance/route.hpp"
#include "leeway/guidance/survey.hpp"
#include "leeway/guidance/vector_field.hpp"
#include "robustness/matrix.hpp"

namespace rb {
namespace {

using namespace leeway;
constexpr Expect reject = Expect::reject;
constexpr Expect accept = Expect::may_accept;

template <class S>
LinePath<S> good_line() {
  LinePath<S> l;
  l.a = Vector2<S>(S(0), S(0));
  l.b = Vector2<S>(S(500), S(100));
  return l;
}

template <class S>
OrbitPath<S> good_orbit() {
  OrbitPath<S> o;
  o.center = Vector2<S>(S(100), S(50));
  o.radius = S(80);
  o.direction = 1;
  return o;
}

template <class S>
Observed path_point(const PathPoint<S>& p) {
  Observed o;
  put(o, p.closest, p.tangent, p.curvature, p.cross_track, p.along_track);
  return o;
}

template <class S>
RowResult min_turn_radius_row() {
  struct T {
    S r{0};
  };
  struct A {
    S v = S(18);
    S bank = S(0.6);
  };
  return Row<T, A>("guidance", "min_turn_radius", "guidance/path.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return min_turn_radius(a.v, a.bank, t.r); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.r);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.v = S(v); }, [](A& a, double v) { a.bank = S(v); }})
      .airspeed([](A& a, double v) { a.v = S(v); }, reject, reject, accept)
      .bad(c_params, [](A& a) { a.bank = S(0); })
      .bad(c_params, [](A& a) { a.bank = S(1.6); })
      .run();
}

template <class S>
RowResult line_evaluate_row() {
  struct T {
    PathPoint<S> out{};
  };
  struct A {
    LinePath<S> line = good_line<S>();
    Vector2<S> p = Vector2<S>(S(100), S(40));
  };
  return Row<T, A>("guidance", "LinePath::evaluate", "guidance/path.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return a.line.evaluate(a.p, t.out); })
      .observe([](const T& t) { return path_point(t.out); })
      .nonfinite({[](A& a, double v) { a.p(1) = S(v); }, [](A& a, double v) { a.line.a(0) = S(v); }})
      .bad(c_samewp, [](A& a) { a.line.b = a.line.a; })
      .run();
}

template <class S>
RowResult orbit_evaluate_row() {
  struct T {
    PathPoint<S> out{};
  };
  struct A {
    OrbitPath<S> orbit = good_orbit<S>();
    Vector2<S> p = Vector2<S>(S(10), S(40));
  };
  return Row<T, A>("guidance", "OrbitPath::evaluate", "guidance/path.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return a.orbit.evaluate(a.p, t.out); })
      .observe([](const T& t) { return path_point(t.out); })
      .nonfinite({[](A& a, double v) { a.p(0) = S(v); }, [](A& a, double v) { a.orbit.center(1) = S(v); },
                  [](A& a, double v) { a.orbit.radius = S(v); }})
      .bad(c_params, [](A& a) { a.orbit.radius = S(0); })
      .bad(c_params, [](A& a) { a.orbit.direction = 0; })
      .run();
}

// ---- Route

template <class S>
using R = Route<S, 8>;

template <class S>
Observed route_state(const R<S>& r) {
  Observed o;
  o.push_back(r.size());
  for (int i = 0; i < r.size(); ++i) put(o, r.waypoint(i));
  put(o, static_cast<double>(r.target_index()), r.finished() ? 1.0 : 0.0, r.params().acceptance_radius);
  return o;
}

template <class S>
void route_setup(R<S>& r) {
  (void)r.add(Vector3<S>(S(0), S(0), S(-100)));
  (void)r.add(Vector3<S>(S(400), S(0), S(-100)));
  (void)r.add(Vector3<S>(S(400), S(400), S(-100)));
}

template <class S>
RowResult route_set_params_row() {
  struct T {
    R<S> r{};
  };
  struct A {
    typename R<S>::Params p{};
  };
  return Row<T, A>("guidance", "Route::set_params", "guidance/route.hpp", [](T& t) { route_setup(t.r); }, A{},
                   [](T& t, const A& a) { return t.r.set_params(a.p); })
      .observe([](const T& t) { return route_state(t.r); })
      .bad(c_params, [](A& a) { a.p.acceptance_radius = S(-1); })
      .bad(c_params, [](A& a) { a.p.acceptance_radius = std::numeric_limits<S>::quiet_NaN(); })
      .run();
}

template <class S>
RowResult route_add_row() {
  struct T {
    R<S> r{};
  };
  struct A {
    Vector3<S> wp = Vector3<S>(S(0), S(400), S(-100));
  };
  return Row<T, A>("guidance", "Route::add", "guidance/route.hpp", [](T& t) { route_setup(t.r); }, A{},
                   [](T& t, const A& a) { return t.r.add(a.wp); })
      .observe([](const T& t) { return route_state(t.r); })
      .nonfinite({[](A& a, double v) { a.wp(0) = S(v); }, [](A& a, double v) { a.wp(2) = S(v); }})
      .bad(c_samewp, [](A& a) { a.wp = Vector3<S>(S(400), S(400), S(-120)); })  // on the last one
      .run();
}

template <class S>
RowResult route_update_row() {
  struct T {
    R<S> r{};
    bool switched{false};
  };
  struct A {
    Vector2<S> p = Vector2<S>(S(200), S(10));
  };
  return Row<T, A>("guidance", "Route::update", "guidance/route.hpp", [](T& t) { route_setup(t.r); }, A{},
                   [](T& t, const A& a) { return t.r.update(a.p, t.switched); })
      .observe([](const T& t) {
        Observed o = route_state(t.r);
        o.push_back(t.switched ? 1.0 : 0.0);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.p(0) = S(v); }})
      .bad_object(c_nolegs, [](T& t) { t.r.clear(); })
      .bad_object(c_nolegs, [](T& t) {
        t.r.clear();
        (void)t.r.add(Vector3<S>(S(0), S(0), S(-100)));  // one waypoint: still no leg
      })
      .run();
}

template <class S>
RowResult route_active_leg_row() {
  struct T {
    R<S> r{};
    LinePath<S> leg{};
  };
  struct A {};
  return Row<T, A>("guidance", "Route::active_leg", "guidance/route.hpp", [](T& t) { route_setup(t.r); }, A{},
                   [](T& t, const A&) { return t.r.active_leg(t.leg); })
      .observe([](const T& t) {
        Observed o = route_state(t.r);
        put(o, t.leg.a, t.leg.b);
        return o;
      })
      .bad_object(c_nolegs, [](T& t) { t.r.clear(); })
      .run();
}

// ---- Survey

template <class S>
using Plan = SurveyPlan<S, 64>;

template <class S>
Observed plan_state(const Plan<S>& p) {
  Observed o;
  put(o, static_cast<double>(p.count), static_cast<double>(p.line_count), p.turn_radius);
  for (int i = 0; i < p.count; ++i) put(o, p.segments[i].start(), p.segments[i].end(), p.segments[i].length());
  return o;
}

template <class S>
RowResult plan_survey_row() {
  struct T {
    Plan<S> plan{};
  };
  struct A {
    Vector2<S> v[4] = {Vector2<S>(S(0), S(0)), Vector2<S>(S(300), S(0)), Vector2<S>(S(300), S(200)),
                       Vector2<S>(S(0), S(200))};
    int n = 4;
    SurveyParams<S> params{};
  };
  return Row<T, A>("guidance", "plan_survey", "guidance/survey.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return plan_survey(a.v, a.n, a.params, t.plan); })
      .observe([](const T& t) { return plan_state(t.plan); })
      .nonfinite({[](A& a, double v) { a.v[2](1) = S(v); }, [](A& a, double v) { a.params.line_spacing = S(v); }})
      // The planner's airspeed sets the turn radius: 200 m/s plans (wide turns) or runs out of room.
      .airspeed([](A& a, double v) { a.params.ground_speed = S(v); }, reject, reject, accept)
      .bad(c_samewp, [](A& a) {
        a.n = 3;
        a.v[1] = a.v[0];  // a triangle with two coinciding vertices: no area
      })
      .bad(c_nolegs, [](A& a) { a.n = 0; })
      .bad(c_params, [](A& a) { a.params.line_spacing = S(0); })
      .bad(c_params, [](A& a) { a.params.bank_limit = S(2); })
      .bad(c_params, [](A& a) { a.params.overshoot = S(-1); })
      .run();
}

template <class S>
RowResult plan_survey_rectangle_row() {
  struct T {
    Plan<S> plan{};
  };
  struct A {
    Vector2<S> corner = Vector2<S>(S(10), S(-20));
    S length = S(300);
    S width = S(200);
    SurveyParams<S> params{};
  };
  return Row<T, A>("guidance", "plan_survey_rectangle", "guidance/survey.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return plan_survey_rectangle(a.corner, a.length, a.width, a.params, t.plan); })
      .observe([](const T& t) { return plan_state(t.plan); })
      .nonfinite({[](A& a, double v) { a.corner(0) = S(v); }, [](A& a, double v) { a.length = S(v); },
                  [](A& a, double v) { a.width = S(v); }, [](A& a, double v) { a.params.line_heading = S(v); }})
      .airspeed([](A& a, double v) { a.params.ground_speed = S(v); }, reject, reject, accept)
      .bad(c_samewp, [](A& a) { a.length = S(0); })
      .bad(c_params, [](A& a) { a.params.line_spacing = S(-50); })
      .run();
}

// ---- LocalFrame

template <class S>
Geodetic<S> reference() {
  return Geodetic<S>{S(0.82), S(0.15), S(420)};
}

template <class S>
Observed frame_state(const LocalFrame<S>& f) {
  Observed o;
  put(o, f.reference().latitude, f.reference().longitude, f.reference().altitude, f.initialized() ? 1.0 : 0.0);
  return o;
}

template <class S>
RowResult frame_set_reference_row() {
  struct T {
    LocalFrame<S> f{};
  };
  struct A {
    Geodetic<S> ref{S(0.83), S(0.16), S(400)};
  };
  return Row<T, A>("guidance", "LocalFrame::set_reference", "guidance/geodetic.hpp",
                   [](T& t) { (void)t.f.set_reference(reference<S>()); }, A{},
                   [](T& t, const A& a) { return t.f.set_reference(a.ref); })
      .observe([](const T& t) { return frame_state(t.f); })
      .nonfinite({[](A& a, double v) { a.ref.latitude = S(v); }, [](A& a, double v) { a.ref.longitude = S(v); },
                  [](A& a, double v) { a.ref.altitude = S(v); }})
      .run();
}

template <class S>
RowResult frame_to_ned_row() {
  struct T {
    LocalFrame<S> f{};
    Vector3<S> ned = Vector3<S>::Zero();
  };
  struct A {
    Geodetic<S> g{S(0.8201), S(0.1502), S(440)};
  };
  return Row<T, A>("guidance", "LocalFrame::to_ned", "guidance/geodetic.hpp",
                   [](T& t) { (void)t.f.set_reference(reference<S>()); }, A{},
                   [](T& t, const A& a) { return t.f.to_ned(a.g, t.ned); })
      .observe([](const T& t) {
        Observed o = frame_state(t.f);
        put(o, t.ned);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.g.latitude = S(v); }, [](A& a, double v) { a.g.longitude = S(v); },
                  [](A& a, double v) { a.g.altitude = S(v); }})
      .run();
}

template <class S>
RowResult frame_to_geodetic_row() {
  struct T {
    LocalFrame<S> f{};
    Geodetic<S> g{};
  };
  struct A {
    Vector3<S> ned = Vector3<S>(S(600), S(-300), S(-20));
  };
  return Row<T, A>("guidance", "LocalFrame::to_geodetic", "guidance/geodetic.hpp",
                   [](T& t) { (void)t.f.set_reference(reference<S>()); }, A{},
                   [](T& t, const A& a) { return t.f.to_geodetic(a.ned, t.g); })
      .observe([](const T& t) {
        Observed o = frame_state(t.f);
        put(o, t.g.latitude, t.g.longitude, t.g.altitude);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.ned(0) = S(v); }, [](A& a, double v) { a.ned(2) = S(v); }})
      .run();
}

// ---- L1

template <class S>
Observed l1_out(const L1Output<S>& o, S integrator) {
  Observed v;
  put(v, o.lateral_accel, o.eta, o.l1_distance, o.cross_track, o.orbit_captured ? 1.0 : 0.0, integrator);
  return v;
}

template <class S>
RowResult l1_set_params_row() {
  struct T {
    L1Guidance<S> g{};
  };
  struct A {
    typename L1Guidance<S>::Params p{};
  };
  return Row<T, A>("guidance", "L1Guidance::set_params", "guidance/l1_guidance.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.g.set_params(a.p); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.g.params().period, t.g.params().damping, t.g.integrator());
        return o;
      })
      .bad(c_params, [](A& a) { a.p.period = S(0); })
      .bad(c_params, [](A& a) { a.p.damping = S(3); })
      .bad(c_params, [](A& a) { a.p.max_dt = std::numeric_limits<S>::quiet_NaN(); })
      .run();
}

template <class S>
RowResult l1_line_row() {
  struct T {
    L1Guidance<S> g{};
    L1Output<S> out{};
  };
  struct A {
    Vector2<S> p = Vector2<S>(S(100), S(40));
    Vector2<S> v = Vector2<S>(S(17), S(2));
    LinePath<S> line = good_line<S>();
    S dt = S(0.1);
  };
  return Row<T, A>("guidance", "L1Guidance::update_line", "guidance/l1_guidance.hpp",
                   [](T& t) {
                     // A few steps near the line so that the cross-track integrator holds a value.
                     for (int i = 0; i < 5; ++i)
                       (void)t.g.update_line(Vector2<S>(S(100), S(20)), Vector2<S>(S(17), S(3)), good_line<S>(), S(0.1),
                                             t.out);
                   },
                   A{}, [](T& t, const A& a) { return t.g.update_line(a.p, a.v, a.line, a.dt, t.out); })
      .observe([](const T& t) { return l1_out(t.out, t.g.integrator()); })
      .nonfinite({[](A& a, double v) { a.p(0) = S(v); }, [](A& a, double v) { a.v(1) = S(v); },
                  [](A& a, double v) { a.line.b(1) = S(v); }, [](A& a, double v) { a.dt = S(v); }})
      .dt([](A& a, double v) { a.dt = S(v); }, accept, reject)
      .bad(c_samewp, [](A& a) { a.line.b = a.line.a; })
      .run();
}

template <class S>
RowResult l1_orbit_row() {
  struct T {
    L1Guidance<S> g{};
    L1Output<S> out{};
  };
  struct A {
    Vector2<S> p = Vector2<S>(S(10), S(40));
    Vector2<S> v = Vector2<S>(S(0), S(17));
    OrbitPath<S> orbit = good_orbit<S>();
    S dt = S(0.1);
  };
  return Row<T, A>("guidance", "L1Guidance::update_orbit", "guidance/l1_guidance.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.g.update_orbit(a.p, a.v, a.orbit, a.dt, t.out); })
      .observe([](const T& t) { return l1_out(t.out, t.g.integrator()); })
      .nonfinite({[](A& a, double v) { a.p(1) = S(v); }, [](A& a, double v) { a.v(0) = S(v); },
                  [](A& a, double v) { a.orbit.radius = S(v); }, [](A& a, double v) { a.dt = S(v); }})
      .dt([](A& a, double v) { a.dt = S(v); }, accept, reject)
      .bad(c_params, [](A& a) { a.orbit.radius = S(-5); })
      .run();
}

// ---- Vector field

template <class S>
Observed vf_out(const VectorFieldOutput<S>& o) {
  Observed v;
  put(v, o.course_command, o.course_rate, o.heading_rate, o.heading_command, o.crab, o.ground_speed, o.cross_track,
      o.feasible ? 1.0 : 0.0);
  return v;
}

template <class S>
RowResult vf_set_params_row() {
  struct T {
    VectorFieldGuidance<S> g{};
  };
  struct A {
    typename VectorFieldGuidance<S>::Params p{};
  };
  return Row<T, A>("guidance", "VectorFieldGuidance::set_params", "guidance/vector_field.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.g.set_params(a.p); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.g.params().course_inf, t.g.params().k_line, t.g.params().k_orbit);
        return o;
      })
      .bad(c_params, [](A& a) { a.p.course_inf = S(2); })
      .bad(c_params, [](A& a) { a.p.k_line = S(0); })
      .bad(c_params, [](A& a) { a.p.k_orbit = std::numeric_limits<S>::infinity(); })
      .run();
}

template <class S, bool Orbit>
RowResult vf_update_row() {
  struct T {
    VectorFieldGuidance<S> g{};
    VectorFieldOutput<S> out{};
  };
  struct A {
    Vector2<S> p = Orbit ? Vector2<S>(S(10), S(40)) : Vector2<S>(S(100), S(40));
    Vector2<S> v = Vector2<S>(S(17), S(2));
    LinePath<S> line = good_line<S>();
    OrbitPath<S> orbit = good_orbit<S>();
    S airspeed = S(17);
    Vector2<S> wind = Vector2<S>(S(3), S(-2));
  };
  Row<T, A> row("guidance", Orbit ? "VectorFieldGuidance::update_orbit" : "VectorFieldGuidance::update_line",
                "guidance/vector_field.hpp", [](T&) {}, A{}, [](T& t, const A& a) {
                  return Orbit ? t.g.update_orbit(a.p, a.v, a.orbit, a.airspeed, a.wind, t.out)
                               : t.g.update_line(a.p, a.v, a.line, a.airspeed, a.wind, t.out);
                });
  row.observe([](const T& t) { return vf_out(t.out); })
      .nonfinite({[](A& a, double v) { a.p(0) = S(v); }, [](A& a, double v) { a.v(1) = S(v); },
                  [](A& a, double v) { a.airspeed = S(v); }, [](A& a, double v) { a.wind(0) = S(v); },
                  [](A& a, double v) {
                    a.line.a(1) = S(v);
                    a.orbit.center(1) = S(v);
                  }})
      // A 200 m/s airspeed is a valid (if fast) input to the course-to-heading mapping.
      .airspeed([](A& a, double v) { a.airspeed = S(v); }, reject, reject, accept);
  if (Orbit) {
    row.bad(c_params, [](A& a) { a.orbit.direction = 2; });
  } else {
    row.bad(c_samewp, [](A& a) { a.line.b = a.line.a; });
  }
  return row.run();
}
template <class S>
RowResult vf_line() {
  return vf_update_row<S, false>();
}
template <class S>
RowResult vf_orbit() {
  return vf_update_row<S, true>();
}

// ---- NPFG (guidance/npfg.hpp)

template <class S>
Observed npfg_out(const NpfgOutput<S>& o) {
  Observed v;
  put(v, o.course.bearing, o.heading.air_direction, o.heading.airspeed_reference, o.heading.min_airspeed,
      o.lateral_accel, o.roll_setpoint, o.heading.feasible ? 1.0 : 0.0);
  return v;
}

template <class S>
RowResult npfg_set_params_row() {
  struct T {
    Npfg<S> g{};
  };
  struct A {
    typename Npfg<S>::Params p{};
  };
  return Row<T, A>("guidance", "Npfg::set_params", "guidance/npfg.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.g.set_params(a.p); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.g.params().period, t.g.params().damping, t.g.params().airspeed_nominal);
        return o;
      })
      .bad(c_params, [](A& a) { a.p.period = S(-1); })
      .bad(c_params, [](A& a) { a.p.damping = S(1.5); })
      .bad(c_params, [](A& a) { a.p.airspeed_max = S(10); })
      .bad(c_params, [](A& a) { a.p.airspeed_buffer = std::numeric_limits<S>::quiet_NaN(); })
      .run();
}

template <class S>
RowResult npfg_guide_row() {
  struct T {
    Npfg<S> g{};
    NpfgCourse<S> out{};
  };
  struct A {
    PathPoint<S> pp = [] {
      PathPoint<S> q;
      q.tangent = Vector2<S>(S(0.98), S(0.19866933));
      q.cross_track = S(12);
      q.curvature = S(0);
      return q;
    }();
    Vector2<S> vg = Vector2<S>(S(17), S(2));
    Vector2<S> wind = Vector2<S>(S(3), S(-2));
  };
  return Row<T, A>("guidance", "Npfg::guide", "guidance/npfg.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.g.guide(a.pp, a.vg, a.wind, t.out); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.out.bearing);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.pp.cross_track = S(v); }, [](A& a, double v) { a.pp.tangent(0) = S(v); },
                  [](A& a, double v) { a.pp.curvature = S(v); }, [](A& a, double v) { a.vg(0) = S(v); },
                  [](A& a, double v) { a.wind(1) = S(v); }})
      .run();
}

template <class S>
RowResult npfg_course_to_heading_row() {
  struct T {
    Npfg<S> g{};
    NpfgHeading<S> out{};
  };
  struct A {
    S course = S(0.4);
    Vector2<S> wind = Vector2<S>(S(3), S(-2));
  };
  return Row<T, A>("guidance", "Npfg::course_to_heading", "guidance/npfg.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.g.course_to_heading(a.course, a.wind, t.out); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.out.air_direction, t.out.airspeed_reference, t.out.min_airspeed, t.out.feasible ? 1.0 : 0.0);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.course = S(v); }, [](A& a, double v) { a.wind(0) = S(v); }})
      .run();
}

template <class S>
RowResult npfg_heading_to_accel_row() {
  struct T {
    Npfg<S> g{};
    S accel{0};
  };
  struct A {
    S cmd = S(0.4);
    S heading = S(0.2);
    S speed = S(17);
    S period = S(10);
  };
  return Row<T, A>("guidance", "Npfg::heading_to_lateral_accel", "guidance/npfg.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.g.heading_to_lateral_accel(a.cmd, a.heading, a.speed, a.period, t.accel); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.accel);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.cmd = S(v); }, [](A& a, double v) { a.heading = S(v); },
                  [](A& a, double v) { a.speed = S(v); }, [](A& a, double v) { a.period = S(v); }})
      .airspeed([](A& a, double v) { a.speed = S(v); }, reject, reject, accept)
      .bad(c_params, [](A& a) { a.period = S(0); })
      .run();
}

template <class S, bool Orbit>
RowResult npfg_update_row() {
  struct T {
    Npfg<S> g{};
    NpfgOutput<S> out{};
  };
  struct A {
    Vector2<S> p = Orbit ? Vector2<S>(S(10), S(40)) : Vector2<S>(S(100), S(40));
    Vector2<S> vg = Vector2<S>(S(17), S(2));
    LinePath<S> line = good_line<S>();
    OrbitPath<S> orbit = good_orbit<S>();
    Vector2<S> wind = Vector2<S>(S(3), S(-2));
  };
  Row<T, A> row("guidance", Orbit ? "Npfg::update_orbit" : "Npfg::update_line", "guidance/npfg.hpp", [](T&) {}, A{},
                [](T& t, const A& a) {
                  return Orbit ? t.g.update_orbit(a.p, a.vg, a.wind, a.orbit, t.out)
                               : t.g.update_line(a.p, a.vg, a.wind, a.line, t.out);
                });
  row.observe([](const T& t) { return npfg_out(t.out); })
      .nonfinite({[](A& a, double v) { a.p(1) = S(v); }, [](A& a, double v) { a.vg(0) = S(v); },
                  [](A& a, double v) { a.wind(1) = S(v); },
                  [](A& a, double v) {
                    a.line.b(0) = S(v);
                    a.orbit.radius = S(v);
                  }});
  if (Orbit) {
    row.bad(c_params, [](A& a) { a.orbit.radius = S(0); });
  } else {
    row.bad(c_samewp, [](A& a) { a.line.b = a.line.a; });
  }
  return row.run();
}
template <class S>
RowResult npfg_line() {
  return npfg_update_row<S, false>();
}
template <class S>
RowResult npfg_orbit() {
  return npfg_update_row<S, true>();
}

}  // namespace

void add_guidance_rows(Table& t) {
  RB_BOTH(t, min_turn_radius_row);
  RB_BOTH(t, line_evaluate_row);
  RB_BOTH(t, orbit_evaluate_row);
  RB_BOTH(t, route_set_params_row);
  RB_BOTH(t, route_add_row);
  RB_BOTH(t, route_update_row);
  RB_BOTH(t, route_active_leg_row);
  RB_BOTH(t, plan_survey_row);
  RB_BOTH(t, plan_survey_rectangle_row);
  RB_BOTH(t, frame_set_reference_row);
  RB_BOTH(t, frame_to_ned_row);
  RB_BOTH(t, frame_to_geodetic_row);
  RB_BOTH(t, l1_set_params_row);
  RB_BOTH(t, l1_line_row);
  RB_BOTH(t, l1_orbit_row);
  RB_BOTH(t, vf_set_params_row);
  RB_BOTH(t, vf_line);
  RB_BOTH(t, vf_orbit);
  RB_BOTH(t, npfg_set_params_row);
  RB_BOTH(t, npfg_guide_row);
  RB_BOTH(t, npfg_course_to_heading_row);
  RB_BOTH(t, npfg_heading_to_accel_row);
  RB_BOTH(t, npfg_line);
  RB_BOTH(t, npfg_orbit);
}

}  // namespace rb
