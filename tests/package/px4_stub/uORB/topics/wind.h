// Stub of uORB topic wind (msg/Wind.msg): the wind estimate (toward), NED.
#pragma once
#include <cstdint>

#include <uORB/uORB.h>

struct wind_s {
  std::uint64_t timestamp;
  std::uint64_t timestamp_sample;
  float windspeed_north;
  float windspeed_east;
  float variance_north;
  float variance_east;
  float tas_innov;
  float tas_innov_var;
  float beta_innov;
  float beta_innov_var;
  std::uint8_t source;
};
ORB_DECLARE(wind);
