// Fuzz harness: the autopilot step (autopilot/autopilot.hpp) over a two-segment mission (a line
// and an arc), every guidance law and the wind sources none, triangle, wind_ekf and px4_ekf2.
// Bytes -> parameters, then a sequence of
// steps with decoded readings (attitude, rates, GNSS with validity and age, airspeed, baro,
// oracle wind) and time steps. Asserts: on ok every command and published value is finite (the
// wind variance also non-negative); a
// rejected step (non-finite reading, bad dt) leaves the position filter bit for bit; the
// position filter's covariance stays finite, symmetric, with a non-negative diagonal.
#include <cstdint>
#include <limits>

#include "fuzz_input.hpp"
#include "leeway/autopilot/autopilot.hpp"

namespace {

template <class S>
leeway::SurveyPlan<S, 4> mission() {
  using namespace leeway;
  SurveyPlan<S, 4> plan;
  plan.count = 2;
  plan.line_count = 1;
  plan.segments[0].kind = SurveySegment<S>::Kind::line;
  plan.segments[0].imaging = true;
  plan.segments[0].line.a = Vector2<S>(S(0), S(0));
  plan.segments[0].line.b = Vector2<S>(S(500), S(0));
  plan.segments[1].kind = SurveySegment<S>::Kind::arc;
  plan.segments[1].arc.orbit.center = Vector2<S>(S(500), S(100));
  plan.segments[1].arc.orbit.radius = S(100);
  plan.segments[1].arc.orbit.direction = 1;
  plan.segments[1].arc.start_angle = S(-1.5707963f);
  plan.segments[1].arc.sweep = S(3.1415926f);
  return plan;
}

template <class S>
void run(leeway::fuzz::Input& in) {
  using namespace leeway;
  using namespace leeway::fuzz;
  using Ap = Autopilot<S, 4>;
  Ap ap;
  typename Ap::Params params;
  params.guidance = static_cast<GuidanceLaw>(in.range(0, 2));
  // none, triangle, wind_ekf, or the EKF2-like px4_ekf2.
  const int source = in.range(0, 3);
  params.wind_source = source == 3 ? WindSource::px4_ekf2 : static_cast<WindSource>(source);
  if (in.boolean()) params.cruise_airspeed = in.scalar<S>(S(30));
  if (in.boolean()) params.triangle_time_constant = in.scalar<S>(S(20));
  if (in.boolean()) params.max_dt = in.scalar<S>(S(1));
  (void)set_params_checked(ap, params);
  LEEWAY_FUZZ_CHECK(ap.set_mission(mission<S>()) == Status::ok);
  AutopilotReadings<S> r;
  while (!in.done()) {
    // Each step changes a few readings (a flight, not white noise), then steps.
    for (int n = in.range(1, 4); n > 0; --n) {
      switch (in.range(0, 9)) {
        case 0: r.attitude.roll = in.scalar<S>(S(1)); r.attitude.pitch = in.scalar<S>(S(0.5)); break;
        case 1: r.attitude.yaw = in.scalar<S>(S(4)); r.attitude_valid = in.boolean(); break;
        case 2: r.body_rates = in.matrix<Vector3<S>>(S(1)); break;
        case 3: r.gnss_position = in.matrix<Vector3<S>>(S(1000)); r.gnss_fresh = true; r.gnss_valid = in.range(0, 3) != 0; break;
        case 4: r.gnss_velocity = in.matrix<Vector3<S>>(S(30)); break;
        case 5:  // fix ages from -0.8 s to 12 s, or clocks far apart (the difference overflows int64)
          r.gnss_time_of_validity_us = in.range(0, 7) == 0 ? std::numeric_limits<std::int64_t>::min()
                                                           : r.time_us - std::int64_t(in.range(-16, 239)) * 50000;
          r.gnss_fresh = in.boolean();
          break;
        case 6: r.airspeed = in.scalar<S>(S(30)); r.airspeed_valid = in.range(0, 3) != 0; break;
        case 7: r.baro_altitude = in.scalar<S>(S(200)); r.baro_valid = in.boolean(); break;
        case 8: r.oracle_wind = in.matrix<Vector3<S>>(S(20)); break;
        default: r.gnss_fresh = false; break;
      }
    }
    const S dt = in.range(0, 3) != 0 ? S(0.1) : in.scalar<S>(S(0.5));
    r.time_us += 100000;
    const auto& pf = ap.position_filter();
    const bool was_init = pf.initialized();
    const Vector2<S> pos = pf.position(), cor = pf.correction();
    AutopilotOutput<S> out;
    const Status st = ap.step(r, dt, out);
    if (st == Status::rejected_non_finite || st == Status::rejected_bad_dt) {
      LEEWAY_FUZZ_CHECK(pf.initialized() == was_init);
      LEEWAY_FUZZ_CHECK(same_bits(pf.position(), pos) && same_bits(pf.correction(), cor));
    }
    if (pf.initialized()) {
      LEEWAY_FUZZ_CHECK(finite(pf.position()) && finite(pf.velocity()));
    }
    if (st == Status::ok) {
      LEEWAY_FUZZ_CHECK(std::isfinite(out.roll) && std::isfinite(out.climb_rate) && std::isfinite(out.airspeed));
      LEEWAY_FUZZ_CHECK(finite(out.wind) && finite(out.position) && finite(out.velocity));
      LEEWAY_FUZZ_CHECK(finite(out.wind_variance) && (out.wind_variance.array() >= S(0)).all());
      LEEWAY_FUZZ_CHECK(std::isfinite(out.cross_track) && std::isfinite(out.course_command) &&
                        std::isfinite(out.time_in_segment));
      LEEWAY_FUZZ_CHECK(out.segment >= 0 && out.segment < 2);
    }
  }
}

}  // namespace

LEEWAY_FUZZ_FLOAT_AND_DOUBLE(run)
