// Stub of uORB topic vehicle_attitude (msg/VehicleAttitude.msg): body FRD to NED, Hamilton w x y z.
#pragma once
#include <cstdint>

#include <uORB/uORB.h>

struct vehicle_attitude_s {
  std::uint64_t timestamp;
  std::uint64_t timestamp_sample;
  float q[4];
  float delta_q_reset[4];
  std::uint8_t quat_reset_counter;
};
ORB_DECLARE(vehicle_attitude);
