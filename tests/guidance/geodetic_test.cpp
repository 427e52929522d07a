#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/guidance/geodetic.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

// The exact reference: WGS-84 geodetic -> ECEF (closed form), then the rotation into the local
// tangent-plane NED at the reference point. Written here independently of the library.
Vector3<double> ecef(double lat, double lon, double alt) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double n = a / std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
  return Vector3<double>((n + alt) * std::cos(lat) * std::cos(lon), (n + alt) * std::cos(lat) * std::sin(lon),
                         (n * (1.0 - e2) + alt) * std::sin(lat));
}

Vector3<double> exact_ned(double lat0, double lon0, double alt0, double lat, double lon, double alt) {
  const Vector3<double> d = ecef(lat, lon, alt) - ecef(lat0, lon0, alt0);
  const double sl = std::sin(lat0), cl = std::cos(lat0), so = std::sin(lon0), co = std::cos(lon0);
  return Vector3<double>(-sl * co * d(0) - sl * so * d(1) + cl * d(2), -so * d(0) + co * d(1),
                         -cl * co * d(0) - cl * so * d(1) - sl * d(2));
}

}  // namespace

TEST_CASE("geodetic: flat-earth error against the exact WGS-84 tangent plane at 10 km", "[guidance][geodetic]") {
  // Stated error (geodetic.hpp): horizontal below 0.25 m within 10 km; down is the altitude
  // difference, which differs from the tangent-plane down by the curvature drop d^2 / (2 R).
  const double lats[] = {0.0, 0.8, -0.6, 1.2};  // 0, 45.8, -34.4, 68.8 deg
  double worst_h = 0.0;
  for (double lat0 : lats) {
    LocalFrame<double> frame;
    REQUIRE(frame.set_reference(Geodetic<double>{lat0, 0.3, 400.0}) == Status::ok);
    for (int k = 0; k < 16; ++k) {
      const double az = k * 3.14159265358979323846 / 8.0;
      const Vector3<double> target(10000.0 * std::cos(az), 10000.0 * std::sin(az), -100.0);  // 100 m above
      Geodetic<double> g;
      REQUIRE_NO_ALLOCATION({ REQUIRE(frame.to_geodetic(target, g) == Status::ok); });
      const Vector3<double> ex = exact_ned(lat0, 0.3, 400.0, g.latitude, g.longitude, g.altitude);
      const double eh = (ex.head<2>() - target.head<2>()).norm();
      worst_h = std::fmax(worst_h, eh);
      CHECK(eh < 0.25);
      // Curvature drop: the tangent plane sees a point at altitude +100 m and 10 km away
      // about 10000^2 / (2 x 6.37e6) = 7.85 m lower (Gaussian radius 6.34e6 .. 6.40e6 m).
      const double drop = ex(2) - target(2);
      CHECK(drop == Approx(1e8 / (2.0 * 6.37e6)).epsilon(0.02));
    }
  }
  WARN("flat-earth worst horizontal error at 10 km, latitudes 0..69 deg: " << worst_h << " m");
}

TEMPLATE_TEST_CASE("geodetic: round trips", "[guidance][geodetic]", float, double) {
  using S = TestType;
  LocalFrame<S> frame;
  Vector3<S> ned;
  CHECK(frame.to_ned(Geodetic<S>{}, ned) == Status::not_initialized);
  const S lat0 = deg_to_rad(S(47.3977)), lon0 = deg_to_rad(S(8.5456));  // PX4's SITL home (Zurich)
  REQUIRE(frame.set_reference(Geodetic<S>{lat0, lon0, S(488)}) == Status::ok);
  // Float resolves about 0.5 m in latitude near 47 deg (ulp of 0.83 rad is 6e-8 rad = 0.38 m).
  const double tol = std::is_same<S, float>::value ? 1.0 : 1e-6;
  const double pts[][3] = {{0, 0, 0}, {1234.5, -6789.0, -55.0}, {-9000.0, 3000.0, 20.0}, {0.5, 0.25, 0.0}};
  for (const auto& q : pts) {
    const Vector3<S> p(static_cast<S>(q[0]), static_cast<S>(q[1]), static_cast<S>(q[2]));
    Geodetic<S> g;
    Vector3<S> back;
    REQUIRE_NO_ALLOCATION({
      REQUIRE(frame.to_geodetic(p, g) == Status::ok);
      REQUIRE(frame.to_ned(g, back) == Status::ok);
    });
    CHECK(double((back - p).norm()) < tol);
  }
  // A known answer: one minute of latitude north. WGS-84 meridian radius at 47.3977 deg:
  // M = a (1 - e^2) / (1 - e^2 sin^2)^1.5 = 6.370054e6 m, plus 488 m altitude; 1' = (M + h) pi / 10800
  // = 1853.12 m (the arc, to 3e-4 m the same as the azimuthal-equidistant distance).
  Geodetic<S> north{lat0 + deg_to_rad(S(1) / S(60)), lon0, S(488)};
  REQUIRE(frame.to_ned(north, ned) == Status::ok);
  const double sl = std::sin(47.3977 * 3.14159265358979 / 180.0), e2 = 6.69437999014e-3;
  const double m = 6378137.0 * (1.0 - e2) / std::pow(1.0 - e2 * sl * sl, 1.5) + 488.0;
  CHECK(double(ned(0)) == Approx(m * 3.14159265358979 / 10800.0).margin(std::is_same<S, float>::value ? 1.0 : 0.01));
  CHECK(double(ned(1)) == Approx(0.0).margin(tol));
  // Rejections leave the output and the reference untouched.
  ned = Vector3<S>(S(1), S(2), S(3));
  CHECK(frame.to_ned(Geodetic<S>{std::numeric_limits<S>::quiet_NaN(), S(0), S(0)}, ned) ==
        Status::rejected_non_finite);
  CHECK(frame.to_ned(Geodetic<S>{S(2), S(0), S(0)}, ned) == Status::rejected_out_of_range);
  CHECK(frame.to_ned(Geodetic<S>{-lat0, lon0 + pi<S>, S(0)}, ned) == Status::rejected_out_of_range);  // antipode
  CHECK(ned(0) == S(1));
  CHECK(frame.set_reference(Geodetic<S>{deg_to_rad(S(89.5)), S(0), S(0)}) == Status::rejected_out_of_range);
  CHECK(frame.reference().latitude == lat0);
}
