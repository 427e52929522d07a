// Stub of uORB topic vehicle_local_position (msg/VehicleLocalPosition.msg), the fields docs/px4.md uses.
#pragma once
#include <cstdint>

#include <uORB/uORB.h>

struct vehicle_local_position_s {
  std::uint64_t timestamp;
  std::uint64_t timestamp_sample;
  bool xy_valid;
  bool z_valid;
  bool v_xy_valid;
  bool v_z_valid;
  float x;
  float y;
  float z;
  float vx;
  float vy;
  float vz;
  float heading;
  bool xy_global;
  bool z_global;
  std::uint64_t ref_timestamp;
  double ref_lat;
  double ref_lon;
  float ref_alt;
};
ORB_DECLARE(vehicle_local_position);
