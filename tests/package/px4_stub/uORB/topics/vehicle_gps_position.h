// Stub: the vehicle_gps_position topic carries sensor_gps_s (see sensor_gps.h).
#pragma once
#include <uORB/topics/sensor_gps.h>
