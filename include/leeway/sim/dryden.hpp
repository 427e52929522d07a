// Dryden turbulence after MIL-F-8785C, low-altitude model (h in ft, 10 <= h <= 1000):
// L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
// sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4; W20 = 15 / 30 / 45 kt (light / moderate
// / severe). Frozen field flown through at the airspeed V: u (longitudinal) is first order,
// v and w have (1 + sqrt(3) T s) / (1 + T s)^2 with T = L / V. Discretized EXACTLY (each filter
// is sampled at its true covariance for any step and any V), so the statistics do not depend
// on the step. Axes: u along the horizontal air course, v to its right, w down (NED).
#pragma once

#include <cmath>
#include <limits>

#include "leeway/core/random.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway::sim {

/// MIL-F-8785C turbulence intensity classes (wind speed at 20 ft, W20).
enum class Turbulence : unsigned char { none, light, moderate, severe };

/// Dryden turbulence velocities along the aircraft's path, driven by a caller-given generator.
template <class Scalar>
class DrydenTurbulence {
 public:
  /// Turbulence constants.
  struct Params {
    Scalar w20 = Scalar(0);  ///< wind speed at 20 ft [m/s]; 0 turns turbulence off

    /// W20 of a MIL-F-8785C class: 15, 30, 45 kt (1 kt = 0.514444 m/s).
    static Params of(Turbulence t) noexcept {
      Params p;
      const Scalar kt = Scalar(0.5144444f);
      p.w20 = t == Turbulence::light ? Scalar(15) * kt
              : t == Turbulence::moderate ? Scalar(30) * kt
              : t == Turbulence::severe   ? Scalar(45) * kt
                                          : Scalar(0);
      return p;
    }
    bool valid() const noexcept { return is_finite(w20) && w20 >= Scalar(0) && w20 < Scalar(100); }
  };

  /// Length scales [m] and standard deviations [m/s] at one altitude (the MIL-F-8785C formulas).
  struct Scales {
    Scalar length_u{0}, length_v{0}, length_w{0};
    Scalar sigma_u{0}, sigma_v{0}, sigma_w{0};
  };

  /// Scales at altitude_agl [m] above ground, clamped to the model's 10-1000 ft.
  static Scales scales(Scalar w20, Scalar altitude_agl) noexcept {
    const Scalar ft = Scalar(0.3048f);
    const Scalar h = clamp(altitude_agl / ft, Scalar(10), Scalar(1000));
    const Scalar lx = std::log(Scalar(0.177f) + Scalar(0.000823f) * h);
    Scales s;
    s.length_w = h * ft;
    s.length_u = s.length_v = h * ft / std::exp(Scalar(1.2f) * lx);
    s.sigma_w = Scalar(0.1f) * w20;
    s.sigma_u = s.sigma_v = s.sigma_w / std::exp(Scalar(0.4f) * lx);
    return s;
  }

  /// Sets the constants (rejected with invalid_params if they fail valid()).
  [[nodiscard]] Status configure(const Params& p) noexcept {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    return Status::ok;
  }

  /// Restarts the filters in their stationary distribution (no warm-up transient).
  template <class Gen>
  void reset(Gen& gen) noexcept {
    xu_ = normal<Scalar>(gen);
    stationary_pair(zv_, gen);
    stationary_pair(zw_, gen);
    gust_.setZero();
  }

  /// Advances the filters by dt at airspeed [m/s] and altitude_agl [m]; `course` is the
  /// horizontal air course that sets the u and v axes. Writes the gust (NED) into `gust`.
  /// Rejects non-finite inputs, dt <= 0 and airspeed <= 0; then nothing changes.
  template <class Gen>
  [[nodiscard]] Status step(Scalar airspeed, Scalar altitude_agl, Scalar course, Scalar dt, Gen& gen,
                            Vector3<Scalar>& gust) noexcept {
    if (!all_finite(airspeed, altitude_agl, course, dt)) return Status::rejected_non_finite;
    if (!(dt > Scalar(0))) return Status::rejected_bad_dt;
    if (!(airspeed > Scalar(0))) return Status::rejected_out_of_range;
    if (!(params_.w20 > Scalar(0))) {
      gust_.setZero();
      gust = gust_;
      return Status::ok;
    }
    const Scales s = scales(params_.w20, altitude_agl);
    const Scalar ru = airspeed * dt / s.length_u;  // = dt / T_u, also T_v
    const Scalar rw = airspeed * dt / s.length_w;
    const Scalar au = std::exp(-ru);
    xu_ = au * xu_ + std::sqrt(-std::expm1(Scalar(-2) * ru)) * normal<Scalar>(gen);
    const Scalar yv = second_order(zv_, ru, au, gen);
    const Scalar yw = second_order(zw_, rw, std::exp(-rw), gen);
    const Scalar u = s.sigma_u * xu_, v = s.sigma_v * yv;
    const Scalar sc = std::sin(course), cc = std::cos(course);
    gust_ = Vector3<Scalar>(u * cc - v * sc, u * sc + v * cc, s.sigma_w * yw);
    gust = gust_;
    return Status::ok;
  }

  /// The last gust (NED) [m/s].
  const Vector3<Scalar>& gust() const noexcept { return gust_; }
  const Params& params() const noexcept { return params_; }

 private:
  // Draws the normalized pair (z1, z2) from its stationary covariance [[1/2, 1/4], [1/4, 1/4]].
  template <class Gen>
  static void stationary_pair(Scalar* z, Gen& gen) noexcept {
    const Scalar n1 = normal<Scalar>(gen), n2 = normal<Scalar>(gen);
    z[0] = Scalar(0.70710678118654752440L) * n1;
    z[1] = Scalar(0.35355339059327376220L) * (n1 + n2);
  }

  // integral_0^r s^k e^{-2 s} ds for k = 1, 2 by the series sum_j (-2)^j r^{j+k+1} / (j! (j+k+1)),
  // accurate where the closed forms cancel (small r); used for r < 0.5, summed until a term
  // falls below the rounding unit (at most 24 terms: (2r)^24 / 24! < 1e-23).
  static void moments_series(Scalar r, Scalar& i1, Scalar& i2) noexcept {
    const Scalar r2 = r * r;
    const Scalar tiny = std::numeric_limits<Scalar>::epsilon() * r2;
    Scalar term = r2;  // (-2)^j r^{j+2} / j!
    i1 = Scalar(0);
    i2 = Scalar(0);
    for (int j = 0; j < 24; ++j) {
      i1 += term / Scalar(j + 2);
      i2 += term * r / Scalar(j + 3);
      term *= Scalar(-2) * r / Scalar(j + 1);
      if (std::abs(term) <= tiny) break;
    }
  }

  // One exact step of the cascade z1' = (-z1 + n)/T, z2' = (z1 - z2)/T normalized so that
  // y = sqrt(3) z1 + (1 - sqrt(3)) z2 has unit variance; r = dt / T, a = exp(-r).
  // Transition a [[1, 0], [r, 1]]; noise covariance Q11 = int e^{-2s}, Q12 = int s e^{-2s},
  // Q22 = int s^2 e^{-2s} over s in [0, r], drawn through its Cholesky factor.
  template <class Gen>
  static Scalar second_order(Scalar* z, Scalar r, Scalar a, Gen& gen) noexcept {
    const Scalar q11 = Scalar(-0.5f) * std::expm1(Scalar(-2) * r);
    Scalar q12, q22;
    if (r < Scalar(0.5f)) {
      moments_series(r, q12, q22);
    } else {
      const Scalar e = a * a;
      q12 = Scalar(0.25f) - e * (Scalar(0.5f) * r + Scalar(0.25f));
      q22 = Scalar(0.25f) - e * (Scalar(0.5f) * r * r + Scalar(0.5f) * r + Scalar(0.25f));
    }
    const Scalar l11 = std::sqrt(q11);
    const Scalar l21 = q12 / l11;
    const Scalar l22 = std::sqrt(std::fmax(q22 - l21 * l21, Scalar(0)));
    const Scalar n1 = normal<Scalar>(gen), n2 = normal<Scalar>(gen);
    const Scalar z1 = a * z[0] + l11 * n1;
    const Scalar z2 = a * (r * z[0] + z[1]) + l21 * n1 + l22 * n2;
    z[0] = z1;
    z[1] = z2;
    return Scalar(1.7320508075688772935L) * z1 + Scalar(-0.7320508075688772935L) * z2;
  }

  Params params_{};
  Scalar xu_{0};
  Scalar zv_[2]{0, 0};
  Scalar zw_[2]{0, 0};
  Vector3<Scalar> gust_{Vector3<Scalar>::Zero()};
};

}  // namespace leeway::sim
