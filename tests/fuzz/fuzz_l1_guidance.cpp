// Fuzz harness: L1Guidance (guidance/l1_guidance.hpp), lines and orbits. Bytes -> parameters
// (invalid ones must be refused and the old ones kept), then a sequence of steps with decoded
// positions, velocities, paths and time steps. Asserts: the integrator stays finite and within
// its limit; on ok every output is finite and the L1 direction a unit vector; a rejected step changes neither the integrator nor
// the output.
#include "guidance_fuzz.hpp"
#include "leeway/guidance/l1_guidance.hpp"

namespace {

template <class S>
void run(leeway::fuzz::Input& in) {
  using namespace leeway;
  using namespace leeway::fuzz;
  L1Guidance<S> g;
  // set_params does not re-clamp the integrator to a lower limit (the next integrating step
  // does), so the bound checked is the largest limit in force since the start.
  S limit = g.params().xtrack_i_limit;
  while (!in.done()) {
    if (in.range(0, 7) == 0) {
      typename L1Guidance<S>::Params p;
      p.period = in.scalar<S>(S(30));
      p.damping = in.scalar<S>(S(1));
      p.xtrack_i_gain = in.scalar<S>(S(0.1));
      p.xtrack_i_limit = in.scalar<S>(S(0.2));
      p.min_l1_distance = in.scalar<S>(S(1));
      p.max_dt = in.scalar<S>(S(1));
      p.max_capture_angle = in.scalar<S>(S(2));
      p.past_end = static_cast<L1PastEnd>(in.range(0, 2));  // 2: invalid, rejected
      const typename L1Guidance<S>::Params before = g.params();
      const Status st = set_params_checked(g, p);
      if (st != Status::ok) LEEWAY_FUZZ_CHECK(same_bits(g.params().period, before.period));
      limit = std::fmax(limit, g.params().xtrack_i_limit);
      continue;
    }
    const Vector2<S> p = in.matrix<Vector2<S>>(S(1000));
    const Vector2<S> v = in.matrix<Vector2<S>>(S(30));
    const S dt = in.scalar<S>(S(0.5));
    L1Output<S> out;
    out.lateral_accel = S(12345);
    const S integ = g.integrator();
    Status st;
    if (in.boolean()) {
      st = g.update_line(p, v, decode_line<S>(in), dt, out);
    } else {
      st = g.update_orbit(p, v, decode_orbit<S>(in), dt, out);
    }
    LEEWAY_FUZZ_CHECK(std::isfinite(g.integrator()));
    LEEWAY_FUZZ_CHECK(std::abs(g.integrator()) <= limit);
    if (st != Status::ok) {
      LEEWAY_FUZZ_CHECK(same_bits(g.integrator(), integ));
      LEEWAY_FUZZ_CHECK(out.lateral_accel == S(12345));
      continue;
    }
    LEEWAY_FUZZ_CHECK(std::isfinite(out.lateral_accel) && std::isfinite(out.eta) && std::isfinite(out.l1_distance) &&
                      std::isfinite(out.cross_track));
    LEEWAY_FUZZ_CHECK(std::abs(out.eta) <= half_pi<S>);
    LEEWAY_FUZZ_CHECK(out.l1_distance > S(0));
    LEEWAY_FUZZ_CHECK(std::abs(out.nav_direction.norm() - S(1)) < S(1e-3f));
  }
}

}  // namespace

LEEWAY_FUZZ_FLOAT_AND_DOUBLE(run)
