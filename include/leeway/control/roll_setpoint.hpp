// Lateral acceleration to roll setpoint for a coordinated level turn: roll = atan(a / g),
// limited to the roll limit and slew-limited to a roll rate. Shared by every guidance law
// (L1, vector field through the heading hold, NPFG). Roll > 0 is right wing down (FRD).
#pragma once

#include <cmath>

#include "leeway/core/angles.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway {

/// Converts a lateral acceleration (or a roll demand) into a limited, slew-limited roll setpoint.
template <class Scalar>
class RollSetpoint {
 public:
  /// Limits.
  struct Params {
    /// Roll limit [rad], in (0, 80 deg]. PX4 FW_R_LIM default 50 deg; ArduPlane ROLL_LIMIT_DEG 45 deg.
    Scalar roll_limit{Scalar(0.872664626f)};
    /// Roll-rate limit of the setpoint [rad/s], > 0. 90 deg/s chosen here (PX4 FW_R_RMAX default 70 deg/s).
    Scalar roll_rate_limit{Scalar(1.57079633f)};
    Scalar max_dt{Scalar(1)};  ///< longest accepted step [s]
    /// True for finite values in range.
    bool valid() const noexcept {
      return all_finite(roll_limit, roll_rate_limit, max_dt) && roll_limit > Scalar(0) &&
             roll_limit <= deg_to_rad(Scalar(80)) && roll_rate_limit > Scalar(0) && max_dt > Scalar(0);
    }
  };

  RollSetpoint() = default;

  /// Sets the limits; invalid_params leaves the old ones.
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    return Status::ok;
  }
  const Params& params() const noexcept { return params_; }
  /// The last roll setpoint [rad].
  Scalar roll() const noexcept { return roll_; }
  /// Restarts the slew limiter from `roll` (for example the measured roll at engagement).
  [[nodiscard]] Status reset(Scalar roll) noexcept {
    if (!is_finite(roll)) return Status::rejected_non_finite;
    roll_ = clamp(roll, -params_.roll_limit, params_.roll_limit);
    return Status::ok;
  }

  /// Roll setpoint for lateral acceleration a [m/s^2] (> 0 turns right): atan(a / g), limited,
  /// slew-limited. rejected_non_finite, rejected_bad_dt; `roll` written on ok.
  [[nodiscard]] Status from_lateral_accel(Scalar a, Scalar dt, Scalar& roll) noexcept {
    if (!is_finite(a)) return Status::rejected_non_finite;
    return from_roll(fast_atan(a / gravity<Scalar>), dt, roll);
  }

  /// Limited, slew-limited roll setpoint for a roll demand [rad]. Statuses as from_lateral_accel.
  [[nodiscard]] Status from_roll(Scalar demand, Scalar dt, Scalar& roll) noexcept {
    if (!all_finite(demand, dt)) return Status::rejected_non_finite;
    if (!(dt > Scalar(0)) || dt > params_.max_dt) return Status::rejected_bad_dt;
    const Scalar limited = clamp(demand, -params_.roll_limit, params_.roll_limit);
    const Scalar step = params_.roll_rate_limit * dt;
    roll_ = clamp(limited, roll_ - step, roll_ + step);
    roll = roll_;
    return Status::ok;
  }

 private:
  Params params_{};
  Scalar roll_{0};
};

}  // namespace leeway
