// Core layer self-tests in float: angles, rotations, random numbers, the velocity triangle.
#include <limits>

#include "checks.hpp"
#include "leeway/core.hpp"

namespace leeway::selftest {

void checks_core(Runner& r) {
  using S = float;
  r.section("core/angles");
  r.near(wrap_pi(S(3) * pi<S>), pi<S>, 1e-6f, "wrap_pi(3 pi) = pi");
  r.check(wrap_pi(-pi<S>) == pi<S>, "wrap_pi(-pi) = +pi");
  r.check(wrap_pi(two_pi<S>) == S(0), "wrap_pi(2 pi) = 0");
  r.near(fast_atan(S(1)), pi<S> / S(4), 2.5e-7f, "fast_atan(1) = pi/4");
  r.near(fast_atan(S(-40)), S(-1.54580153f), 2.5e-7f, "fast_atan(-40) = atan(-40)");
  r.near(wrap_two_pi(S(-0.5)), two_pi<S> - S(0.5), 1e-6f, "wrap_two_pi(-0.5)");
  r.near(angle_diff(deg_to_rad(S(10)), deg_to_rad(S(350))), deg_to_rad(S(20)), 1e-6f, "angle_diff through north");
  const S nan = std::numeric_limits<S>::quiet_NaN();
  r.check(!(wrap_pi(nan) == wrap_pi(nan)), "NaN passes through wrap_pi");
  // The float remainder is exact (the fused multiply-add of the target): 1024 turns (an exact
  // product) wrap to exactly 0, and 1e30 to the exact remainder by the float 2 pi, 0.314462185
  // (in exact rational arithmetic on the host).
  r.check(wrap_pi(S(1024) * two_pi<S>) == S(0), "wrap_pi(1024 * 2 pi) = 0 exactly");
  r.check(wrap_pi(S(1e30f)) == S(0.314462185f), "wrap_pi(1e30) = remainder(1e30, 2 pi) exactly");
  // Sine and cosine: within 1e-7 of the exact values (tests/core), plus the float rounding of
  // the references here (3e-8).
  const SinCos<S> sc = fast_sin_cos(S(2.5));
  r.near(sc.sin, S(0.598472118f), 1.5e-7f, "fast_sin(2.5)");
  r.near(sc.cos, S(-0.801143587f), 1.5e-7f, "fast_cos(2.5)");
  r.near(fast_sin(S(-1000)), S(-0.826879561f), 1.5e-7f, "fast_sin(-1000)");
  r.near(fast_cos(S(30000)), S(-0.596429527f), 1.5e-7f, "fast_cos(30000)");
  r.check(fast_sin(S(1e6f)) == fast_sin(wrap_pi(S(1e6f))), "fast_sin beyond 65536 rad: at the wrapped angle");
  r.near(fast_atan2(S(-1), S(-1)), S(-3) * pi<S> / S(4), 4e-7f, "fast_atan2(-1, -1) = -3 pi/4");
  r.near(fast_atan2(S(0), S(-2)), pi<S>, 4e-7f, "fast_atan2(0, -2) = pi");
  r.near(fast_atan2(S(3), S(0)), half_pi<S>, 4e-7f, "fast_atan2(3, 0) = pi/2");

  r.section("core/rotation");
  const Euler<S> e{S(0.3), S(-0.2), S(2.0)};
  const Matrix3<S> m = dcm_from_euler(e);
  const Quaternion<S> q = quat_from_euler(e);
  r.near((q.toRotationMatrix() - m).cwiseAbs().maxCoeff(), S(0), 1e-6f, "quaternion matches matrix");
  const Euler<S> back = euler_from_quat(q);
  r.near(back.roll, e.roll, 1e-5f, "roll round trip");
  r.near(back.pitch, e.pitch, 1e-5f, "pitch round trip");
  r.near(back.yaw, e.yaw, 1e-5f, "yaw round trip");
  r.check(yaw_from_quat(q) == back.yaw, "yaw_from_quat = euler_from_quat's yaw");
  const Vector3<S> nose = dcm_from_euler(Euler<S>{S(0), S(0), half_pi<S>}) * Vector3<S>::UnitX();
  r.near(nose(1), S(1), 1e-6f, "yaw 90 deg points the nose east");

  r.section("core/random");
  Pcg32 g(42u, 54u);
  r.check(g() == 0xa15c02b7u, "pcg32 output 1");
  r.check(g() == 0x7b47f409u, "pcg32 output 2");
  r.check(g() == 0xba1d3330u, "pcg32 output 3");
  Pcg32 h(3u);
  float sum = 0.0f;
  for (int i = 0; i < 1000; ++i) sum += rademacher<S>(h);
  r.check(sum > -160.0f && sum < 160.0f, "rademacher mean within 5 sd");
  float s1 = 0.0f, s2 = 0.0f;
  for (int i = 0; i < 2000; ++i) {
    const float x = normal<S>(h);
    s1 += x;
    s2 += x * x;
  }
  r.near(s1 / 2000.0f, 0.0f, 0.12f, "normal mean (5 se)");
  r.near(s2 / 2000.0f, 1.0f, 0.16f, "normal variance (5 se)");

  r.section("core/triangle");
  CourseSolution<S> sol;
  r.check(heading_for_course(S(0), S(20), Vector2<S>(S(0), S(10)), sol) == Status::ok, "crosswind solvable");
  r.near(sol.heading, deg_to_rad(S(-30)), 1e-5f, "crab 30 deg into the wind");
  r.near(sol.ground_speed, S(17.320508f), 1e-4f, "ground speed 17.32 m/s");
  r.check(heading_for_course(S(0), S(15), Vector2<S>(S(0), S(18.4f)), sol) == Status::infeasible,
          "crosswind above airspeed is infeasible");
  LineProjection<S> pr;
  r.check(project_on_line(Vector2<S>(S(40), S(30)), Vector2<S>(S(0), S(0)), Vector2<S>(S(100), S(0)), pr) ==
              Status::ok,
          "projection on a leg");
  r.near(pr.cross_track, S(30), 1e-5f, "cross-track right of track is positive");
}

}  // namespace leeway::selftest
