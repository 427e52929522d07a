// Stub of PX4's uORB/uORB.h: topic metadata and ORB_ID().
#pragma once
#include <cstdint>

struct orb_metadata {
  const char* o_name;
  std::uint16_t o_size;
  std::uint16_t o_size_no_padding;
  std::uint8_t o_id;
};
using orb_id_t = const orb_metadata*;

#define ORB_DECLARE(name) extern "C" const struct orb_metadata __orb_##name
#define ORB_ID(name) (&__orb_##name)
