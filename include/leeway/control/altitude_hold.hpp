// Altitude hold: climb-rate command from the altitude error with a time constant,
// h_dot_c = (h_c - h) / tau + h_dot_ff, limited to the climb and sink limits, and the vertical
// wind estimate fed forward: the aircraft must climb through the air at h_dot_c + w_down
// (w_down the NED down component of the wind; sinking air asks for more climb). The limits
// apply to that air-relative rate, the airframe's capability. Altitudes up [m].
#pragma once

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway {

/// What one altitude-hold step produces.
template <class Scalar>
struct AltitudeHoldOutput {
  Scalar climb_rate_air{0};     ///< climb rate through the air to fly [m/s], within the limits
  Scalar climb_rate_ground{0};  ///< resulting climb rate over ground, climb_rate_air - w_down [m/s]
  bool saturated{false};        ///< the limits cut the demand
};

/// Climb-rate command from altitude error with a vertical-wind feed-forward.
template <class Scalar>
class AltitudeHold {
 public:
  /// Parameters (PX4 TECS names where they exist).
  struct Params {
    Scalar time_constant{5};  ///< tau [s], > 0 (PX4 FW_T_ALT_TC default 5 s)
    Scalar max_climb_rate{5}; ///< [m/s], > 0 (PX4 FW_T_CLMB_MAX default 5 m/s)
    Scalar max_sink_rate{5};  ///< [m/s], > 0 (PX4 FW_T_SINK_MAX default 5 m/s)
    bool wind_feed_forward{true};  ///< add the vertical wind estimate
    /// True for finite, positive values.
    bool valid() const noexcept {
      return all_finite(time_constant, max_climb_rate, max_sink_rate) && time_constant > Scalar(0) &&
             max_climb_rate > Scalar(0) && max_sink_rate > Scalar(0);
    }
  };

  AltitudeHold() = default;

  /// Sets the parameters; invalid_params leaves the old ones.
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    return Status::ok;
  }
  const Params& params() const noexcept { return params_; }

  /// altitude_command and altitude up [m], climb_rate_ff [m/s], wind_down the estimated NED
  /// down component of the wind [m/s]. rejected_non_finite; `out` written on ok.
  [[nodiscard]] Status update(Scalar altitude_command, Scalar altitude, Scalar climb_rate_ff, Scalar wind_down,
                              AltitudeHoldOutput<Scalar>& out) const noexcept {
    if (!all_finite(altitude_command, altitude, climb_rate_ff, wind_down)) return Status::rejected_non_finite;
    const Scalar w = params_.wind_feed_forward ? wind_down : Scalar(0);
    const Scalar demand = (altitude_command - altitude) / params_.time_constant + climb_rate_ff + w;
    const Scalar air = clamp(demand, -params_.max_sink_rate, params_.max_climb_rate);
    out.climb_rate_air = air;
    out.climb_rate_ground = air - wind_down;
    out.saturated = air != demand;
    return Status::ok;
  }

 private:
  Params params_{};
};

}  // namespace leeway
