// Synthetic readings for the step-only firmware: a level 150 m orbit at 16 m/s in a steady
// (3, -2) m/s wind, GNSS fixes at 5 Hz, ideal sensors.
#pragma once

#include <cmath>

#include "leeway/autopilot/autopilot.hpp"

namespace leeway::mcu {

class SyntheticFlight {
 public:
  AutopilotReadings<float> next() noexcept {
    const float dt = 0.1f, airspeed = 16.0f, radius = 150.0f;
    heading_ = wrap_pi(heading_ + airspeed / radius * dt);
    const Vector2<float> vg = ground_velocity(heading_, airspeed, wind_);
    position_ += dt * vg;
    AutopilotReadings<float> in;
    in.attitude = Euler<float>{std::atan(airspeed * airspeed / (radius * gravity<float>)), 0.0f, heading_};
    in.attitude_valid = true;
    in.gnss_position << position_, -100.0f;
    in.gnss_velocity << vg, 0.0f;
    in.gnss_valid = true;
    in.gnss_fresh = (k_++ % 2) == 0;
    in.airspeed = airspeed;
    in.airspeed_valid = true;
    in.baro_altitude = 100.0f;
    in.baro_valid = true;
    return in;
  }
  const Vector2<float>& wind() const noexcept { return wind_; }

 private:
  Vector2<float> wind_{3.0f, -2.0f};
  Vector2<float> position_{Vector2<float>::Zero()};
  float heading_{0.0f};
  int k_{0};
};

}  // namespace leeway::mcu
