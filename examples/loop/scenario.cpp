#include "scenario.hpp"

#include <cmath>
#include <stdexcept>

#include "leeway/core/angles.hpp"

namespace leeway::loop {
namespace {

// The paper's use case: an aerial-photography survey of a 1000 m x 480 m rectangle, lines
// north-south 80 m apart (7 lines), at 100 m, turn-arounds for a 16 m/s aircraft banked 25 deg
// (the survey planner's radius; the aircraft's bank limit is 35 deg). The aircraft starts 150 m
// before the first line, on its extension.
Scenario base(const std::string& name, const std::string& description) {
  Scenario s;
  s.name = name;
  s.description = description;
  s.plant.aircraft = sim::FixedWing<double>::Params::ultralight();
  s.plant.sensors = sim::Sensors<double>::Params{};
  s.airspeed = 16;
  s.altitude = 100;
  SurveyParams<double> sp;
  sp.line_spacing = 80;
  sp.line_heading = 0;
  sp.ground_speed = 20;  // plan turns for a ground speed up to 20 m/s (tail wind)
  sp.bank_limit = deg_to_rad(25.0);
  sp.overshoot = 0;
  Mission m;
  if (plan_survey_rectangle<double, kMaxSegments>(Vector2<double>(0, 0), 1000, 480, sp, m) != Status::ok) {
    throw std::logic_error("survey plan failed for scenario " + name);
  }
  s.mission = m;
  double length = 0;
  for (int i = 0; i < m.count; ++i) length += m.segments[i].length();
  s.duration = 1.6 * length / s.airspeed + 120;
  return s;
}

void light_turbulence(Scenario& s) {
  s.plant.wind.turbulence = sim::DrydenTurbulence<double>::Params::of(sim::Turbulence::light);
}

}  // namespace

const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> names{"gentle",      "strong",         "crosswind", "excess",
                                              "pitot-blocked", "gnss-outage", "biased-sensors", "no-pitot"};
  return names;
}

Scenario make_scenario(const std::string& name) {
  if (name == "gentle") {
    // The paper's flight-test conditions as we model them: 4 m/s toward 60 deg, the direction
    // a random walk of 0.01 rad/sqrt(s) (sigma 14 deg after 10 min), the speed one of
    // 0.03 m/s/sqrt(s) (sigma 0.7 m/s after 10 min), light Dryden turbulence (W20 = 15 kt).
    Scenario s = base(name, "ultralight survey at 100 m, 4 m/s wind turning slowly, light turbulence");
    s.plant.wind.direction = deg_to_rad(60.0);
    s.plant.wind.speed = 4;
    s.plant.wind.direction_walk = 0.01;
    s.plant.wind.speed_walk = 0.03;
    light_turbulence(s);
    return s;
  }
  if (name == "strong") {
    // The paper's "strong changes of wind": 5 m/s toward 90 deg, rising to 10 m/s over 60 s
    // from t = 150 s, turning by 90 deg over 120 s from t = 300 s; moderate turbulence.
    Scenario s = base(name, "wind 5 -> 10 m/s and turning 90 deg in ramps, moderate turbulence");
    s.plant.wind.direction = deg_to_rad(90.0);
    s.plant.wind.speed = 5;
    s.plant.wind.ramp_count = 2;
    s.plant.wind.ramps[0] = sim::WindRamp<double>{150, 60, 0, 5, 0};
    s.plant.wind.ramps[1] = sim::WindRamp<double>{300, 120, deg_to_rad(90.0), 0, 0};
    s.plant.wind.turbulence = sim::DrydenTurbulence<double>::Params::of(sim::Turbulence::moderate);
    return s;
  }
  if (name == "crosswind") {
    // Wind 0.6 x airspeed = 9.6 m/s across the north-south lines (toward east), light turbulence.
    Scenario s = base(name, "9.6 m/s (0.6 x airspeed) across the survey lines, light turbulence");
    s.plant.wind.direction = deg_to_rad(90.0);
    s.plant.wind.speed = 9.6;
    light_turbulence(s);
    return s;
  }
  if (name == "excess") {
    // Wind above airspeed for a while: 8 m/s toward east, +10 m/s over 60 s from t = 200 s
    // (18 m/s, above the 16 m/s cruise, below the 21 m/s airspeed limit), back down over 60 s
    // from t = 320 s; light turbulence.
    Scenario s = base(name, "wind 8 -> 18 m/s (above the 16 m/s cruise) for two minutes, light turbulence");
    s.plant.wind.direction = deg_to_rad(90.0);
    s.plant.wind.speed = 8;
    s.plant.wind.ramp_count = 2;
    s.plant.wind.ramps[0] = sim::WindRamp<double>{200, 60, 0, 10, 0};
    s.plant.wind.ramps[1] = sim::WindRamp<double>{320, 60, 0, -10, 0};
    light_turbulence(s);
    return s;
  }
  if (name == "pitot-blocked") {
    // gentle, and the Pitot blocks at t = 200 s and its reading drifts to zero (time constant 20 s).
    Scenario s = make_scenario("gentle");
    s.name = name;
    s.description = "gentle, and the Pitot blocks at 200 s, its reading drifting to zero (tau 20 s)";
    s.plant.sensors.faults.pitot = sim::PitotFault::drift_to_zero;
    s.plant.sensors.faults.pitot_start = 200;
    s.plant.sensors.faults.pitot_decay_time = 20;
    return s;
  }
  if (name == "gnss-outage") {
    // gentle, and no GNSS fix from t = 240 s to t = 270 s (30 s, on a survey line).
    Scenario s = make_scenario("gentle");
    s.name = name;
    s.description = "gentle, and a 30 s GNSS outage from 240 s";
    s.plant.sensors.faults.gnss_outage = true;
    s.plant.sensors.faults.gnss_outage_start = 240;
    s.plant.sensors.faults.gnss_outage_end = 270;
    return s;
  }
  if (name == "biased-sensors") {
    // gentle, with the non-zero-mean errors the paper says Kalman filters cope with badly: a
    // 5 deg heading bias (magnetometer) and a 10% airspeed scale error (Pitot installation).
    Scenario s = make_scenario("gentle");
    s.name = name;
    s.description = "gentle, with a 5 deg heading bias and a 10% airspeed scale error";
    s.plant.sensors.attitude.yaw_bias = deg_to_rad(5.0);
    s.plant.sensors.pitot.scale_error = 0.10;
    return s;
  }
  if (name == "no-pitot") {
    // gentle, flown by an aircraft without an airspeed sensor (GNSS, attitude, baro only).
    Scenario s = make_scenario("gentle");
    s.name = name;
    s.description = "gentle, with no airspeed sensor on board";
    s.has_pitot = false;
    return s;
  }
  throw std::invalid_argument("unknown scenario '" + name + "'");
}

}  // namespace leeway::loop
