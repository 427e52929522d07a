// The control layer: roll setpoint from lateral acceleration, heading / course hold, altitude
// hold with vertical-wind feed-forward, airspeed hold, and the PI block with anti-windup.
// Includes core only.
#pragma once

#include "leeway/control/airspeed_hold.hpp"
#include "leeway/control/altitude_hold.hpp"
#include "leeway/control/heading_hold.hpp"
#include "leeway/control/pi_controller.hpp"
#include "leeway/control/roll_setpoint.hpp"
