// Shared by the guidance harnesses: decoded paths (line, orbit) and the output checks.
#pragma once

#include <cmath>

#include "fuzz_input.hpp"
#include "leeway/guidance/path.hpp"

namespace leeway::fuzz {

template <class S>
LinePath<S> decode_line(Input& in) {
  LinePath<S> l;
  l.a = in.matrix<Vector2<S>>(S(1000));
  l.b = in.matrix<Vector2<S>>(S(1000));
  return l;
}

template <class S>
OrbitPath<S> decode_orbit(Input& in) {
  OrbitPath<S> o;
  o.center = in.matrix<Vector2<S>>(S(1000));
  o.radius = in.scalar<S>(S(300));
  o.direction = in.range(-2, 2);
  return o;
}

/// A path point as every path's evaluate gives it: a unit tangent (from a decoded track
/// angle), a curvature and a cross-track error.
template <class S>
PathPoint<S> decode_path_point(Input& in) {
  PathPoint<S> pp;
  const S track = in.scalar<S>(S(4));
  pp.tangent = Vector2<S>(std::cos(track), std::sin(track));
  pp.curvature = in.scalar<S>(S(0.02));
  pp.cross_track = in.scalar<S>(S(200));
  return pp;
}

/// An angle command in (-pi, pi] (tolerance: atan2 results may equal -pi in rounding).
template <class S>
bool angle_ok(S a) {
  return std::isfinite(a) && a >= -pi<S> && a <= pi<S>;
}

}  // namespace leeway::fuzz
