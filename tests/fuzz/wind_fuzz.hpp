// Shared by the wind-layer harnesses (fuzz_wind_triangle, fuzz_wind_ekf, fuzz_spsa_wind_tracker):
// decoded attitudes (mostly a unit quaternion from Euler angles of flight scale, else raw
// coefficients: zero, tiny, huge, non-finite), ground velocities and air data.
#pragma once

#include "fuzz_input.hpp"
#include "leeway/core/rotation.hpp"
#include "leeway/wind/wind_triangle.hpp"

namespace leeway::fuzz {

/// Euler angles: roll and pitch of flight scale (1 rad, 0.5 rad), yaw over a turn and more.
template <class S>
Euler<S> decode_euler(Input& in) {
  Euler<S> e;
  e.roll = in.scalar<S>(S(1));
  e.pitch = in.scalar<S>(S(0.5));
  e.yaw = in.scalar<S>(S(4));
  return e;
}

/// An attitude quaternion: from decoded Euler angles (3 in 4), else four raw coefficients.
template <class S>
Quaternion<S> decode_attitude(Input& in) {
  if (in.range(0, 3) != 0) return quat_from_euler(decode_euler<S>(in));
  Quaternion<S> q;
  q.coeffs() = in.matrix<Vector<S, 4>>(S(1));
  return q;
}

/// The motion at an air-data sample: ground velocity (30 m/s scale), attitude, body rates
/// (1 rad/s), lever arm (1 m).
template <class S>
Kinematics<S> decode_kinematics(Input& in) {
  Kinematics<S> k;
  k.ground_velocity = in.matrix<Vector3<S>>(S(30));
  k.attitude = decode_attitude<S>(in);
  k.body_rates = in.matrix<Vector3<S>>(S(1));
  k.lever_arm = in.matrix<Vector3<S>>(S(1));
  return k;
}

/// Air data: true airspeed (40 m/s scale, sign included), alpha and beta (0.5 rad scale).
template <class S>
AirData<S> decode_air_data(Input& in) {
  AirData<S> a;
  a.true_airspeed = in.scalar<S>(S(40));
  a.alpha = in.scalar<S>(S(0.5));
  a.beta = in.scalar<S>(S(0.5));
  return a;
}

}  // namespace leeway::fuzz
