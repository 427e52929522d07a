// Stub of PX4's drivers/drv_hrt.h: the absolute time in microseconds since boot.
#pragma once
#include <cstdint>

#include <px4_platform_common/time.h>

hrt_abstime hrt_absolute_time();
inline hrt_abstime hrt_elapsed_time(const hrt_abstime* then) { return hrt_absolute_time() - *then; }
