// Stub of PX4's uORB::Publication and PublicationMulti: publishes samples of a topic.
#pragma once
#include <uORB/uORB.h>

namespace uORB {

template <class T>
class Publication {
 public:
  explicit Publication(const orb_metadata* meta);
  bool advertise();
  bool publish(const T& data);
};

template <class T>
class PublicationMulti {
 public:
  explicit PublicationMulti(const orb_metadata* meta);
  bool advertise();
  bool publish(const T& data);
  int get_instance() const;
};

}  // namespace uORB
