// Stub of uORB topic npfg_status (msg/NpfgStatus.msg, PX4 v1.14): NPFG's outputs as
// FixedwingPositionControl publishes them.
#pragma once
#include <cstdint>

#include <uORB/uORB.h>

struct npfg_status_s {
  std::uint64_t timestamp;
  std::uint8_t wind_est_valid;
  float lat_accel;
  float lat_accel_ff;
  float bearing_feas;
  float bearing_feas_on_track;
  float signed_track_error;
  float track_error_bound;
  float airspeed_ref;
  float bearing;  ///< the course command [rad]
  float heading_ref;
  float min_ground_speed_ref;
  float adapted_period;
  float p_gain;
  float time_const;
};
ORB_DECLARE(npfg_status);
