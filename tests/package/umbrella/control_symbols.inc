// One name from every header leeway/control.hpp promises (see core_symbols.inc).
namespace uses_control {
using airspeed_hold = leeway::AirspeedHold<double>;                 // control/airspeed_hold.hpp
using altitude_hold = leeway::AltitudeHold<double>;                 // control/altitude_hold.hpp
using heading_hold = leeway::HeadingHold<double>;                   // control/heading_hold.hpp
using pi_controller = leeway::PiController<double>;                 // control/pi_controller.hpp
using roll_setpoint = leeway::RollSetpoint<double>;                 // control/roll_setpoint.hpp
}  // namespace uses_control
