// Composite wind field of the simulation: a steady wind whose direction, speed and vertical
// component drift as random walks (the paper's model theta_{t+1} = theta_t + eps,
// b_{t+1} = b_t + xi, h_{t+1} = h_t + mu, here with step sigma = rate sigma * sqrt(dt) so that
// the drift does not depend on the step), scheduled ramps, a power-law shear with altitude, and
// Dryden turbulence (dryden.hpp). Wind vectors are NED and point where the air goes.
#pragma once

#include <cmath>
#include <cstdint>

#include "leeway/core/angles.hpp"
#include "leeway/core/random.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/sim/dryden.hpp"

namespace leeway::sim {

/// A linear change of the steady wind between start_time and start_time + duration; it stays
/// at the full change afterwards.
template <class Scalar>
struct WindRamp {
  Scalar start_time{0};        ///< [s]
  Scalar duration{1};          ///< [s], > 0
  Scalar direction_change{0};  ///< added to the direction the wind blows toward [rad]
  Scalar speed_change{0};      ///< added to the horizontal speed [m/s]
  Scalar down_change{0};       ///< added to the vertical (down) component [m/s]
};

/// The wind at one place and time, NED [m/s].
template <class Scalar>
struct WindSample {
  Vector3<Scalar> mean{Vector3<Scalar>::Zero()};   ///< steady + drift + ramps + shear
  Vector3<Scalar> gust{Vector3<Scalar>::Zero()};   ///< Dryden turbulence
  Vector3<Scalar> total{Vector3<Scalar>::Zero()};  ///< mean + gust
};

/// Steady, drifting, ramped, sheared and turbulent wind. Holds its own generators, seeded by
/// reset(seed): one for the random walks and one for the turbulence, so switching one on does
/// not change the other's realization.
template <class Scalar, int MaxRamps = 4>
class WindField {
  static_assert(MaxRamps >= 0, "MaxRamps must not be negative");

 public:
  using Ramp = WindRamp<Scalar>;
  using Sample = WindSample<Scalar>;

  /// Wind constants. Defaults: calm air.
  struct Params {
    Scalar direction = Scalar(0);       ///< direction the wind blows toward, from north [rad]
    Scalar speed = Scalar(0);           ///< horizontal speed at the reference height [m/s]
    Scalar down = Scalar(0);            ///< vertical component, positive down (sinking air) [m/s]
    Scalar direction_walk = Scalar(0);  ///< random-walk intensity of the direction [rad/sqrt(s)]
    Scalar speed_walk = Scalar(0);      ///< random-walk intensity of the speed [m/s/sqrt(s)]
    Scalar down_walk = Scalar(0);       ///< random-walk intensity of the vertical component [m/s/sqrt(s)]
    Scalar speed_max = Scalar(40);      ///< the speed walk reflects at 0 and here [m/s]
    Scalar down_max = Scalar(5);        ///< the vertical walk reflects at +-down_max [m/s]
    Ramp ramps[MaxRamps > 0 ? static_cast<unsigned>(MaxRamps) : 1u]{};  ///< the first ramp_count entries are used
    int ramp_count = 0;
    /// Power-law shear speed(z) = speed (z / reference)^exponent above ground (z >= 1 m);
    /// 1/7 is the classic neutral-stability exponent; 0 turns shear off.
    Scalar shear_exponent = Scalar(0);
    Scalar shear_reference_height = Scalar(10);  ///< [m] above ground (10 m: the WMO anemometer height)
    Scalar ground_down = Scalar(0);              ///< NED down coordinate of the ground [m]
    typename DrydenTurbulence<Scalar>::Params turbulence{};  ///< Dryden intensity (off by default)
    Scalar max_dt = Scalar(1);                   ///< largest accepted step [s]

    /// The steady wind vector of direction, speed and down (no shear, no ramps).
    Vector3<Scalar> steady() const noexcept {
      return Vector3<Scalar>(speed * std::cos(direction), speed * std::sin(direction), down);
    }

    bool valid() const noexcept {
      if (!all_finite(direction, speed, down, direction_walk, speed_walk, down_walk, speed_max, down_max,
                      shear_exponent, shear_reference_height, ground_down, max_dt))
        return false;
      if (!(speed >= Scalar(0) && speed <= speed_max && std::abs(down) <= down_max && direction_walk >= Scalar(0) &&
            speed_walk >= Scalar(0) && down_walk >= Scalar(0) && shear_exponent >= Scalar(0) &&
            shear_exponent <= Scalar(1) && shear_reference_height > Scalar(0) && max_dt > Scalar(0) &&
            turbulence.valid()))
        return false;
      if (ramp_count < 0 || ramp_count > MaxRamps) return false;
      for (int i = 0; i < ramp_count; ++i) {
        const Ramp& r = ramps[i];
        if (!all_finite(r.start_time, r.duration, r.direction_change, r.speed_change, r.down_change)) return false;
        if (!(r.duration > Scalar(0))) return false;
      }
      return true;
    }
  };

  WindField() noexcept { reset(0u); }

  /// Sets the constants (invalid_params leaves everything as it was) and restarts with seed 0.
  [[nodiscard]] Status configure(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    (void)dryden_.configure(p.turbulence);  // valid by p.valid()
    reset(0u);
    return Status::ok;
  }

  /// Restarts the drift at the steady values and the turbulence in its stationary state.
  void reset(std::uint64_t seed) noexcept {
    SplitMix64 sm(seed);
    walk_gen_ = Pcg32(sm.next());
    gust_gen_ = Pcg32(sm.next());
    direction_ = params_.direction;
    speed_ = params_.speed;
    down_ = params_.down;
    dryden_.reset(gust_gen_);
    sample_ = Sample{};
  }

  /// The mean wind (drift state + ramps + shear) at time t [s] and NED position, without
  /// advancing anything.
  Vector3<Scalar> mean_at(Scalar t, const Vector3<Scalar>& position) const noexcept {
    Scalar dir = direction_, spd = speed_, dn = down_;
    for (int i = 0; i < params_.ramp_count; ++i) {
      const Ramp& r = params_.ramps[i];
      const Scalar f = clamp((t - r.start_time) / r.duration, Scalar(0), Scalar(1));
      dir += f * r.direction_change;
      spd += f * r.speed_change;
      dn += f * r.down_change;
    }
    if (params_.shear_exponent > Scalar(0)) {
      const Scalar z = std::fmax(params_.ground_down - position(2), Scalar(1));
      spd *= std::pow(z / params_.shear_reference_height, params_.shear_exponent);
    }
    spd = std::fmax(spd, Scalar(0));
    return Vector3<Scalar>(spd * std::cos(dir), spd * std::sin(dir), dn);
  }

  /// Advances the drift and the turbulence by dt and samples the wind for an aircraft at
  /// `position` (NED) flying at `airspeed` along the horizontal air course `course`, at time
  /// t [s] (the start of the step). Rejects non-finite inputs, dt outside (0, max_dt] and
  /// airspeed <= 0 with nothing changed.
  [[nodiscard]] Status step(Scalar t, const Vector3<Scalar>& position, Scalar airspeed, Scalar course, Scalar dt,
                            Sample& out) noexcept {
    if (!all_finite(t, position, airspeed, course, dt)) return Status::rejected_non_finite;
    if (!(dt > Scalar(0) && dt <= params_.max_dt)) return Status::rejected_bad_dt;
    if (!(airspeed > Scalar(0))) return Status::rejected_out_of_range;
    const Params& p = params_;
    const Scalar sq = std::sqrt(dt);
    if (p.direction_walk > Scalar(0)) direction_ = wrap_pi(direction_ + p.direction_walk * sq * normal<Scalar>(walk_gen_));
    if (p.speed_walk > Scalar(0)) speed_ = reflect(speed_ + p.speed_walk * sq * normal<Scalar>(walk_gen_), Scalar(0), p.speed_max);
    if (p.down_walk > Scalar(0)) down_ = reflect(down_ + p.down_walk * sq * normal<Scalar>(walk_gen_), -p.down_max, p.down_max);
    sample_.mean = mean_at(t, position);
    const Scalar agl = p.ground_down - position(2);
    (void)dryden_.step(airspeed, agl, course, dt, gust_gen_, sample_.gust);  // inputs checked above
    sample_.total = sample_.mean + sample_.gust;
    out = sample_;
    return Status::ok;
  }

  /// The last sample.
  const Sample& sample() const noexcept { return sample_; }
  /// Drift states: direction [rad], horizontal speed [m/s], down component [m/s].
  Scalar drift_direction() const noexcept { return direction_; }
  Scalar drift_speed() const noexcept { return speed_; }
  Scalar drift_down() const noexcept { return down_; }
  const Params& params() const noexcept { return params_; }

 private:
  // Reflects x into [lo, hi] (one reflection suffices for steps smaller than the interval).
  static Scalar reflect(Scalar x, Scalar lo, Scalar hi) noexcept {
    if (x < lo) x = lo + (lo - x);
    if (x > hi) x = hi - (x - hi);
    return clamp(x, lo, hi);
  }

  Params params_{};
  Pcg32 walk_gen_{0u};
  Pcg32 gust_gen_{1u};
  Scalar direction_{0}, speed_{0}, down_{0};
  DrydenTurbulence<Scalar> dryden_{};
  Sample sample_{};
};

}  // namespace leeway::sim
