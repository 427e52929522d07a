// Test plant for the guidance laws: a kinematic coordinated-turn model with a first-order roll
// lag, in double whatever the guidance precision. State: north, east [m], heading psi, roll phi
// [rad]; airspeed V constant unless set; wind (north, east) blowing toward.
//   n' = V cos psi + w_n,  e' = V sin psi + w_e,  psi' = g tan(phi) / V,  phi' = (phi_c - phi) / tau
// The roll lag is integrated exactly over a step, the rest with the midpoint rule in 4 sub-steps;
// optionally the airspeed follows a command with a first-order lag of 1 s.
// Not the sim layer's plant: a minimal model written for these tests.
#pragma once

#include <cmath>

#include "leeway/core/scalar.hpp"

namespace leeway::test {

struct KinematicPlane {
  double north = 0.0, east = 0.0, heading = 0.0, roll = 0.0;
  double airspeed = 18.0;
  double roll_tau = 0.5;
  double airspeed_tau = 1.0;  ///< first-order lag of the airspeed to its command [s]
  Vector2<double> wind = Vector2<double>::Zero();

  Vector2<double> position() const { return Vector2<double>(north, east); }
  Vector2<double> ground_velocity() const {
    return Vector2<double>(airspeed * std::cos(heading) + wind(0), airspeed * std::sin(heading) + wind(1));
  }
  double course() const {
    const Vector2<double> v = ground_velocity();
    return std::atan2(v(1), v(0));
  }

  /// Steps with an airspeed command: the airspeed follows it with a first-order lag.
  void step(double roll_command, double dt, double airspeed_command) {
    airspeed = airspeed_command + (airspeed - airspeed_command) * std::exp(-dt / airspeed_tau);
    step(roll_command, dt);
  }

  void step(double roll_command, double dt) {
    const int sub = 4;
    const double h = dt / sub;
    const double g = gravity<double>;
    for (int i = 0; i < sub; ++i) {
      const double roll_next = roll_command + (roll - roll_command) * std::exp(-h / roll_tau);
      const double roll_mid = 0.5 * (roll + roll_next);
      const double rate = g * std::tan(roll_mid) / airspeed;
      const double psi_mid = heading + 0.5 * h * rate;
      north += h * (airspeed * std::cos(psi_mid) + wind(0));
      east += h * (airspeed * std::sin(psi_mid) + wind(1));
      heading += h * rate;
      roll = roll_next;
    }
    heading = std::remainder(heading, 2.0 * 3.14159265358979323846);
  }
};

/// Step response figures of a cross-track error history starting at e0 != 0.
struct ResponseMetrics {
  double overshoot = 0.0;      ///< largest excursion past the path, on the far side [m]
  double settling_time = 0.0;  ///< last time |e| exceeded the band [s]
  double final_error = 0.0;    ///< |e| at the end [m]
  double max_late_error = 0.0; ///< max |e| over the last quarter of the run [m]
  bool failed = false;         ///< a guidance or control call returned an error status
};

}  // namespace leeway::test
