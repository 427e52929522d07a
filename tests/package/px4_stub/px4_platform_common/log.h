// Stub of PX4's px4_platform_common/log.h: the log macros (printf-style).
#pragma once
#include <cstdio>

#define PX4_INFO(...) std::printf(__VA_ARGS__)
#define PX4_WARN(...) std::printf(__VA_ARGS__)
#define PX4_ERR(...) std::printf(__VA_ARGS__)
