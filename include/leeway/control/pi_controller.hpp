// A small PI block with output limits and anti-windup by conditional integration: the
// integrator holds while the output is saturated and the error would drive it further into
// saturation, and is itself clamped to the output range (Astrom and Murray, "Feedback
// Systems", 2008, sec. 10.4). u = kp e + i, i += ki e dt.
#pragma once

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway {

/// Proportional-integral controller with clamped output and anti-windup.
template <class Scalar>
class PiController {
 public:
  /// Gains and limits.
  struct Params {
    Scalar kp{1};             ///< proportional gain, >= 0
    Scalar ki{0};             ///< integral gain [1/s], >= 0
    Scalar output_min{-1};    ///< lower output limit
    Scalar output_max{1};     ///< upper output limit, > output_min
    Scalar max_dt{Scalar(1)}; ///< longest accepted step [s]
    /// True for finite, non-negative gains and output_min < output_max.
    bool valid() const noexcept {
      return all_finite(kp, ki, output_min, output_max, max_dt) && kp >= Scalar(0) && ki >= Scalar(0) &&
             output_min < output_max && max_dt > Scalar(0);
    }
  };

  PiController() = default;

  /// Sets the parameters and clamps the integrator into the new output range.
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    integrator_ = clamp(integrator_, p.output_min, p.output_max);
    return Status::ok;
  }
  const Params& params() const noexcept { return params_; }

  /// Sets the integrator (bumpless start: the output the loop had before), clamped to the limits.
  [[nodiscard]] Status set_integrator(Scalar value) noexcept {
    if (!is_finite(value)) return Status::rejected_non_finite;
    integrator_ = clamp(value, params_.output_min, params_.output_max);
    return Status::ok;
  }
  Scalar integrator() const noexcept { return integrator_; }
  void reset() noexcept { integrator_ = Scalar(0); }

  /// One step with the error e = setpoint - measurement; `output` written on ok.
  /// rejected_non_finite, rejected_bad_dt (dt <= 0 or > max_dt).
  [[nodiscard]] Status update(Scalar error, Scalar dt, Scalar& output) noexcept {
    if (!all_finite(error, dt)) return Status::rejected_non_finite;
    if (!(dt > Scalar(0)) || dt > params_.max_dt) return Status::rejected_bad_dt;
    const Scalar p = params_.kp * error;
    const Scalar unclamped = p + integrator_;
    const bool push_high = unclamped >= params_.output_max && error > Scalar(0);
    const bool push_low = unclamped <= params_.output_min && error < Scalar(0);
    Scalar i = integrator_;
    if (!push_high && !push_low) i = clamp(i + params_.ki * error * dt, params_.output_min, params_.output_max);
    integrator_ = i;
    output = clamp(p + i, params_.output_min, params_.output_max);
    return Status::ok;
  }

 private:
  Params params_{};
  Scalar integrator_{0};
};

}  // namespace leeway
