// Fuzz harness: Npfg (guidance/npfg.hpp): the three stages on their own and the full step on
// lines, orbits and raw path points, with and without a valid wind. Bytes -> parameters
// (invalid ones refused), then decoded calls (tangents and bearings are unit vectors, as the
// paths give them; a non-finite angle makes them non-finite). Asserts: on ok every output is finite, bearing
// and air direction are unit vectors, feasibilities in [0, 1], the roll setpoint within the
// roll limit, the airspeed reference within [nominal, max]; a rejected call leaves the output.
#include "guidance_fuzz.hpp"
#include "leeway/guidance/npfg.hpp"

namespace {

template <class S>
bool unit(const leeway::Vector2<S>& u) {
  return leeway::fuzz::finite(u) && std::abs(u.norm() - S(1)) <= S(1e-3f);
}

template <class S>
leeway::Vector2<S> unit_vector(S angle) {
  return leeway::Vector2<S>(std::cos(angle), std::sin(angle));
}

template <class S>
void check_course(const leeway::NpfgCourse<S>& c) {
  using namespace leeway::fuzz;
  LEEWAY_FUZZ_CHECK(unit(c.bearing));
  LEEWAY_FUZZ_CHECK(std::isfinite(c.lateral_accel_ff) && std::isfinite(c.track_error_bound) &&
                    std::isfinite(c.adapted_period) && std::isfinite(c.look_ahead_angle) &&
                    std::isfinite(c.cross_track));
  LEEWAY_FUZZ_CHECK(c.track_proximity >= S(0) && c.track_proximity <= S(1));
  LEEWAY_FUZZ_CHECK(c.feasibility >= S(0) && c.feasibility <= S(1));
  LEEWAY_FUZZ_CHECK(c.feasibility_on_track >= S(0) && c.feasibility_on_track <= S(1));
}

template <class S>
void check_heading(const leeway::NpfgHeading<S>& h, const typename leeway::Npfg<S>::Params& p) {
  LEEWAY_FUZZ_CHECK(unit(h.air_direction));
  LEEWAY_FUZZ_CHECK(std::isfinite(h.min_airspeed));
  LEEWAY_FUZZ_CHECK(h.airspeed_reference >= p.airspeed_nominal && h.airspeed_reference <= p.airspeed_max);
}

template <class S>
void run(leeway::fuzz::Input& in) {
  using namespace leeway;
  using namespace leeway::fuzz;
  Npfg<S> g;
  while (!in.done()) {
    const int op = in.range(0, 7);
    if (op == 0) {
      typename Npfg<S>::Params p;
      p.period = in.scalar<S>(S(20));
      p.damping = in.scalar<S>(S(1));
      p.roll_time_constant = in.scalar<S>(S(1));
      p.roll_limit = in.scalar<S>(S(1));
      p.period_lower_bound = in.boolean();
      p.period_upper_bound = in.boolean();
      p.period_safety_factor = in.scalar<S>(S(3));
      p.airspeed_nominal = in.scalar<S>(S(30));
      p.airspeed_max = in.scalar<S>(S(40));
      p.min_ground_speed = in.scalar<S>(S(10));
      p.airspeed_buffer = in.scalar<S>(S(3));
      p.gain_period = static_cast<NpfgGainPeriod>(in.range(0, 2));  // 2: invalid, rejected
      (void)set_params_checked(g, p);
      continue;
    }
    const Vector2<S> wind = in.matrix<Vector2<S>>(S(30));
    if (op == 1) {
      NpfgHeading<S> h;
      h.airspeed_reference = S(-1);
      const Status st = in.boolean() ? g.course_to_heading(in.scalar<S>(S(4)), wind, h)
                                     : g.course_to_heading(unit_vector(in.scalar<S>(S(4))), wind, h);
      if (st == Status::ok) {
        check_heading(h, g.params());
      } else {
        LEEWAY_FUZZ_CHECK(h.airspeed_reference == S(-1));
      }
      continue;
    }
    if (op == 2) {
      S accel = S(12345);
      const Status st = g.heading_to_lateral_accel(in.scalar<S>(S(4)), in.scalar<S>(S(4)), in.scalar<S>(S(30)),
                                                   in.scalar<S>(S(20)), accel);
      LEEWAY_FUZZ_CHECK(st == Status::ok ? std::isfinite(accel) : accel == S(12345));
      continue;
    }
    const Vector2<S> p = in.matrix<Vector2<S>>(S(1000));
    const Vector2<S> vg = in.matrix<Vector2<S>>(S(30));
    NpfgOutput<S> out;
    out.roll_setpoint = S(12345);
    Status st;
    if (op == 3) {
      const PathPoint<S> pp = decode_path_point<S>(in);
      NpfgCourse<S> c;
      c.feasibility = S(-1);
      st = g.guide(pp, vg, wind, c);
      if (st == Status::ok) {
        check_course(c);
      } else {
        LEEWAY_FUZZ_CHECK(c.feasibility == S(-1));
      }
      continue;
    }
    if (op == 4) {
      const PathPoint<S> pp = decode_path_point<S>(in);
      st = g.update(pp, vg, wind, out);
    } else if (op == 5 || op == 6) {
      st = g.update_line(p, vg, wind, decode_line<S>(in), out);
    } else {
      st = g.update_orbit(p, vg, wind, decode_orbit<S>(in), out);
    }
    if (st != Status::ok) {
      LEEWAY_FUZZ_CHECK(out.roll_setpoint == S(12345));
      continue;
    }
    check_course(out.course);
    check_heading(out.heading, g.params());
    LEEWAY_FUZZ_CHECK(std::isfinite(out.lateral_accel));
    LEEWAY_FUZZ_CHECK(std::abs(out.roll_setpoint) <= g.params().roll_limit);
  }
}

}  // namespace

LEEWAY_FUZZ_FLOAT_AND_DOUBLE(run)
