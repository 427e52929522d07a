// The 3-D wind triangle after Bange / Lenschow (Lenschow 1986, "Probing the Atmospheric
// Boundary Layer"; the paper's equation): w_e = v_e + T_el (u_l + Omega_l x O), read with docs/design.md's
// conventions: u_l is the air flow at the probe relative to the aircraft (pointing AFT, body
// FRD, u_l = -V (cos a cos b, sin b, sin a cos b)), T_el is body-to-NED, Omega_l the body rates,
// O the probe position relative to the GNSS antenna. Its inverse gives what the probe reads.
// The Pitot-only case (heading, true airspeed, zero sideslip, level) is the core 2-D triangle.
#pragma once

#include <cmath>

#include "leeway/core/angles.hpp"
#include "leeway/core/rotation.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/core/velocity_triangle.hpp"

namespace leeway {

/// What an air-data probe measures.
template <class Scalar>
struct AirData {
  Scalar true_airspeed{0};  ///< |velocity of the probe through the air| [m/s], >= 0
  Scalar alpha{0};          ///< angle of attack atan2(w, u) [rad], |alpha| < pi/2
  Scalar beta{0};           ///< sideslip asin(v / V) [rad], |beta| <= pi/2, positive: air from the right
};

/// The aircraft's motion at the instant of the air-data sample.
template <class Scalar>
struct Kinematics {
  Vector3<Scalar> ground_velocity = Vector3<Scalar>::Zero();  ///< v_e of the GNSS antenna, NED [m/s]
  Quaternion<Scalar> attitude = Quaternion<Scalar>::Identity();  ///< body FRD -> NED (T_el)
  Vector3<Scalar> body_rates = Vector3<Scalar>::Zero();      ///< Omega_l, body FRD [rad/s]
  Vector3<Scalar> lever_arm = Vector3<Scalar>::Zero();       ///< O: probe minus antenna, body FRD [m]
};

/// Velocity of the probe through the air in body axes from the air data:
/// V (cos a cos b, sin b, sin a cos b) (Stevens and Lewis 2003, 2.3).
template <class Scalar>
inline Vector3<Scalar> body_air_velocity(const AirData<Scalar>& a) noexcept {
  const Scalar cb = fast_cos(a.beta);
  return a.true_airspeed * Vector3<Scalar>(fast_cos(a.alpha) * cb, fast_sin(a.beta), fast_sin(a.alpha) * cb);
}

namespace detail {
template <class Scalar>
inline Status check_kinematics(const Kinematics<Scalar>& k, Quaternion<Scalar>& q) noexcept {
  if (!all_finite(k.ground_velocity, k.attitude.coeffs(), k.body_rates, k.lever_arm)) {
    return Status::rejected_non_finite;
  }
  return normalized(k.attitude, q);
}
}  // namespace detail

/// The 3-D triangle: wind (NED, blowing toward) = v_e + T_el (u_l + Omega_l x O). Rejected
/// (`wind` unchanged): rejected_non_finite; rejected_out_of_range for a negative airspeed,
/// |alpha| >= pi/2 or |beta| > pi/2, or finite inputs so large that the wind overflows;
/// degenerate_geometry for a zero-norm quaternion.
template <class Scalar>
[[nodiscard]] inline Status wind_from_air_data(const Kinematics<Scalar>& k, const AirData<Scalar>& a,
                                               Vector3<Scalar>& wind) noexcept {
  if (!all_finite(a.true_airspeed, a.alpha, a.beta)) return Status::rejected_non_finite;
  if (!(a.true_airspeed >= Scalar(0)) || !(std::abs(a.alpha) < half_pi<Scalar>) ||
      !(std::abs(a.beta) <= half_pi<Scalar>)) {
    return Status::rejected_out_of_range;
  }
  Quaternion<Scalar> q;
  const Status st = detail::check_kinematics(k, q);
  if (st != Status::ok) return st;
  const Vector3<Scalar> u_l = -body_air_velocity(a);
  const Vector3<Scalar> w = k.ground_velocity + body_to_ned(q, Vector3<Scalar>(u_l + k.body_rates.cross(k.lever_arm)));
  if (!is_finite(w)) return Status::rejected_out_of_range;  // found by fuzz_wind_triangle
  wind = w;
  return Status::ok;
}

/// The inverse: what the probe reads in `wind`. The probe's air velocity in body axes is
/// T_el^T (v_e - w) + Omega_l x O. Rejected (`out` unchanged): rejected_non_finite,
/// degenerate_geometry (zero quaternion), not_observable when the probe does not move
/// through the air or moves backwards (u <= 0: angle of attack undefined),
/// rejected_out_of_range when finite inputs are so large that the airspeed overflows.
template <class Scalar>
[[nodiscard]] inline Status air_data_from_wind(const Kinematics<Scalar>& k, const Vector3<Scalar>& wind,
                                               AirData<Scalar>& out) noexcept {
  if (!is_finite(wind)) return Status::rejected_non_finite;
  Quaternion<Scalar> q;
  const Status st = detail::check_kinematics(k, q);
  if (st != Status::ok) return st;
  const Vector3<Scalar> v = ned_to_body(q, Vector3<Scalar>(k.ground_velocity - wind)) + k.body_rates.cross(k.lever_arm);
  const Scalar speed = v.norm();
  if (!is_finite(speed)) return Status::rejected_out_of_range;  // found by fuzz_wind_triangle
  if (!(speed > Scalar(0)) || !(v(0) > Scalar(0))) return Status::not_observable;
  out.true_airspeed = speed;
  out.alpha = fast_atan2(v(2), v(0));
  out.beta = std::asin(clamp(v(1) / speed, Scalar(-1), Scalar(1)));
  return Status::ok;
}

/// Euler-angle form of wind_from_air_data (attitude as 3-2-1 yaw, pitch, roll).
template <class Scalar>
[[nodiscard]] inline Status wind_from_air_data(const Vector3<Scalar>& ground_velocity, const Euler<Scalar>& attitude,
                                               const Vector3<Scalar>& body_rates, const Vector3<Scalar>& lever_arm,
                                               const AirData<Scalar>& a, Vector3<Scalar>& wind) noexcept {
  if (!all_finite(attitude.roll, attitude.pitch, attitude.yaw)) return Status::rejected_non_finite;
  Kinematics<Scalar> k;
  k.ground_velocity = ground_velocity;
  k.attitude = quat_from_euler(attitude);
  k.body_rates = body_rates;
  k.lever_arm = lever_arm;
  return wind_from_air_data(k, a, wind);
}

/// Pitot-only case (heading, true airspeed; zero sideslip, level flight): the core 2-D
/// triangle, wind = v_ground - V (cos psi, sin psi). Rejected (`wind` unchanged):
/// rejected_non_finite, rejected_out_of_range for a negative airspeed or a wind that overflows.
template <class Scalar>
[[nodiscard]] inline Status wind_from_airspeed(const Vector2<Scalar>& ground_velocity, Scalar heading,
                                               Scalar true_airspeed, Vector2<Scalar>& wind) noexcept {
  if (!all_finite(ground_velocity, heading, true_airspeed)) return Status::rejected_non_finite;
  if (!(true_airspeed >= Scalar(0))) return Status::rejected_out_of_range;
  const Vector2<Scalar> w = wind_from_triangle(ground_velocity, heading, true_airspeed);
  if (!is_finite(w)) return Status::rejected_out_of_range;
  wind = w;
  return Status::ok;
}

}  // namespace leeway
