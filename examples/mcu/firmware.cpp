// leeway firmware for the Cortex-M4F (QEMU mps2-an386): a 10 Hz loop on synthetic sensor data,
// in float, running the library's blocks the way an autopilot module would. Each block's step
// sits in its own non-inlined function (leeway_step_*) so that the size report can attribute
// code to it; leeway_step_10hz is the complete step whose stack high-water mark is measured.
//
// Synthetic flight: 16 m/s airspeed, a 150 m orbit flown at constant bank, in a steady wind of
// (3, -2) m/s (north, east), for 120 s. The check at the end: the published wind is within
// 0.2 m/s of the truth, and the step never rejected a good reading.
#include <cmath>
#include <cstdint>

#include "board.hpp"
#include "leeway/core.hpp"
#include "selftest.hpp"

namespace {
using S = float;
using leeway::Vector2;

struct Readings {
  S heading;                ///< [rad]
  S true_airspeed;          ///< [m/s]
  Vector2<S> gnss_velocity; ///< ground velocity north, east [m/s]
  S wanted_course;          ///< [rad]
};

struct Outputs {
  Vector2<S> wind{Vector2<S>::Zero()};  ///< published wind estimate (toward) [m/s]
  S heading_command{0};                 ///< heading that flies the wanted course [rad]
  leeway::Status status{leeway::Status::not_initialized};
};

struct State {
  Vector2<S> wind_filtered{Vector2<S>::Zero()};
  bool initialized{false};
};

State g_state;
}  // namespace

// 2-D triangle and a first-order low-pass (tau 10 s at 10 Hz): the simplest wind source.
extern "C" __attribute__((noinline)) leeway::Status leeway_step_triangle(const Readings& in, State& st) {
  if (!leeway::all_finite(in.heading, in.true_airspeed, in.gnss_velocity)) return leeway::Status::rejected_non_finite;
  if (!(in.true_airspeed > S(5))) return leeway::Status::rejected_out_of_range;
  const Vector2<S> raw = leeway::wind_from_triangle(in.gnss_velocity, in.heading, in.true_airspeed);
  if (!st.initialized) {
    st.wind_filtered = raw;
    st.initialized = true;
  } else {
    const S k = S(0.1) / (S(10) + S(0.1));
    st.wind_filtered += k * (raw - st.wind_filtered);
  }
  return leeway::Status::ok;
}

// Course to heading through the inverse triangle with the published wind.
extern "C" __attribute__((noinline)) leeway::Status leeway_step_course_to_heading(S course, S airspeed,
                                                                                const Vector2<S>& wind, S& heading) {
  leeway::CourseSolution<S> sol;
  const leeway::Status st = leeway::heading_for_course(course, airspeed, wind, sol);
  if (st == leeway::Status::ok) heading = sol.heading;
  return st;
}

// The complete 10 Hz step.
extern "C" __attribute__((noinline)) void leeway_step_10hz(const Readings& in, Outputs& out) {
  out.status = leeway_step_triangle(in, g_state);
  if (out.status != leeway::Status::ok) return;
  out.wind = g_state.wind_filtered;
  out.status = leeway_step_course_to_heading(in.wanted_course, in.true_airspeed, out.wind, out.heading_command);
}

namespace {
void print_value(const char* label, float v) {
  char buf[16];
  leeway::mcu::write(label);
  leeway::mcu::write(leeway::selftest::format_float(buf, v));
  leeway::mcu::write("\n");
}
}  // namespace

extern "C" int app_main() {
  leeway::mcu::write("leeway firmware: 10 Hz loop on synthetic data (float)\n");
  const Vector2<S> true_wind(S(3), S(-2));
  const S airspeed = S(16), radius = S(150), dt = S(0.1);
  const S turn_rate = airspeed / radius;
  leeway::Pcg32 gen(7u);

  Outputs out;
  int rejected = 0;
  const std::uintptr_t sp_at_call = leeway::mcu::stack_pointer();
  leeway::mcu::paint_stack();
  for (int k = 0; k < 1200; ++k) {
    const S heading = leeway::wrap_pi(turn_rate * dt * S(k));
    Readings in;
    in.heading = heading + S(0.01) * leeway::normal<S>(gen);
    in.true_airspeed = airspeed + S(0.3) * leeway::normal<S>(gen);
    in.gnss_velocity = leeway::ground_velocity(heading, airspeed, true_wind);
    in.gnss_velocity += Vector2<S>(S(0.1) * leeway::normal<S>(gen), S(0.1) * leeway::normal<S>(gen));
    in.wanted_course = leeway::course_of(in.gnss_velocity);
    leeway_step_10hz(in, out);
    rejected += out.status == leeway::Status::ok ? 0 : 1;
  }
  const std::uintptr_t low = leeway::mcu::stack_low_water();
  char buf[16];
  leeway::mcu::write("stack high-water of the 10 Hz step: ");
  leeway::mcu::write(leeway::selftest::format_int(buf, static_cast<long>(sp_at_call - low)));
  leeway::mcu::write(" bytes\n");
  print_value("wind north [m/s]: ", out.wind(0));
  print_value("wind east [m/s]: ", out.wind(1));
  const S err = (out.wind - true_wind).norm();
  print_value("wind error [m/s]: ", err);
  const bool ok = rejected == 0 && err < S(0.2);
  leeway::mcu::write(ok ? "1 passed, 0 failed\n" : "0 passed, 1 failed\n");
  return ok ? 0 : 1;
}
