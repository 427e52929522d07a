// Fuzz harness: the 2-D velocity triangle (core/velocity_triangle.hpp). Bytes -> a sequence of
// (course, airspeed, wind) triples in float or double. Asserts: heading_for_course writes its
// output only on ok; on ok the heading is in (-pi, pi], the ground speed positive and finite,
// the crab within +-pi/2, and for moderate inputs the forward triangle reproduces the course.
#include <cmath>

#include "fuzz_input.hpp"
#include "leeway/core/velocity_triangle.hpp"

namespace {

template <class S>
void run(leeway::fuzz::Input& in) {
  using namespace leeway;
  while (!in.done()) {
    const S course = in.scalar<S>(S(4));
    const S airspeed = in.scalar<S>(S(30));
    const Vector2<S> wind(in.scalar<S>(S(40)), in.scalar<S>(S(40)));
    CourseSolution<S> sol;
    sol.heading = S(123);
    sol.ground_speed = S(-7);
    sol.crab = S(99);
    const Status st = heading_for_course(course, airspeed, wind, sol);
    if (st != Status::ok) {
      LEEWAY_FUZZ_CHECK(sol.heading == S(123) && sol.ground_speed == S(-7) && sol.crab == S(99));
      const bool finite = std::isfinite(course) && std::isfinite(airspeed) && std::isfinite(wind(0)) &&
                          std::isfinite(wind(1));
      LEEWAY_FUZZ_CHECK((st == Status::rejected_non_finite) == !finite);
      continue;
    }
    LEEWAY_FUZZ_CHECK(std::isfinite(sol.heading) && std::isfinite(sol.ground_speed) && std::isfinite(sol.crab));
    LEEWAY_FUZZ_CHECK(sol.heading > -pi<S> && sol.heading <= pi<S>);
    LEEWAY_FUZZ_CHECK(sol.ground_speed > S(0));
    LEEWAY_FUZZ_CHECK(std::abs(sol.crab) <= half_pi<S> * (S(1) + std::numeric_limits<S>::epsilon()));
    // Forward check at physical magnitudes: the ground velocity points along the course and
    // has the reported speed (tolerance: a few roundings of the largest term).
    const S big = std::fmax(airspeed, wind.norm());
    if (std::abs(course) < S(100) && big < S(1e4f) && big > S(1e-3f) && airspeed > S(1e-2f) * big) {
      const Vector2<S> g = ground_velocity(sol.heading, airspeed, wind);
      const S along = g(0) * std::cos(course) + g(1) * std::sin(course);
      const S across = -g(0) * std::sin(course) + g(1) * std::cos(course);
      const S tol = S(200) * std::numeric_limits<S>::epsilon() * big * (S(1) + std::abs(course));
      LEEWAY_FUZZ_CHECK(std::abs(across) <= tol);
      LEEWAY_FUZZ_CHECK(std::abs(along - sol.ground_speed) <= tol);
    }
    // The plain forward and inverse forms: no UB for any input (values are not checked).
    const Vector2<S> gv = ground_velocity(course, airspeed, wind);
    const Vector2<S> back = wind_from_triangle(gv, course, airspeed);
    (void)back;
  }
}

}  // namespace

LEEWAY_FUZZ_FLOAT_AND_DOUBLE(run)
