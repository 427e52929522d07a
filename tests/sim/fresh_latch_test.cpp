// The `fresh` latch of the sensor readings: a sample stays fresh from the update that brought it
// until the consumer takes the readings, so a 10 Hz consumer of a 50 Hz plant sees every GNSS
// fix exactly once; an outage clears it.
#include <catch2/catch.hpp>

#include "leeway/sim.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;
using sim::Plant;
using sim::TimeUs;

namespace {

template <class S>
Plant<S> started_plant(S gnss_rate_hz) {
  typename Plant<S>::Params p;
  p.wind.speed = S(4);
  p.sensors.gnss.rate_hz = gnss_rate_hz;
  Plant<S> plant;
  REQUIRE(plant.configure(p) == Status::ok);
  typename Plant<S>::Start start;
  start.position = Vector3<S>(S(0), S(0), S(-100));
  start.airspeed = S(16);
  REQUIRE(plant.reset(start, 3u) == Status::ok);
  return plant;
}

}  // namespace

TEMPLATE_TEST_CASE("a GNSS fix stays fresh over five plant steps until one take clears it", "[sim][sensors]", float,
                   double) {
  using S = TestType;
  Plant<S> plant = started_plant<S>(S(5));  // a fix every 10 plant steps of 20 ms
  const typename Plant<S>::Command cmd{S(0), S(0), S(16)};
  // Step until a fix arrives (the first one after the 0.11 s latency).
  int steps = 0;
  while (!plant.readings().gnss.fresh) {
    REQUIRE(plant.step(cmd, S(0.02f)) == Status::ok);
    REQUIRE(++steps < 20);
  }
  const TimeUs fix_time = plant.readings().gnss.time_of_validity;
  // Five more plant steps without a take, none of which brings the next fix: still fresh.
  for (int i = 0; i < 5; ++i) {
    REQUIRE(plant.step(cmd, S(0.02f)) == Status::ok);
    REQUIRE(plant.readings().gnss.time_of_validity == fix_time);  // no newer fix in between
    CHECK(plant.readings().gnss.fresh);
  }
  // One take reports it fresh and clears it; a second take reports it no longer fresh.
  sim::SensorReadings<S> taken;
  REQUIRE_NO_ALLOCATION({ taken = plant.take_readings(); });
  CHECK(taken.gnss.fresh);
  CHECK(taken.gnss.valid);
  CHECK(taken.gnss.time_of_validity == fix_time);
  CHECK_FALSE(plant.readings().gnss.fresh);
  CHECK(plant.readings().gnss.valid);  // the fix is still there, only no longer new
  CHECK_FALSE(plant.take_readings().gnss.fresh);
  // The other sensors latch the same way (all of them sampled within five steps of 20 ms).
  CHECK(taken.airspeed.fresh);
  CHECK(taken.attitude.fresh);
  CHECK(taken.baro.fresh);
  CHECK_FALSE(plant.readings().airspeed.fresh);
  CHECK_FALSE(plant.readings().attitude.fresh);
  CHECK_FALSE(plant.readings().baro.fresh);
}

TEMPLATE_TEST_CASE("a 10 Hz consumer of the 50 Hz plant takes every GNSS fix exactly once", "[sim][sensors]", float,
                   double) {
  using S = TestType;
  // 10 Hz GNSS: one fix in every window of five plant steps, released on any of them. Reading
  // readings().gnss.fresh without the latch saw only the fixes released on the last step of a
  // window.
  Plant<S> plant = started_plant<S>(S(10));
  const typename Plant<S>::Command cmd{S(0), S(0), S(16)};
  int fresh_takes = 0;
  TimeUs last_fix = -1;
  bool in_order = true;
  for (int k = 0; k < 200; ++k) {  // 20 s
    const sim::SensorReadings<S> r = plant.take_readings();
    if (r.gnss.fresh) {
      ++fresh_takes;
      // Each fix is one sampling period (100 ms) after the previous one: none lost, none twice.
      in_order &= last_fix < 0 || r.gnss.time_of_validity - last_fix == 100000;
      last_fix = r.gnss.time_of_validity;
    }
    for (int i = 0; i < 5; ++i) REQUIRE(plant.step(cmd, S(0.02f)) == Status::ok);
  }
  CHECK(in_order);
  // Fixes sampled at 0, 0.1, ..., released 0.12 s later (the 20 ms grid): the takes at
  // 0.2 .. 19.9 s see those of 0 .. 19.7 s, 198 fixes.
  CHECK(fresh_takes == 198);
}

TEMPLATE_TEST_CASE("a GNSS outage clears the latched fix", "[sim][sensors]", float, double) {
  using S = TestType;
  auto p = sim::Sensors<S>::Params::ideal();
  p.gnss.latency = S(0.11f);
  p.faults.gnss_outage = true;
  p.faults.gnss_outage_start = S(1.05f);
  p.faults.gnss_outage_end = S(2);
  sim::Sensors<S> sens;
  REQUIRE(sens.configure(p) == Status::ok);
  sens.reset(1u, 0);
  sim::AircraftState<S> x;
  x.airspeed = S(16);
  // 5 Hz fixes are released 0.12 s after sampling: at 0.72, 0.92, 1.12 s ... Step to 1.0 s,
  // then into the outage (from 1.06 s on the 20 ms grid), never taking.
  for (int i = 0; i <= 50; ++i) REQUIRE(sens.update(TimeUs(i) * 20000, x) == Status::ok);
  REQUIRE(sens.readings().gnss.fresh);  // the fix released at 0.92 s, not taken
  for (int i = 51; i <= 60; ++i) REQUIRE(sens.update(TimeUs(i) * 20000, x) == Status::ok);
  CHECK_FALSE(sens.readings().gnss.valid);
  CHECK_FALSE(sens.readings().gnss.fresh);
  CHECK_FALSE(sens.take().gnss.fresh);
}
