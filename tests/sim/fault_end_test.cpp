// Sensors: faults with an end time (a Pitot blockage that clears, a GNSS position glitch that
// goes away, a temporary heading-bias step), the default of a fault that persists, and the
// end times in Params::valid(). Expected readings by hand from the ideal sensors.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/sim/sensors.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;
using sim::Sensors;
using sim::TimeUs;

namespace {

template <class S>
sim::AircraftState<S> straight_at(double t) {
  // North at 16 m/s, yaw 0, level, accelerating 0.5 m/s^2 through the air (so a frozen Pitot
  // cannot follow it).
  sim::AircraftState<S> x;
  x.position = Vector3<S>(S(16 * t), S(0), S(-100));
  x.ground_velocity = Vector3<S>(S(16), S(0), S(0));
  x.airspeed = S(16 + 0.5 * t);
  x.attitude = Euler<S>{S(0), S(0), S(0)};
  return x;
}

}  // namespace

TEMPLATE_TEST_CASE("faults with an end time clear at it; without one they persist", "[sim][sensors]", float, double) {
  using S = TestType;
  for (const bool clears : {true, false}) {
    auto p = Sensors<S>::Params::ideal();
    p.faults.pitot = sim::PitotFault::frozen;
    p.faults.pitot_start = S(2);
    p.faults.gnss_jump = true;
    p.faults.gnss_jump_start = S(3);
    p.faults.gnss_jump_offset = Vector3<S>(S(0), S(50), S(0));
    p.faults.heading_step = true;
    p.faults.heading_step_start = S(1);
    p.faults.heading_step_size = deg_to_rad(S(10));
    if (clears) {
      p.faults.pitot_end = S(5);
      p.faults.gnss_jump_end = S(6);
      p.faults.heading_step_end = S(4);
    }
    Sensors<S> sens;
    REQUIRE(sens.configure(p) == Status::ok);
    sens.reset(1u, 0);
    int checked_pitot = 0, checked_gnss = 0;
    for (int i = 0; i <= 500; ++i) {
      const TimeUs t = TimeUs(i) * 20000;
      const double ts = double(t) * 1e-6;
      REQUIRE_NO_ALLOCATION({ REQUIRE(sens.update(t, straight_at<S>(ts)) == Status::ok); });
      const auto r = sens.take();
      INFO("t " << ts << (clears ? " (clears)" : " (persists)"));
      const bool heading_on = ts >= 1 && (!clears || ts < 4);
      REQUIRE(double(r.attitude.attitude.yaw) == Approx(heading_on ? deg_to_rad(10.0) : 0.0).margin(1e-6));
      if (r.airspeed.fresh) {
        const bool frozen = ts >= 2 && (!clears || ts < 5);
        // Frozen at the reading of t = 2 s (16 + 1 m/s), else the true airspeed.
        REQUIRE(double(r.airspeed.true_airspeed) == Approx(frozen ? 17.0 : 16 + 0.5 * ts).epsilon(1e-5));
        ++checked_pitot;
      }
      if (r.gnss.fresh) {
        const double tv = double(r.gnss.time_of_validity) * 1e-6;
        const bool jumped = tv >= 3 && (!clears || tv < 6);
        REQUIRE(double(r.gnss.position(1)) == Approx(jumped ? 50.0 : 0.0).margin(1e-3));
        ++checked_gnss;
      }
    }
    CHECK(checked_pitot == 201);  // 20 Hz over 10 s, both ends
    CHECK(checked_gnss == 51);    // 5 Hz, no latency in the ideal sensors
  }
}

TEMPLATE_TEST_CASE("fault end times must be finite", "[sim][sensors]", float, double) {
  using S = TestType;
  Sensors<S> sens;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  for (int which = 0; which < 3; ++which) {
    auto p = Sensors<S>::Params::ideal();
    (which == 0 ? p.faults.pitot_end : which == 1 ? p.faults.gnss_jump_end : p.faults.heading_step_end) = nan;
    CHECK_FALSE(p.valid());
    CHECK(sens.configure(p) == Status::invalid_params);
  }
  // An end before the start means "persists" (the default 0), and is valid.
  auto p = Sensors<S>::Params::ideal();
  p.faults.pitot_start = S(10);
  p.faults.pitot_end = S(5);
  CHECK(p.valid());
}
