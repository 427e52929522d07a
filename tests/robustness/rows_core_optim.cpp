// Bad-input rows of the core (geometry, triangle, rotation) and optim (SPSA) layers.
#include "leeway/core/geometry.hpp"
#include "leeway/core/rotation.hpp"
#include "leeway/core/velocity_triangle.hpp"
#include "leeway/optim/spsa.hpp"
#include "robustness/matrix.hpp"

namespace rb {
namespace {

using namespace leeway;
constexpr Expect reject = Expect::reject;
constexpr Expect accept = Expect::may_accept;

template <class S>
RowResult heading_for_course_row() {
  struct T {
    CourseSolution<S> out{};
  };
  struct A {
    S course = S(0.3);
    S airspeed = S(18);
    Vector2<S> wind = Vector2<S>(S(3), S(-2));
  };
  return Row<T, A>("core", "heading_for_course", "core/velocity_triangle.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return heading_for_course(a.course, a.airspeed, a.wind, t.out); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.out.heading, t.out.ground_speed, t.out.crab);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.course = S(v); }, [](A& a, double v) { a.airspeed = S(v); },
                  [](A& a, double v) { a.wind(0) = S(v); }, [](A& a, double v) { a.wind(1) = S(v); }})
      // 200 m/s is a valid airspeed for the triangle (no aircraft limit in this function).
      .airspeed([](A& a, double v) { a.airspeed = S(v); }, reject, reject, accept)
      .run();
}

template <class S>
RowResult project_on_line_row() {
  struct T {
    LineProjection<S> out{};
  };
  struct A {
    Vector2<S> p = Vector2<S>(S(10), S(20));
    Vector2<S> a = Vector2<S>(S(0), S(0));
    Vector2<S> b = Vector2<S>(S(100), S(0));
  };
  return Row<T, A>("core", "project_on_line", "core/geometry.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return project_on_line(a.p, a.a, a.b, t.out); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.out.cross_track, t.out.along_track, t.out.length, t.out.tangent, t.out.closest);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.p(0) = S(v); }, [](A& a, double v) { a.a(1) = S(v); },
                  [](A& a, double v) { a.b(0) = S(v); }})
      .bad(c_samewp, [](A& a) { a.b = a.a; })
      .run();
}

template <class S>
RowResult normalized_row() {
  struct T {
    Quaternion<S> out = Quaternion<S>::Identity();
  };
  struct A {
    Quaternion<S> q = Quaternion<S>(S(0.9), S(0.1), S(-0.2), S(0.3));
  };
  return Row<T, A>("core", "normalized (quaternion)", "core/rotation.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return normalized(a.q, t.out); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.out.coeffs());
        return o;
      })
      .nonfinite({[](A& a, double v) { a.q.w() = S(v); }, [](A& a, double v) { a.q.z() = S(v); }})
      .bad(c_quat, [](A& a) { a.q = Quaternion<S>(S(0), S(0), S(0), S(0)); })
      .run();
}

template <class S>
using Opt = Spsa<S, 2>;

template <class S>
typename Opt<S>::Params spsa_params() {
  typename Opt<S>::Params p{};
  p.seed = 7u;
  return p;
}

// Invalid SPSA parameters, one field at a time: the gain schedule's and the optimizer's own.
template <class S>
std::vector<std::function<void(typename Opt<S>::Params&)>> bad_spsa_params() {
  using P = typename Opt<S>::Params;
  return {[](P& p) { p.gains.a = std::numeric_limits<S>::quiet_NaN(); }, [](P& p) { p.gains.c = S(0); },
          [](P& p) { p.gains.alpha = S(3); }, [](P& p) { p.scale(0) = S(0); },
          [](P& p) { p.lower(0) = S(1); p.upper(0) = S(-1); }, [](P& p) { p.max_rejections = 0; }};
}

template <class S>
RowResult spsa_reset_row() {
  struct T {
    Opt<S> opt{spsa_params<S>()};
  };
  struct A {
    Vector2<S> x0 = Vector2<S>(S(1), S(-2));
  };
  Row<T, A> row("optim", "Spsa::reset", "optim/spsa.hpp", [](T&) {}, A{},
                [](T& t, const A& a) { return t.opt.reset(a.x0, 100); });
  row.observe([](const T& t) {
       Observed o;
       put(o, t.opt.x(), t.opt.ask(), static_cast<double>(t.opt.iteration()));
       return o;
     })
      .nonfinite({[](A& a, double v) { a.x0(0) = S(v); }, [](A& a, double v) { a.x0(1) = S(v); }});
  for (const auto& m : bad_spsa_params<S>()) {
    row.bad_object(c_params, [m](T& t) {
      typename Opt<S>::Params p = spsa_params<S>();
      m(p);
      t.opt = Opt<S>(p);
    });
  }
  return row.run();
}

template <class S>
RowResult gain_schedule_row() {
  // GainSchedule has no Status of its own: its Params reach the user through the Spsa they
  // build, whose reset() reports them. The call builds one and installs it only on ok.
  struct T {
    Opt<S> opt{spsa_params<S>()};
  };
  struct A {
    typename GainSchedule<S>::Params gains{};
  };
  return Row<T, A>("optim", "GainSchedule::Params (Spsa(p).reset)", "optim/gain_schedule.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) {
                     typename Opt<S>::Params p = spsa_params<S>();
                     p.gains = a.gains;
                     Opt<S> o(p);
                     const Status s = o.reset(Vector2<S>(S(1), S(-2)), 100);
                     if (s == Status::ok) t.opt = o;
                     return s;
                   })
      .observe([](const T& t) {
        Observed o;
        put(o, t.opt.x(), t.opt.ask(), t.opt.gains().a, t.opt.gains().c);
        return o;
      })
      .bad(c_params, [](A& a) { a.gains.a = S(-1); })
      .bad(c_params, [](A& a) { a.gains.c = std::numeric_limits<S>::infinity(); })
      .bad(c_params, [](A& a) { a.gains.c = S(1e7); })
      .bad(c_params, [](A& a) { a.gains.gamma = S(-0.1); })
      .bad(c_params, [](A& a) { a.gains.stability = std::numeric_limits<S>::quiet_NaN(); })
      .run();
}

template <class S>
RowResult spsa_tell_row() {
  struct T {
    Opt<S> opt{spsa_params<S>()};
  };
  struct A {
    S y = S(3.5);
  };
  return Row<T, A>("optim", "Spsa::tell", "optim/spsa.hpp",
                   [](T& t) {
                     (void)t.opt.reset(Vector2<S>(S(1), S(-2)), 100);
                     (void)t.opt.tell(S(4));  // first measurement of the iteration
                   },
                   A{}, [](T& t, const A& a) { return t.opt.tell(a.y); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.opt.x(), static_cast<double>(t.opt.iteration()));
        return o;
      })
      // A rejected measurement drops the iteration and draws a new perturbation (documented):
      // the iterate and the iteration count are what must not change.
      .diagnostic({Status::rejected_non_finite, Status::too_many_rejections})
      .no_fresh_compare()
      .nonfinite({[](A& a, double v) { a.y = S(v); }})
      .note("a rejected loss drops the iteration and draws a new perturbation, as documented; the cell "
            "checks the iterate and the iteration count, and the next good loss is not compared with a fresh "
            "optimizer")
      .run();
}

template <class S>
RowResult spsa_calibrate_row() {
  struct T {
    Opt<S> opt{spsa_params<S>()};
    SpsaCalibration<S> out{};
  };
  struct A {
    Vector2<S> x0 = Vector2<S>(S(1), S(-2));
    S loss_offset = S(0);
  };
  return Row<T, A>("optim", "Spsa::calibrate", "optim/spsa.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) {
                     const S off = a.loss_offset;
                     return t.opt.calibrate([off](const Vector2<S>& x) { return x.squaredNorm() + off; }, a.x0, 100, t.out);
                   })
      .observe([](const T& t) {
        Observed o;
        put(o, t.opt.params().gains.a, t.opt.params().gains.c, t.opt.params().gains.stability, t.out.a, t.out.c);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.x0(0) = S(v); }, [](A& a, double v) { a.loss_offset = S(v); }})
      .run();
}

}  // namespace

void add_core_rows(Table& t) {
  RB_BOTH(t, heading_for_course_row);
  RB_BOTH(t, project_on_line_row);
  RB_BOTH(t, normalized_row);
}

void add_optim_rows(Table& t) {
  RB_BOTH(t, spsa_reset_row);
  RB_BOTH(t, spsa_tell_row);
  RB_BOTH(t, spsa_calibrate_row);
  RB_BOTH(t, gain_schedule_row);
}

}  // namespace rb
