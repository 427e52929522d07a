// Stub of uORB message sensor_gps (msg/SensorGps.msg), published as the topics sensor_gps and
// vehicle_gps_position; the fields docs/px4.md uses.
#pragma once
#include <cstdint>

#include <uORB/uORB.h>

struct sensor_gps_s {
  std::uint64_t timestamp;
  std::uint64_t timestamp_sample;
  std::uint32_t device_id;
  double latitude_deg;
  double longitude_deg;
  double altitude_msl_m;
  float eph;
  float epv;
  float vel_m_s;
  float vel_n_m_s;
  float vel_e_m_s;
  float vel_d_m_s;
  float cog_rad;
  bool vel_ned_valid;
  std::uint8_t fix_type;
  std::uint8_t satellites_used;
};
ORB_DECLARE(sensor_gps);
ORB_DECLARE(vehicle_gps_position);
