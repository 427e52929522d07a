// Stub of uORB topic tecs_status (msg/TecsStatus.msg), the fields docs/px4.md uses.
#pragma once
#include <cstdint>

#include <uORB/uORB.h>

struct tecs_status_s {
  std::uint64_t timestamp;
  float altitude_sp;
  float altitude_reference;
  float height_rate_reference;
  float height_rate_direct;
  float height_rate_setpoint;
  float height_rate;
  float true_airspeed_sp;
  float true_airspeed_filtered;
};
ORB_DECLARE(tecs_status);
