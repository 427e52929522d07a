// One name from every header leeway/optim.hpp promises (see core_symbols.inc).
namespace uses_optim {
using gain_schedule = leeway::GainSchedule<double>;                 // optim/gain_schedule.hpp
using perturbation = leeway::RademacherPerturbation<double, 2>;     // optim/perturbation.hpp
using spsa = leeway::SpsaBudget;                                    // optim/spsa.hpp
}  // namespace uses_optim
