// Fuzz harness: VectorFieldGuidance (guidance/vector_field.hpp), lines and orbits. Bytes ->
// parameters (invalid ones refused), then steps with decoded positions, velocities, airspeed,
// wind and paths. Asserts: on ok every output is finite, the commands are angles in
// (-pi, pi], a feasible solution has a positive ground speed; a rejected step leaves the output.
#include "guidance_fuzz.hpp"
#include "leeway/guidance/vector_field.hpp"

namespace {

template <class S>
void run(leeway::fuzz::Input& in) {
  using namespace leeway;
  using namespace leeway::fuzz;
  VectorFieldGuidance<S> g;
  while (!in.done()) {
    if (in.range(0, 7) == 0) {
      typename VectorFieldGuidance<S>::Params p;
      p.course_inf = in.scalar<S>(S(1.5));
      p.k_line = in.scalar<S>(S(0.1));
      p.k_orbit = in.scalar<S>(S(4));
      (void)set_params_checked(g, p);
      continue;
    }
    const Vector2<S> p = in.matrix<Vector2<S>>(S(1000));
    const Vector2<S> v = in.matrix<Vector2<S>>(S(30));
    const S airspeed = in.scalar<S>(S(30));
    const Vector2<S> wind = in.matrix<Vector2<S>>(S(20));
    VectorFieldOutput<S> out;
    out.course_command = S(12345);
    Status st;
    if (in.boolean()) {
      st = g.update_line(p, v, decode_line<S>(in), airspeed, wind, out);
    } else {
      st = g.update_orbit(p, v, decode_orbit<S>(in), airspeed, wind, out);
    }
    if (st != Status::ok) {
      LEEWAY_FUZZ_CHECK(out.course_command == S(12345));
      continue;
    }
    LEEWAY_FUZZ_CHECK(angle_ok(out.course_command) && angle_ok(out.heading_command));
    LEEWAY_FUZZ_CHECK(std::isfinite(out.course_rate) && std::isfinite(out.heading_rate) && std::isfinite(out.crab) &&
                      std::isfinite(out.ground_speed) && std::isfinite(out.cross_track));
    LEEWAY_FUZZ_CHECK(std::abs(out.crab) <= half_pi<S> * S(1.0001));
    LEEWAY_FUZZ_CHECK(out.feasible ? out.ground_speed > S(0) : out.ground_speed == S(0));
  }
}

}  // namespace

LEEWAY_FUZZ_FLOAT_AND_DOUBLE(run)
