// The simulated plant of the fixed-wing loop: aircraft (fixed_wing.hpp), wind field
// (wind_field.hpp) and sensors (sensors.hpp) stepped together on one integer-microsecond clock.
// One step: sample the wind at the aircraft, fly the step in it, advance the clock, read the
// sensors. Seeded once (reset), deterministic bit for bit, allocation-free.
#pragma once

#include <cstdint>

#include "leeway/core/random.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/sim/fixed_wing.hpp"
#include "leeway/sim/sensors.hpp"
#include "leeway/sim/wind_field.hpp"

namespace leeway::sim {

/// Aircraft + wind + sensors.
template <class Scalar, int MaxRamps = 4, int GnssSlots = 8>
class Plant {
 public:
  using Aircraft = FixedWing<Scalar>;
  using Wind = WindField<Scalar, MaxRamps>;
  using Suite = Sensors<Scalar, GnssSlots>;
  using Command = FixedWingCommand<Scalar>;
  using Start = typename Aircraft::Start;

  struct Params {
    typename Aircraft::Params aircraft{};
    typename Wind::Params wind{};
    typename Suite::Params sensors{};
    bool valid() const noexcept { return aircraft.valid() && wind.valid() && sensors.valid(); }
  };

  /// Sets every block's constants; invalid_params leaves everything as it was.
  [[nodiscard]] Status configure(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    (void)aircraft_.configure(p.aircraft);
    (void)wind_.configure(p.wind);
    (void)sensors_.configure(p.sensors);
    return Status::ok;
  }

  /// Restarts at time 0: the aircraft at `start` in the wind field's wind there, the wind and
  /// the sensors seeded from `seed`. The start's own wind member is ignored.
  [[nodiscard]] Status reset(const Start& start, std::uint64_t seed) noexcept {
    SplitMix64 sm(seed);
    const std::uint64_t wind_seed = sm.next(), sensor_seed = sm.next();
    Start s = start;
    s.wind = Vector3<Scalar>::Zero();
    const Status st = aircraft_.reset(s);  // validates the start before anything changes
    if (st != Status::ok) return st;
    wind_.reset(wind_seed);
    s.wind = wind_.mean_at(Scalar(0), s.position);
    (void)aircraft_.reset(s);
    sensors_.reset(sensor_seed, 0);
    time_ = 0;
    (void)sensors_.update(time_, aircraft_.state());
    return Status::ok;
  }

  /// One plant step of dt [s] (at most the aircraft's max_dt, a whole number of microseconds
  /// after rounding). Rejects non-finite commands and a bad dt with nothing changed.
  [[nodiscard]] Status step(const Command& cmd, Scalar dt) noexcept {
    if (!all_finite(cmd.roll, cmd.climb_rate, cmd.airspeed, dt)) return Status::rejected_non_finite;
    if (!(dt > Scalar(0) && dt <= aircraft_.params().max_dt)) return Status::rejected_bad_dt;
    const TimeUs dt_us = to_us(dt);
    if (dt_us <= 0) return Status::rejected_bad_dt;
    const AircraftState<Scalar>& x = aircraft_.state();
    WindSample<Scalar> w;
    Status st = wind_.step(to_seconds<Scalar>(time_), x.position, x.airspeed, x.air_course, dt, w);
    if (st != Status::ok) return st;  // only if dt exceeds the wind's max_dt: nothing changed yet
    st = aircraft_.step(cmd, w.total, dt);
    if (st != Status::ok) return st;  // unreachable: the inputs were checked above
    time_ += dt_us;
    return sensors_.update(time_, aircraft_.state());
  }

  /// The true aircraft state.
  const AircraftState<Scalar>& truth() const noexcept { return aircraft_.state(); }
  /// The wind sampled for the last step.
  const WindSample<Scalar>& wind() const noexcept { return wind_.sample(); }
  /// The sensor readings after the last step; `fresh` marks a sample that arrived since the
  /// last take_readings() (or reset), however many steps ago.
  const SensorReadings<Scalar>& readings() const noexcept { return sensors_.readings(); }
  /// The sensor readings, then clears their `fresh` flags (Sensors::take): call it once per
  /// autopilot step and no GNSS fix of the plant steps in between is lost.
  SensorReadings<Scalar> take_readings() noexcept { return sensors_.take(); }
  /// Time since reset [us] and [s].
  TimeUs time_us() const noexcept { return time_; }
  Scalar time() const noexcept { return to_seconds<Scalar>(time_); }

  const Aircraft& aircraft() const noexcept { return aircraft_; }
  const Wind& wind_field() const noexcept { return wind_; }
  const Suite& sensors() const noexcept { return sensors_; }

 private:
  Aircraft aircraft_{};
  Wind wind_{};
  Suite sensors_{};
  TimeUs time_{0};
};

}  // namespace leeway::sim
