// Air density and airspeed conversions. ISA troposphere (ISO 2533:1975 / ICAO Doc 7488):
// T = T0 - L h, p = p0 (T / T0)^(g0 / (R L)), rho = p / (R T), valid from -500 m to 11 km
// pressure altitude. True airspeed from equivalent airspeed: TAS = EAS sqrt(rho0 / rho).
// Indicated airspeed is taken as equivalent airspeed (calibrated = equivalent below about
// Mach 0.3, where compressibility changes it by under 1%; position error is the scale state
// of the WindEkf); for faster aircraft convert indicated to calibrated/equivalent first.
#pragma once

#include <cmath>

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway {

/// ISA sea-level constants and the troposphere lapse rate (ISO 2533).
template <class Scalar>
struct Isa {
  static constexpr Scalar t0 = Scalar(288.15L);            ///< sea-level temperature [K]
  static constexpr Scalar p0 = Scalar(101325.0L);          ///< sea-level pressure [Pa]
  static constexpr Scalar rho0 = Scalar(1.225L);           ///< sea-level density [kg/m^3]
  static constexpr Scalar lapse = Scalar(0.0065L);         ///< temperature lapse [K/m]
  static constexpr Scalar r_air = Scalar(287.05287L);      ///< specific gas constant of dry air [J/(kg K)]
  static constexpr Scalar exponent = Scalar(5.255877L);    ///< g0 / (R L)
  static constexpr Scalar h_min = Scalar(-500);            ///< lowest tabulated altitude [m]
  static constexpr Scalar h_max = Scalar(11000);           ///< tropopause [m]
};

/// ISA density at a pressure altitude [m]. Rejected (`rho` unchanged): rejected_non_finite,
/// rejected_out_of_range outside [-500 m, 11 km].
template <class Scalar>
[[nodiscard]] inline Status isa_density(Scalar pressure_altitude, Scalar& rho) noexcept {
  using I = Isa<Scalar>;
  if (!is_finite(pressure_altitude)) return Status::rejected_non_finite;
  if (!(pressure_altitude >= I::h_min && pressure_altitude <= I::h_max)) return Status::rejected_out_of_range;
  const Scalar t = I::t0 - I::lapse * pressure_altitude;
  const Scalar p = I::p0 * std::pow(t / I::t0, I::exponent);
  rho = p / (I::r_air * t);
  return Status::ok;
}

/// Density from measured static pressure [Pa] and outside air temperature [K], rho = p / (R T).
/// Rejected (`rho` unchanged): rejected_non_finite; rejected_out_of_range for p outside
/// [1 kPa, 120 kPa] or T outside [150 K, 350 K].
template <class Scalar>
[[nodiscard]] inline Status air_density(Scalar static_pressure, Scalar temperature, Scalar& rho) noexcept {
  if (!all_finite(static_pressure, temperature)) return Status::rejected_non_finite;
  if (!(static_pressure >= Scalar(1000) && static_pressure <= Scalar(120000)) ||
      !(temperature >= Scalar(150) && temperature <= Scalar(350))) {
    return Status::rejected_out_of_range;
  }
  rho = static_pressure / (Isa<Scalar>::r_air * temperature);
  return Status::ok;
}

/// True airspeed from equivalent (or indicated, see above) airspeed and density.
/// Rejected (`tas` unchanged): rejected_non_finite; rejected_out_of_range for a negative
/// airspeed, a density outside (0.01, 2] kg/m^3 or a result that overflows.
template <class Scalar>
[[nodiscard]] inline Status true_from_equivalent_airspeed(Scalar eas, Scalar rho, Scalar& tas) noexcept {
  if (!all_finite(eas, rho)) return Status::rejected_non_finite;
  if (!(eas >= Scalar(0)) || !(rho > Scalar(0.01f) && rho <= Scalar(2))) return Status::rejected_out_of_range;
  const Scalar t = eas * std::sqrt(Isa<Scalar>::rho0 / rho);
  if (!is_finite(t)) return Status::rejected_out_of_range;  // found by fuzz_wind_triangle
  tas = t;
  return Status::ok;
}

/// Equivalent airspeed from true airspeed and density (the inverse). Same rejections.
template <class Scalar>
[[nodiscard]] inline Status equivalent_from_true_airspeed(Scalar tas, Scalar rho, Scalar& eas) noexcept {
  if (!all_finite(tas, rho)) return Status::rejected_non_finite;
  if (!(tas >= Scalar(0)) || !(rho > Scalar(0.01f) && rho <= Scalar(2))) return Status::rejected_out_of_range;
  const Scalar e = tas * std::sqrt(rho / Isa<Scalar>::rho0);
  if (!is_finite(e)) return Status::rejected_out_of_range;
  eas = e;
  return Status::ok;
}

}  // namespace leeway
