// One name from every header leeway/sim.hpp promises (see core_symbols.inc).
namespace uses_sim {
using delay_line = leeway::sim::DelayLine<int, 2>;                  // sim/delay_line.hpp
using dryden = leeway::sim::DrydenTurbulence<double>;               // sim/dryden.hpp
using fixed_wing = leeway::sim::FixedWing<double>;                  // sim/fixed_wing.hpp
using plant = leeway::sim::Plant<double>;                           // sim/plant.hpp
using sensors = leeway::sim::Sensors<double>;                       // sim/sensors.hpp
using wind_field = leeway::sim::WindField<double>;                  // sim/wind_field.hpp
}  // namespace uses_sim
