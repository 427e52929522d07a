// Stub of uORB topic airspeed_validated (msg/AirspeedValidated.msg, PX4 v1.14), the fields docs/px4.md uses.
#pragma once
#include <cstdint>

#include <uORB/uORB.h>

struct airspeed_validated_s {
  std::uint64_t timestamp;
  float indicated_airspeed_m_s;
  float calibrated_airspeed_m_s;
  float true_airspeed_m_s;
  float calibrated_ground_minus_wind_m_s;
  float true_ground_minus_wind_m_s;
  bool airspeed_sensor_measurement_valid;
  std::int8_t selected_airspeed_index;  ///< -1 disabled, 0 ground minus wind (synthetic), 1-3 sensors
};
ORB_DECLARE(airspeed_validated);
