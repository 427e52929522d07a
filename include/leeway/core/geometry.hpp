// Plane geometry in the horizontal NED plane (north, east): the position of a point relative
// to the line through two points. One definition for guidance's cross-track error and the
// wind tracker's distance to the leg. Cross-track is positive right of track, looking along it.
#pragma once

#include <cmath>

#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"

namespace leeway {

/// Where a point lies relative to the directed line a -> b.
template <class Scalar>
struct LineProjection {
  Scalar cross_track{0};     ///< signed distance to the line [m], positive right of a -> b
  Scalar along_track{0};     ///< distance from a along a -> b to the closest point [m]
  Scalar length{0};          ///< |b - a| [m]
  Vector2<Scalar> tangent{Vector2<Scalar>::UnitX()};  ///< unit vector a -> b
  Vector2<Scalar> closest{Vector2<Scalar>::Zero()};   ///< closest point on the infinite line
};

/// Projects p on the directed line through a and b. Returns degenerate_geometry when a and b
/// coincide (closer than 1e-3 m), rejected_non_finite for a non-finite input and
/// rejected_out_of_range when their distance overflows; `out` is written only on ok.
template <class Scalar>
[[nodiscard]] inline Status project_on_line(const Vector2<Scalar>& p, const Vector2<Scalar>& a,
                                            const Vector2<Scalar>& b, LineProjection<Scalar>& out) noexcept {
  if (!all_finite(p, a, b)) return Status::rejected_non_finite;
  const Vector2<Scalar> ab = b - a;
  const Scalar len = ab.norm();
  // Waypoints so far apart that b - a or its norm overflows: no usable tangent.
  if (!is_finite(len)) return Status::rejected_out_of_range;
  if (!(len > Scalar(1e-3f))) return Status::degenerate_geometry;
  const Vector2<Scalar> t = ab / len;
  const Vector2<Scalar> ap = p - a;
  out.along_track = t.dot(ap);
  out.cross_track = t(0) * ap(1) - t(1) * ap(0);  // 2-D cross product t x ap
  out.length = len;
  out.tangent = t;
  out.closest = a + out.along_track * t;
  return Status::ok;
}

}  // namespace leeway
