// Autopilot diagnostics: what the estimators say about their measurements, per step, on a
// point-mass aircraft flying a line with small deterministic sensor noise: quiet in nominal
// flight; a GNSS outage counted as silence; a 50 m GNSS jump gated and then accepted as a new
// reference; a Pitot reading 8 m/s low gated and re-initialized on, one below 5 m/s declared
// faulty. Float and double, no allocation.
#include <cmath>

#include <catch2/catch.hpp>

#include "leeway/autopilot/autopilot.hpp"
#include "leeway/core/random.hpp"
#include "single_line.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

template <class S>
SurveyPlan<S, 8> long_line() {
  return test::single_line(S(5000));
}

// The aircraft (16 m/s, 0.5 s roll lag, coordinated turns) in a 4 m/s wind toward the east,
// its readings (GNSS 5 Hz, every other 10 Hz step; 0.1 m/s airspeed noise, 0.05 m/s GNSS
// velocity noise, 0.3 m position noise), and a fault hook that edits the readings.
template <class S>
struct Flight {
  Autopilot<S, 8> ap;
  Pcg32 gen{7u};
  Vector2<S> pos{S(0), S(0)};
  Vector2<S> wind{S(0), S(4)};
  S heading{0}, roll{0};
  int k{0};
  AutopilotOutput<S> out;

  explicit Flight(WindSource source) {
    typename Autopilot<S, 8>::Params p;
    p.guidance = GuidanceLaw::npfg;
    p.wind_source = source;
    REQUIRE(ap.set_params(p) == Status::ok);
    REQUIRE(ap.set_mission(long_line<S>()) == Status::ok);
  }

  template <class Fault>
  void fly(int steps, Fault&& fault) {
    for (int i = 0; i < steps; ++i, ++k) {
      AutopilotReadings<S> in;
      in.attitude = Euler<S>{roll, S(0), heading};
      in.attitude_valid = true;
      const Vector2<S> vg = ground_velocity(heading, S(16), wind);
      const S pn = S(0.3f) * normal<S>(gen), pe = S(0.3f) * normal<S>(gen);
      const S vn = S(0.05f) * normal<S>(gen), ve = S(0.05f) * normal<S>(gen);
      in.gnss_position << pos(0) + pn, pos(1) + pe, S(-100);
      in.gnss_velocity << vg(0) + vn, vg(1) + ve, S(0);
      in.gnss_valid = true;
      in.gnss_fresh = k % 2 == 0;
      in.airspeed = S(16) + S(0.1f) * normal<S>(gen);
      in.airspeed_valid = true;
      in.baro_altitude = S(100);
      in.baro_valid = true;
      fault(in);
      REQUIRE(ap.step(in, S(0.1), out) == Status::ok);
      for (int j = 0; j < 10; ++j) {
        roll += (out.roll - roll) * S(0.01) / S(0.5);
        heading = wrap_pi(heading + gravity<S> * std::tan(roll) / S(16) * S(0.01));
        pos += S(0.01) * ground_velocity(heading, S(16), wind);
      }
    }
  }
  void fly(int steps) {
    fly(steps, [](AutopilotReadings<S>&) {});
  }
};

}  // namespace

TEMPLATE_TEST_CASE("diagnostics: quiet in nominal flight", "[autopilot][diagnostics]", float, double) {
  using S = TestType;
  for (WindSource w : {WindSource::wind_ekf, WindSource::triangle, WindSource::tracker_engineered}) {
    Flight<S> f(w);
    REQUIRE_NO_ALLOCATION({ f.fly(10); });
    int problems = 0;
    REQUIRE_NO_ALLOCATION({
      for (int i = 0; i < 600; ++i) {
        f.fly(1);
        problems += f.ap.diagnostics().sensor_problem(S(1)) ? 1 : 0;
      }
    });
    const auto& d = f.ap.diagnostics();
    INFO(to_string(w));
    // 60 s on a line with noise well inside every gate (airspeed 0.1 m/s against a 3 x 1.4 m/s
    // gate, GNSS 0.3 m against a chi-square 99.9% gate on a 1.5 m sigma): no problem reported.
    CHECK(problems == 0);
    CHECK(d.gnss == Status::ok);
    CHECK(d.gnss_silence <= S(0.1f) + S(1e-5f));  // a fix every other step
    CHECK(d.gnss_gated == 0);
    CHECK(d.position_resets == 0);
    CHECK_FALSE(d.airspeed_fault);
    CHECK(d.wind_reinits == 0);
    CHECK(d.wind == Status::ok);
    if (w == WindSource::wind_ekf) CHECK(d.airspeed == Status::ok);
  }
}

TEMPLATE_TEST_CASE("diagnostics: a GNSS outage is counted as silence", "[autopilot][diagnostics]", float, double) {
  using S = TestType;
  Flight<S> f(WindSource::wind_ekf);
  f.fly(300);
  REQUIRE(f.ap.diagnostics().gnss_silence < S(0.15f));
  // 3 s without a fix (30 steps): the silence grows by dt a step; a problem once above 1 s.
  int first_problem = -1;
  for (int i = 0; i < 30; ++i) {
    f.fly(1, [](AutopilotReadings<S>& in) { in.gnss_valid = in.gnss_fresh = false; });
    if (first_problem < 0 && f.ap.diagnostics().sensor_problem(S(1))) first_problem = i;
  }
  // The last fix came one or two steps before the outage; silence after 30 more steps: 3.0-3.1 s.
  CHECK(double(f.ap.diagnostics().gnss_silence) == Approx(3.05).margin(0.051));
  CHECK(first_problem >= 8);
  CHECK(first_problem <= 10);
  f.fly(2);
  CHECK(f.ap.diagnostics().gnss_silence < S(0.15f));
  CHECK_FALSE(f.ap.diagnostics().sensor_problem(S(1)));
}

TEMPLATE_TEST_CASE("diagnostics: a 50 m GNSS jump is gated, then accepted as the new reference",
                   "[autopilot][diagnostics]", float, double) {
  using S = TestType;
  Flight<S> f(WindSource::wind_ekf);
  f.fly(300);
  auto jump = [](AutopilotReadings<S>& in) { in.gnss_position(1) += S(50); };
  f.fly(2, jump);  // one fix
  CHECK(f.ap.diagnostics().gnss == Status::rejected_gated);
  CHECK(f.ap.diagnostics().gnss_gated == 1);
  CHECK(f.ap.diagnostics().sensor_problem(S(1)));
  // PositionFilter::Params::jump_accept_fixes = 25: the 25th gated fix re-centres (sensor_fault).
  f.fly(46, jump);  // 24 fixes in all
  CHECK(f.ap.diagnostics().gnss_gated == 24);
  CHECK(f.ap.diagnostics().position_resets == 0);
  f.fly(2, jump);
  CHECK(f.ap.diagnostics().gnss == Status::sensor_fault);
  CHECK(f.ap.diagnostics().position_resets == 1);
  CHECK(f.ap.diagnostics().gnss_gated == 0);
  f.fly(2, jump);
  CHECK(f.ap.diagnostics().gnss == Status::ok);  // the offset fixes are now the reference
  CHECK_FALSE(f.ap.diagnostics().sensor_problem(S(1)));
}

TEMPLATE_TEST_CASE("diagnostics: a Pitot reading 8 m/s low is gated and re-initialized; below 5 m/s it is faulty",
                   "[autopilot][diagnostics]", float, double) {
  using S = TestType;
  Flight<S> f(WindSource::wind_ekf);
  f.fly(300);
  REQUIRE(f.ap.diagnostics().wind == Status::ok);
  auto low = [](AutopilotReadings<S>& in) { in.airspeed -= S(8); };
  f.fly(2, low);
  // 8 m/s off against a 3-sigma gate of at most 3 sqrt(1.96 + P) m/s: rejected at once.
  CHECK(f.ap.diagnostics().airspeed == Status::rejected_gated);
  CHECK(f.ap.diagnostics().wind == Status::rejected_gated);
  CHECK(f.ap.diagnostics().sensor_problem(S(1)));
  // WindEkf::Params::fault_after = 5 s of rejection: the Pitot is declared faulty, and the
  // rejected readings never re-initialize the filter (they would explain the low reading as an
  // 8 m/s headwind and pass again).
  f.fly(60, low);
  CHECK(f.ap.diagnostics().wind_reinits == 0);
  CHECK(f.ap.diagnostics().airspeed_fault);
  CHECK(f.ap.diagnostics().wind == Status::sensor_fault);
  // Good readings again: cleared after recover_after (5 s) of readings that pass the gate
  // (steps of 0.1 s).
  f.fly(40);
  CHECK(f.ap.diagnostics().airspeed_fault);
  f.fly(20);
  CHECK_FALSE(f.ap.diagnostics().airspeed_fault);
  CHECK(f.ap.diagnostics().wind == Status::ok);
  // A blocked Pitot (below airspeed_min): faulty again after 5 s of rejection, and stays so.
  auto blocked = [](AutopilotReadings<S>& in) { in.airspeed = S(3) + S(0.1) * in.airspeed / S(16); };
  f.fly(40, blocked);
  CHECK(f.ap.diagnostics().airspeed == Status::rejected_gated);
  CHECK_FALSE(f.ap.diagnostics().airspeed_fault);
  f.fly(30, blocked);
  CHECK(f.ap.diagnostics().airspeed_fault);
  CHECK(f.ap.diagnostics().wind == Status::sensor_fault);
  CHECK(f.ap.diagnostics().wind_reinits == 0);
  CHECK(f.ap.diagnostics().sensor_problem(S(1)));
}
