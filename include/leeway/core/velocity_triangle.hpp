// The 2-D velocity triangle shared by guidance and wind: ground = air + wind (north, east).
// Forward (heading and airspeed + wind -> ground velocity), its rearrangement for the wind,
// and the inverse: the heading and ground speed that fly a wanted course at a given airspeed
// in a given wind. The wind vector is the velocity of the air over ground (blowing TOWARD).
#pragma once

#include <cmath>

#include "leeway/core/angles.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway {

/// Horizontal air velocity (north, east) of an aircraft at `heading` [rad] and `airspeed` [m/s].
template <class Scalar>
inline Vector2<Scalar> air_velocity(Scalar heading, Scalar airspeed) noexcept {
  return airspeed * unit_vector(heading);
}

/// Forward triangle: ground velocity = air velocity + wind.
template <class Scalar>
inline Vector2<Scalar> ground_velocity(Scalar heading, Scalar airspeed, const Vector2<Scalar>& wind) noexcept {
  return air_velocity(heading, airspeed) + wind;
}

/// The triangle solved for the wind: wind = ground velocity - air velocity.
template <class Scalar>
inline Vector2<Scalar> wind_from_triangle(const Vector2<Scalar>& ground, Scalar heading, Scalar airspeed) noexcept {
  return ground - air_velocity(heading, airspeed);
}

/// Solution of the inverse triangle for one course.
template <class Scalar>
struct CourseSolution {
  Scalar heading{0};       ///< heading to hold [rad], (-pi, pi]
  Scalar ground_speed{0};  ///< resulting speed along the course [m/s], > 0
  Scalar crab{0};          ///< heading - course [rad]; negative = nose left of the course
};

/// Inverse triangle: the heading that makes the ground track follow `course` at `airspeed`
/// in `wind`, and the ground speed along it. With the crosswind w_c (wind component to the
/// right of the course) and the along-course wind w_a: crab = asin(-w_c / V_a),
/// ground speed = V_a cos(crab) + w_a.
///
/// Returns rejected_non_finite for a non-finite input, rejected_out_of_range for airspeed
/// <= 0 or a ground speed that overflows, and infeasible when the crosswind exceeds the
/// airspeed or the ground speed along the course would not be positive (a head wind at or above
/// airspeed). `out` is written only on ok.
template <class Scalar>
[[nodiscard]] inline Status heading_for_course(Scalar course, Scalar airspeed, const Vector2<Scalar>& wind,
                                               CourseSolution<Scalar>& out) noexcept {
  if (!all_finite(course, airspeed, wind)) return Status::rejected_non_finite;
  if (!(airspeed > Scalar(0))) return Status::rejected_out_of_range;
  const SinCos<Scalar> sc_course = fast_sin_cos(course);
  const Scalar sc = sc_course.sin, cc = sc_course.cos;
  const Scalar w_cross = -wind(0) * sc + wind(1) * cc;
  const Scalar w_along = wind(0) * cc + wind(1) * sc;
  const Scalar ratio = -w_cross / airspeed;
  if (!(std::abs(ratio) <= Scalar(1))) return Status::infeasible;
  const Scalar crab = std::asin(ratio);
  const Scalar vg = airspeed * fast_cos(crab) + w_along;
  if (!is_finite(vg)) return Status::rejected_out_of_range;  // finite inputs near the float limit
  if (!(vg > Scalar(0))) return Status::infeasible;
  out.heading = wrap_pi(course + crab);
  out.ground_speed = vg;
  out.crab = crab;
  return Status::ok;
}

}  // namespace leeway
