// Stub of PX4's px4_platform_common/time.h: hrt_abstime and the time literals (1_s, 100_ms, 10_us).
#pragma once
#include <cstdint>

using hrt_abstime = std::uint64_t;

namespace time_literals {
constexpr hrt_abstime operator""_s(unsigned long long seconds) { return hrt_abstime(seconds * 1000000ULL); }
constexpr hrt_abstime operator""_ms(unsigned long long milliseconds) { return hrt_abstime(milliseconds * 1000ULL); }
constexpr hrt_abstime operator""_us(unsigned long long microseconds) { return hrt_abstime(microseconds); }
}  // namespace time_literals
