// leeway::Status: the one result code of the whole library.
// Every function that takes measurements or parameters returns a [[nodiscard]] Status; on
// anything but Status::ok the block's state is left exactly as it was (docs/design.md).
#pragma once

#include <cstdint>

namespace leeway {

/// Result of an update, a query or a configuration call.
enum class Status : std::uint8_t {
  ok = 0,                ///< accepted
  rejected_non_finite,   ///< an input was NaN or infinite
  rejected_bad_dt,       ///< time step <= 0 or above the block's limit
  rejected_out_of_range, ///< an input outside its physical range (negative airspeed, ...)
  rejected_gated,        ///< measurement failed its innovation gate
  not_initialized,       ///< the block needs an initialization it has not had
  numerically_singular,  ///< a matrix that must be inverted or factored is not positive
  infeasible,            ///< the request cannot be met (a course that cannot be flown, ...)
  invalid_params,        ///< a Params struct failed its valid() check
  not_observable,        ///< the data so far cannot determine the estimate
  degenerate_geometry,   ///< coinciding waypoints, a route with no legs, a zero-norm quaternion
  capacity_exceeded,     ///< a fixed capacity (MaxWaypoints, ...) would be exceeded
  budget_exhausted,      ///< an optimizer ran out of iterations or evaluations
  too_many_rejections,   ///< an optimizer stopped after repeated rejected iterations
  stalled,               ///< an optimizer's stall rule ended the run
  sensor_fault,          ///< a sensor was declared faulty (stale, frozen, persistently gated)
  not_compiled_in,       ///< a choice (wind source, guidance law, form) this build did not compile in
  count_                 ///< number of codes; not a result
};

/// True for Status::ok.
constexpr bool is_ok(Status s) noexcept { return s == Status::ok; }

/// A short, stable, lower-case name for a status (never null).
constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::ok: return "ok";
    case Status::rejected_non_finite: return "rejected_non_finite";
    case Status::rejected_bad_dt: return "rejected_bad_dt";
    case Status::rejected_out_of_range: return "rejected_out_of_range";
    case Status::rejected_gated: return "rejected_gated";
    case Status::not_initialized: return "not_initialized";
    case Status::numerically_singular: return "numerically_singular";
    case Status::infeasible: return "infeasible";
    case Status::invalid_params: return "invalid_params";
    case Status::not_observable: return "not_observable";
    case Status::degenerate_geometry: return "degenerate_geometry";
    case Status::capacity_exceeded: return "capacity_exceeded";
    case Status::budget_exhausted: return "budget_exhausted";
    case Status::too_many_rejections: return "too_many_rejections";
    case Status::stalled: return "stalled";
    case Status::sensor_fault: return "sensor_fault";
    case Status::not_compiled_in: return "not_compiled_in";
    case Status::count_: break;
  }
  return "unknown";
}

}  // namespace leeway
