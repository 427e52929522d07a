// Stub of PX4's uORB::Subscription: polls a topic; update() copies a new sample if there is one.
#pragma once
#include <cstdint>

#include <uORB/uORB.h>

namespace uORB {

class Subscription {
 public:
  explicit Subscription(const orb_metadata* meta, std::uint8_t instance = 0);
  bool updated();
  bool update(void* dst);
  bool copy(void* dst);
  bool advertised();
};

}  // namespace uORB
