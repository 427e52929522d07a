// Stub of uORB topic position_setpoint_triplet (msg/PositionSetpointTriplet.msg).
#pragma once
#include <cstdint>

#include <uORB/topics/position_setpoint.h>
#include <uORB/uORB.h>

struct position_setpoint_triplet_s {
  std::uint64_t timestamp;
  position_setpoint_s previous;
  position_setpoint_s current;
  position_setpoint_s next;
};
ORB_DECLARE(position_setpoint_triplet);
