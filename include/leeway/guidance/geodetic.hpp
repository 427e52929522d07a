// Geodetic (WGS-84 lat/lon/alt, radians) to local NED about a reference and back: the azimuthal
// equidistant projection (Snyder, USGS PP 1395, 1987, sec. 25) scaled by the meridian and
// prime-vertical radii at the reference, down = -(alt - ref alt). Horizontal error against the
// exact ECEF tangent plane: below 0.25 m at 10 km (tested); down ignores the d^2/(2R) curvature
// drop (7.9 m at 10 km). Use double for sub-metre work (float resolves about 0.5 m).
#pragma once

#include <cmath>

#include "leeway/core/angles.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway {

/// A geodetic position on the WGS-84 ellipsoid.
template <class Scalar>
struct Geodetic {
  Scalar latitude{0};   ///< [rad], north positive, |lat| <= pi/2
  Scalar longitude{0};  ///< [rad], east positive
  Scalar altitude{0};   ///< height above the ellipsoid (or any datum used consistently) [m]
};

/// WGS-84 semi-major axis [m].
template <class Scalar>
inline constexpr Scalar wgs84_a = Scalar(6378137.0L);
/// WGS-84 first eccentricity squared, f (2 - f) with f = 1 / 298.257223563.
template <class Scalar>
inline constexpr Scalar wgs84_e2 = Scalar(6.69437999014e-3L);

/// Local NED frame about a geodetic reference point.
template <class Scalar>
class LocalFrame {
 public:
  /// Sets the reference. rejected_non_finite; rejected_out_of_range for |latitude| > 89 deg
  /// (the east axis is undefined at a pole). The old reference stays on rejection.
  [[nodiscard]] Status set_reference(const Geodetic<Scalar>& ref) noexcept {
    if (!all_finite(ref.latitude, ref.longitude, ref.altitude)) return Status::rejected_non_finite;
    if (!(std::abs(ref.latitude) <= deg_to_rad(Scalar(89)))) return Status::rejected_out_of_range;
    ref_ = ref;
    sin_lat0_ = std::sin(ref.latitude);
    cos_lat0_ = std::cos(ref.latitude);
    const Scalar w2 = Scalar(1) - wgs84_e2<Scalar> * sin_lat0_ * sin_lat0_;
    const Scalar w = std::sqrt(w2);
    radius_north_ = wgs84_a<Scalar> * (Scalar(1) - wgs84_e2<Scalar>) / (w2 * w) + ref.altitude;
    radius_east_ = wgs84_a<Scalar> / w + ref.altitude;
    initialized_ = true;
    return Status::ok;
  }

  /// True once a reference is set.
  bool initialized() const noexcept { return initialized_; }
  /// The reference point.
  const Geodetic<Scalar>& reference() const noexcept { return ref_; }

  /// Geodetic to local NED. not_initialized, rejected_non_finite, rejected_out_of_range for
  /// |latitude| > pi/2 or a point more than a quarter of the earth away. `ned` written on ok.
  [[nodiscard]] Status to_ned(const Geodetic<Scalar>& g, Vector3<Scalar>& ned) const noexcept {
    if (!initialized_) return Status::not_initialized;
    if (!all_finite(g.latitude, g.longitude, g.altitude)) return Status::rejected_non_finite;
    if (!(std::abs(g.latitude) <= half_pi<Scalar>)) return Status::rejected_out_of_range;
    const Scalar dlat = g.latitude - ref_.latitude;
    const Scalar dlon = wrap_pi(g.longitude - ref_.longitude);
    const Scalar cos_lat = std::cos(g.latitude);
    const Scalar s = std::sin(Scalar(0.5) * dlon);
    // Orthographic coordinates on the unit sphere, written to keep precision for small offsets.
    const Scalar y = std::sin(dlat) + Scalar(2) * sin_lat0_ * cos_lat * s * s;
    const Scalar x = cos_lat * std::sin(dlon);
    const Scalar cos_c = sin_lat0_ * std::sin(g.latitude) + cos_lat0_ * cos_lat * std::cos(dlon);
    if (!(cos_c > Scalar(0))) return Status::rejected_out_of_range;
    const Scalar sin_c = std::sqrt(x * x + y * y);
    const Scalar k = sin_c > Scalar(1e-6f) ? std::asin(clamp(sin_c, Scalar(0), Scalar(1))) / sin_c
                                           : Scalar(1) + sin_c * sin_c / Scalar(6);
    ned = Vector3<Scalar>(k * y * radius_north_, k * x * radius_east_, ref_.altitude - g.altitude);
    return Status::ok;
  }

  /// Local NED to geodetic (the exact inverse of to_ned). not_initialized,
  /// rejected_non_finite, rejected_out_of_range beyond a quarter of the earth. `g` on ok.
  [[nodiscard]] Status to_geodetic(const Vector3<Scalar>& ned, Geodetic<Scalar>& g) const noexcept {
    if (!initialized_) return Status::not_initialized;
    if (!all_finite(ned)) return Status::rejected_non_finite;
    const Scalar y = ned(0) / radius_north_;
    const Scalar x = ned(1) / radius_east_;
    const Scalar c = std::sqrt(x * x + y * y);
    if (!(c < half_pi<Scalar>)) return Status::rejected_out_of_range;
    Geodetic<Scalar> out;
    if (c > Scalar(1e-6f)) {
      const Scalar sc = std::sin(c), cc = std::cos(c);
      // sin(lat) - sin(lat0), kept small: sin(lat0)(cos c - 1) + y sin c cos(lat0) / c.
      const Scalar half = std::sin(Scalar(0.5) * c);
      const Scalar dsin = -Scalar(2) * half * half * sin_lat0_ + y * (sc / c) * cos_lat0_;
      out.latitude = ref_.latitude + delta_asin(dsin);
      out.longitude = wrap_pi(ref_.longitude + std::atan2(x * sc, c * cos_lat0_ * cc - y * sin_lat0_ * sc));
    } else {
      out.latitude = ref_.latitude + y;
      out.longitude = wrap_pi(ref_.longitude + x / cos_lat0_);
    }
    out.altitude = ref_.altitude - ned(2);
    g = out;
    return Status::ok;
  }

 private:
  // asin(sin(lat0) + d) - lat0 without cancelling digits: with s1 = sin(lat0) + d,
  // c1 = sqrt(1 - s1^2), the difference is atan2(s1 cos(lat0) - c1 sin(lat0), c1 cos(lat0) + s1 sin(lat0))
  // and s1 cos(lat0) - c1 sin(lat0) = d cos(lat0) - sin(lat0) (c1 - cos(lat0)),
  // c1 - cos(lat0) = -(2 sin(lat0) d + d^2) / (c1 + cos(lat0)).
  Scalar delta_asin(Scalar d) const noexcept {
    const Scalar s1 = clamp(sin_lat0_ + d, Scalar(-1), Scalar(1));
    const Scalar c1 = std::sqrt(Scalar(1) - s1 * s1);
    const Scalar dc = -(Scalar(2) * sin_lat0_ * d + d * d) / (c1 + cos_lat0_);
    return std::atan2(d * cos_lat0_ - sin_lat0_ * dc, c1 * cos_lat0_ + s1 * sin_lat0_);
  }

  Geodetic<Scalar> ref_{};
  Scalar sin_lat0_{0};
  Scalar cos_lat0_{1};
  Scalar radius_north_{wgs84_a<Scalar>};
  Scalar radius_east_{wgs84_a<Scalar>};
  bool initialized_{false};
};

}  // namespace leeway
