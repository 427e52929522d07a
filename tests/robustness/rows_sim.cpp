// Bad-input rows of the sim layer (the plant: Dryden turbulence, fixed-wing model, wind field,
// sensors, the plant that composes them).
#include "leeway/sim/dryden.hpp"
#include "leeway/sim/fixed_wing.hpp"
#include "leeway/sim/plant.hpp"
#include "leeway/sim/sensors.hpp"
#include "leeway/sim/wind_field.hpp"
#include "robustness/matrix.hpp"

namespace rb {
namespace {

using namespace leeway;
using namespace leeway::sim;
constexpr Expect reject = Expect::reject;
constexpr Expect accept = Expect::may_accept;

template <class S>
RowResult dryden_configure_row() {
  struct T {
    DrydenTurbulence<S> d{};
  };
  struct A {
    typename DrydenTurbulence<S>::Params p = DrydenTurbulence<S>::Params::of(Turbulence::moderate);
  };
  return Row<T, A>("sim", "DrydenTurbulence::configure", "sim/dryden.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.d.configure(a.p); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.d.params().w20, t.d.gust());
        return o;
      })
      .bad(c_params, [](A& a) { a.p.w20 = S(-1); })
      .bad(c_params, [](A& a) { a.p.w20 = std::numeric_limits<S>::quiet_NaN(); })
      .run();
}

template <class S>
RowResult dryden_step_row() {
  struct T {
    DrydenTurbulence<S> d{};
    Pcg32 gen{3u};
    Vector3<S> gust = Vector3<S>::Zero();
  };
  struct A {
    S airspeed = S(17);
    S agl = S(100);
    S course = S(0.3);
    S dt = S(0.02);
  };
  return Row<T, A>("sim", "DrydenTurbulence::step", "sim/dryden.hpp",
                   [](T& t) {
                     (void)t.d.configure(DrydenTurbulence<S>::Params::of(Turbulence::moderate));
                     t.d.reset(t.gen);
                   },
                   A{}, [](T& t, const A& a) { return t.d.step(a.airspeed, a.agl, a.course, a.dt, t.gen, t.gust); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.gust, t.d.gust());
        return o;
      })
      .nonfinite({[](A& a, double v) { a.airspeed = S(v); }, [](A& a, double v) { a.agl = S(v); },
                  [](A& a, double v) { a.course = S(v); }, [](A& a, double v) { a.dt = S(v); }})
      .airspeed([](A& a, double v) { a.airspeed = S(v); }, reject, reject, accept)
      // The discretization is exact: any positive step is a valid draw of the process.
      .dt([](A& a, double v) { a.dt = S(v); }, accept, accept)
      .run();
}

template <class S>
typename FixedWing<S>::Start fw_start() {
  typename FixedWing<S>::Start s{};
  s.position = Vector3<S>(S(0), S(0), S(-100));
  s.heading = S(0.2);
  s.airspeed = S(17);
  return s;
}

template <class S>
Observed fw_state(const FixedWing<S>& f) {
  Observed o;
  const auto& x = f.state();
  put(o, x.position, x.ground_velocity, x.air_velocity, x.airspeed, x.bank, x.air_course, x.climb_rate);
  return o;
}

template <class S>
RowResult fw_configure_row() {
  struct T {
    FixedWing<S> f{};
  };
  struct A {
    typename FixedWing<S>::Params p{};
  };
  return Row<T, A>("sim", "FixedWing::configure", "sim/fixed_wing.hpp", [](T& t) { (void)t.f.reset(fw_start<S>()); },
                   A{}, [](T& t, const A& a) { return t.f.configure(a.p); })
      .observe([](const T& t) { return fw_state(t.f); })
      .bad(c_params, [](A& a) { a.p.roll_time_constant = S(0); })
      .bad(c_params, [](A& a) { a.p.airspeed_min = S(30); })
      .bad(c_params, [](A& a) { a.p.max_dt = S(1); })
      .bad(c_params, [](A& a) { a.p.trim_alpha = std::numeric_limits<S>::quiet_NaN(); })
      .run();
}

template <class S>
RowResult fw_reset_row() {
  struct T {
    FixedWing<S> f{};
  };
  struct A {
    typename FixedWing<S>::Start s = fw_start<S>();
  };
  return Row<T, A>("sim", "FixedWing::reset", "sim/fixed_wing.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.f.reset(a.s); })
      .observe([](const T& t) { return fw_state(t.f); })
      .nonfinite({[](A& a, double v) { a.s.position(0) = S(v); }, [](A& a, double v) { a.s.heading = S(v); },
                  [](A& a, double v) { a.s.airspeed = S(v); }, [](A& a, double v) { a.s.wind(1) = S(v); }})
      // Airspeed 0 means "trim airspeed" (documented).
      .airspeed([](A& a, double v) { a.s.airspeed = S(v); }, reject, accept, reject)
      .run();
}

template <class S>
RowResult fw_step_row() {
  struct T {
    FixedWing<S> f{};
  };
  struct A {
    FixedWingCommand<S> cmd{S(0.3), S(1), S(18)};
    Vector3<S> wind = Vector3<S>(S(3), S(-2), S(0));
    S dt = S(0.01);
  };
  return Row<T, A>("sim", "FixedWing::step", "sim/fixed_wing.hpp", [](T& t) { (void)t.f.reset(fw_start<S>()); }, A{},
                   [](T& t, const A& a) { return t.f.step(a.cmd, a.wind, a.dt); })
      .observe([](const T& t) { return fw_state(t.f); })
      .nonfinite({[](A& a, double v) { a.cmd.roll = S(v); }, [](A& a, double v) { a.cmd.climb_rate = S(v); },
                  [](A& a, double v) { a.cmd.airspeed = S(v); }, [](A& a, double v) { a.wind(0) = S(v); },
                  [](A& a, double v) { a.dt = S(v); }})
      // Commanded airspeeds are clamped to the airframe's limits (documented).
      .airspeed([](A& a, double v) { a.cmd.airspeed = S(v); }, accept, accept, accept)
      .dt([](A& a, double v) { a.dt = S(v); }, accept, reject)
      .note("the V columns are commanded airspeeds, clamped to the airframe's limits as documented")
      .run();
}

template <class S>
using Wf = WindField<S>;

template <class S>
typename Wf<S>::Params wf_params() {
  typename Wf<S>::Params p{};
  p.direction = S(0.5);
  p.speed = S(6);
  p.direction_walk = S(0.01);
  p.speed_walk = S(0.05);
  p.turbulence = DrydenTurbulence<S>::Params::of(Turbulence::light);
  return p;
}

template <class S>
RowResult wf_configure_row() {
  struct T {
    Wf<S> w{};
  };
  struct A {
    typename Wf<S>::Params p = wf_params<S>();
  };
  return Row<T, A>("sim", "WindField::configure", "sim/wind_field.hpp", [](T& t) { (void)t.w.configure(wf_params<S>()); },
                   A{}, [](T& t, const A& a) { return t.w.configure(a.p); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.w.drift_direction(), t.w.drift_speed(), t.w.drift_down(), t.w.sample().total);
        return o;
      })
      .bad(c_params, [](A& a) { a.p.speed = S(-1); })
      .bad(c_params, [](A& a) { a.p.speed = S(50); })
      .bad(c_params, [](A& a) { a.p.max_dt = S(0); })
      .bad(c_params, [](A& a) { a.p.direction = std::numeric_limits<S>::quiet_NaN(); })
      .run();
}

template <class S>
RowResult wf_step_row() {
  struct T {
    Wf<S> w{};
    WindSample<S> out{};
  };
  struct A {
    S t = S(12);
    Vector3<S> pos = Vector3<S>(S(100), S(50), S(-100));
    S airspeed = S(17);
    S course = S(0.2);
    S dt = S(0.02);
  };
  return Row<T, A>("sim", "WindField::step", "sim/wind_field.hpp",
                   [](T& t) {
                     (void)t.w.configure(wf_params<S>());
                     t.w.reset(5u);
                   },
                   A{}, [](T& t, const A& a) { return t.w.step(a.t, a.pos, a.airspeed, a.course, a.dt, t.out); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.w.drift_direction(), t.w.drift_speed(), t.w.drift_down(), t.out.total, t.out.mean);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.t = S(v); }, [](A& a, double v) { a.pos(2) = S(v); },
                  [](A& a, double v) { a.airspeed = S(v); }, [](A& a, double v) { a.course = S(v); },
                  [](A& a, double v) { a.dt = S(v); }})
      .airspeed([](A& a, double v) { a.airspeed = S(v); }, reject, reject, accept)
      .dt([](A& a, double v) { a.dt = S(v); }, accept, reject)
      .run();
}

template <class S>
using Sn = Sensors<S>;

template <class S>
AircraftState<S> truth() {
  AircraftState<S> x{};
  x.position = Vector3<S>(S(100), S(20), S(-100));
  x.ground_velocity = Vector3<S>(S(18), S(2), S(0));
  x.air_velocity = Vector3<S>(S(16), S(3), S(0));
  x.airspeed = S(16.3);
  x.attitude = Euler<S>{S(0.1), S(0.03), S(0.2)};
  return x;
}

template <class S>
Observed sensor_state(const Sn<S>& s) {
  Observed o;
  const auto& r = s.readings();
  put(o, r.gnss.position, r.gnss.velocity, r.gnss.valid ? 1.0 : 0.0, r.airspeed.true_airspeed, r.baro.altitude);
  return o;
}

template <class S>
RowResult sensors_configure_row() {
  struct T {
    Sn<S> s{};
  };
  struct A {
    typename Sn<S>::Params p{};
  };
  return Row<T, A>("sim", "Sensors::configure", "sim/sensors.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.s.configure(a.p); })
      .observe([](const T& t) { return sensor_state(t.s); })
      .bad(c_params, [](A& a) { a.p.gnss.rate_hz = S(0); })
      .bad(c_params, [](A& a) { a.p.gnss.position_noise_h = S(-1); })
      .bad(c_params, [](A& a) { a.p.pitot.rate_hz = std::numeric_limits<S>::quiet_NaN(); })
      .run();
}

template <class S>
RowResult sensors_update_row() {
  struct T {
    Sn<S> s{};
  };
  struct A {
    TimeUs t = 2000000 + 20000;
    AircraftState<S> x = truth<S>();
  };
  return Row<T, A>("sim", "Sensors::update", "sim/sensors.hpp",
                   [](T& t) {
                     t.s.reset(9u, 0);
                     for (TimeUs k = 0; k <= 2000000; k += 20000) (void)t.s.update(k, truth<S>());
                   },
                   A{}, [](T& t, const A& a) { return t.s.update(a.t, a.x); })
      .observe([](const T& t) { return sensor_state(t.s); })
      .nonfinite({[](A& a, double v) { a.x.position(0) = S(v); }, [](A& a, double v) { a.x.ground_velocity(2) = S(v); },
                  [](A& a, double v) { a.x.airspeed = S(v); }, [](A& a, double v) { a.x.attitude.yaw = S(v); },
                  [](A& a, double v) { a.x.body_rates(0) = S(v); }})
      .airspeed([](A& a, double v) { a.x.airspeed = S(v); }, reject, accept, accept)
      // Time in whole microseconds: the step is t minus the previous update.
      .bad(c_dt0, [](A& a) { a.t = 2000000; }, accept)
      .bad(c_dtneg, [](A& a) { a.t = 2000000 - 100000; })
      // (100 s later the good input, at 2.02 s, is in the past: no next-input check there.)
      .bad_object(c_dt100, [](T&) {}, [](A& a) { a.t = 2000000 + 100000000; }, accept)
      .note("time in whole microseconds (no 1e-9 s step); an update at the same time or 100 s later samples "
            "what is due, as documented")
      .run();
}

template <class S>
using Pl = Plant<S>;

template <class S>
RowResult plant_configure_row() {
  struct T {
    Pl<S> p{};
  };
  struct A {
    typename Pl<S>::Params p{};
  };
  return Row<T, A>("sim", "Plant::configure", "sim/plant.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.p.configure(a.p); })
      .observe([](const T& t) { return fw_state(t.p.aircraft()); })
      .bad(c_params, [](A& a) { a.p.aircraft.max_dt = S(-1); })
      .bad(c_params, [](A& a) { a.p.wind.speed = S(-3); })
      .bad(c_params, [](A& a) { a.p.sensors.gnss.rate_hz = S(0); })
      .run();
}

template <class S>
RowResult plant_reset_row() {
  struct T {
    Pl<S> p{};
  };
  struct A {
    typename FixedWing<S>::Start s = fw_start<S>();
  };
  return Row<T, A>("sim", "Plant::reset", "sim/plant.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return t.p.reset(a.s, 4u); })
      .observe([](const T& t) { return fw_state(t.p.aircraft()); })
      .nonfinite({[](A& a, double v) { a.s.position(1) = S(v); }, [](A& a, double v) { a.s.airspeed = S(v); }})
      .airspeed([](A& a, double v) { a.s.airspeed = S(v); }, reject, accept, reject)
      .run();
}

template <class S>
RowResult plant_step_row() {
  struct T {
    Pl<S> p{};
  };
  struct A {
    FixedWingCommand<S> cmd{S(0.2), S(0.5), S(17)};
    S dt = S(0.01);
  };
  return Row<T, A>("sim", "Plant::step", "sim/plant.hpp", [](T& t) { (void)t.p.reset(fw_start<S>(), 4u); }, A{},
                   [](T& t, const A& a) { return t.p.step(a.cmd, a.dt); })
      .observe([](const T& t) {
        Observed o = fw_state(t.p.aircraft());
        put(o, static_cast<double>(t.p.time_us()), t.p.wind().total);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.cmd.roll = S(v); }, [](A& a, double v) { a.cmd.airspeed = S(v); },
                  [](A& a, double v) { a.dt = S(v); }})
      .airspeed([](A& a, double v) { a.cmd.airspeed = S(v); }, accept, accept, accept)
      .dt([](A& a, double v) { a.dt = S(v); }, reject, reject)
      .note("the V columns are commanded airspeeds (clamped); a step must be a whole microsecond or more")
      .run();
}

}  // namespace

void add_sim_rows(Table& t) {
  RB_BOTH(t, dryden_configure_row);
  RB_BOTH(t, dryden_step_row);
  RB_BOTH(t, fw_configure_row);
  RB_BOTH(t, fw_reset_row);
  RB_BOTH(t, fw_step_row);
  RB_BOTH(t, wf_configure_row);
  RB_BOTH(t, wf_step_row);
  RB_BOTH(t, sensors_configure_row);
  RB_BOTH(t, sensors_update_row);
  RB_BOTH(t, plant_configure_row);
  RB_BOTH(t, plant_reset_row);
  RB_BOTH(t, plant_step_row);
}

}  // namespace rb
