// One name from every header leeway/autopilot.hpp promises (see core_symbols.inc).
namespace uses_autopilot {
using autopilot = leeway::Autopilot<double, 8>;                     // autopilot/autopilot.hpp
using position_filter = leeway::PositionFilter<double>;             // autopilot/position_filter.hpp
}  // namespace uses_autopilot
