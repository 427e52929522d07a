// Stub of uORB topic vehicle_air_data (msg/VehicleAirData.msg), the fields docs/px4.md uses.
#pragma once
#include <cstdint>

#include <uORB/uORB.h>

struct vehicle_air_data_s {
  std::uint64_t timestamp;
  std::uint64_t timestamp_sample;
  std::uint32_t baro_device_id;
  float baro_alt_meter;
  float baro_temp_celcius;
  float baro_pressure_pa;
  float rho;
  std::uint8_t calibration_count;
};
ORB_DECLARE(vehicle_air_data);
