// Stub of uORB message position_setpoint (msg/PositionSetpoint.msg), the fields docs/px4.md uses.
#pragma once
#include <cstdint>

struct position_setpoint_s {
  static constexpr std::uint8_t SETPOINT_TYPE_POSITION = 0;
  static constexpr std::uint8_t SETPOINT_TYPE_VELOCITY = 1;
  static constexpr std::uint8_t SETPOINT_TYPE_LOITER = 2;
  static constexpr std::uint8_t SETPOINT_TYPE_TAKEOFF = 3;
  static constexpr std::uint8_t SETPOINT_TYPE_LAND = 4;
  static constexpr std::uint8_t SETPOINT_TYPE_IDLE = 5;
  std::uint64_t timestamp;
  bool valid;
  std::uint8_t type;
  float vx;
  float vy;
  float vz;
  double lat;
  double lon;
  float alt;
  float yaw;
  float loiter_radius;
  std::int8_t loiter_direction;
  float acceptance_radius;
  float cruising_speed;
};
