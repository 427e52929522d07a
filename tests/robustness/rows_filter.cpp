// Bad-input rows of the filter layer: KalmanFilter, Ekf, Ukf, their gates, the small-matrix
// numerics they stand on.
#include "leeway/filter/ekf.hpp"
#include "leeway/filter/gating.hpp"
#include "leeway/filter/kalman_filter.hpp"
#include "leeway/filter/models.hpp"
#include "leeway/filter/small_matrix.hpp"
#include "leeway/filter/ukf.hpp"
#include "robustness/matrix.hpp"

namespace rb {
namespace {

using namespace leeway;
constexpr Expect accept = Expect::may_accept;

// A filter's estimate: state, covariance, initialized.
template <class F>
Observed filter_state(const F& f) {
  Observed o;
  put(o, f.state(), f.covariance(), f.initialized() ? 1.0 : 0.0);
  return o;
}

// A position-like 2-state filter (position, velocity) with a position measurement. The GNSS
// jump is a measurement 1 km from the estimate under a 99% chi-square gate.
template <class S>
using Kf = KalmanFilter<S, 2, 1>;

template <class S>
typename Kf<S>::Model kf_model() {
  typename Kf<S>::Model m{};
  m.f << S(1), S(0.1), S(0), S(1);
  m.q << S(0.01), S(0), S(0), S(0.01);
  m.h << S(1), S(0);
  m.r << S(4);
  return m;
}

template <class S>
void kf_setup(Kf<S>& f) {
  (void)f.set_model(kf_model<S>());
  (void)f.init(Vector2<S>(S(5), S(1)), Eigen::Matrix<S, 2, 2>::Identity() * S(2));
}

// Gates that fail Gate::valid(): the "bad params" of an update.
template <class S>
std::vector<Gate<S>> bad_gates() {
  Gate<S> bad_level = Gate<S>::chi_square(Confidence::p99);
  bad_level.confidence = Confidence::count_;
  return {Gate<S>::sigma(S(-1)), Gate<S>::sigma(S(0)), Gate<S>::sigma(std::numeric_limits<S>::quiet_NaN()),
          Gate<S>::sigma(std::numeric_limits<S>::infinity()), bad_level};
}

template <class S>
RowResult kf_set_model_row() {
  struct T {
    Kf<S> f{};
  };
  struct A {
    typename Kf<S>::Model m = kf_model<S>();
  };
  return Row<T, A>("filter", "KalmanFilter::set_model", "filter/kalman_filter.hpp", [](T& t) { kf_setup(t.f); }, A{},
                   [](T& t, const A& a) { return t.f.set_model(a.m); })
      .observe([](const T& t) { return filter_state(t.f); })
      .nonfinite({[](A& a, double v) { a.m.f(0, 1) = S(v); }, [](A& a, double v) { a.m.q(0, 0) = S(v); },
                  [](A& a, double v) { a.m.h(0, 0) = S(v); }, [](A& a, double v) { a.m.r(0, 0) = S(v); }})
      .bad(c_params, [](A& a) { a.m.q(0, 1) = S(1); })  // Q not symmetric
      .bad(c_params, [](A& a) { a.m.r(0, 0) = S(-1); })
      .run();
}

template <class S>
RowResult kf_set_params_row() {
  struct T {
    Kf<S> f{};
  };
  struct A {
    typename Kf<S>::Params p{};
  };
  return Row<T, A>("filter", "KalmanFilter::set_params", "filter/kalman_filter.hpp", [](T& t) { kf_setup(t.f); },
                   A{}, [](T& t, const A& a) { return t.f.set_params(a.p); })
      .observe([](const T& t) { return filter_state(t.f); })
      .bad(c_params, [](A& a) { a.p.bounds.variance_min(0) = S(-1); })
      .bad(c_params, [](A& a) { a.p.bounds.variance_min(1) = std::numeric_limits<S>::quiet_NaN(); })
      .bad(c_params, [](A& a) { a.p.bounds.variance_max(0) = S(0); })
      .bad(c_params, [](A& a) {
        a.p.bounds.variance_min(0) = S(2);
        a.p.bounds.variance_max(0) = S(1);
      })
      .run();
}

template <class S>
RowResult kf_init_row() {
  struct T {
    Kf<S> f{};
  };
  struct A {
    Vector2<S> x0 = Vector2<S>(S(1), S(2));
    Eigen::Matrix<S, 2, 2> p0 = Eigen::Matrix<S, 2, 2>::Identity();
  };
  return Row<T, A>("filter", "KalmanFilter::init (FilterCore::init)", "filter/filter_core.hpp",
                   [](T& t) { kf_setup(t.f); }, A{}, [](T& t, const A& a) { return t.f.init(a.x0, a.p0); })
      .observe([](const T& t) { return filter_state(t.f); })
      .nonfinite({[](A& a, double v) { a.x0(0) = S(v); }, [](A& a, double v) { a.p0(1, 1) = S(v); },
                  [](A& a, double v) { a.p0(0, 1) = a.p0(1, 0) = S(v); }})
      .run();
}

template <class S>
RowResult kf_predict_row() {
  using F = KalmanFilter<S, 2, 1, 1>;
  struct T {
    F f{};
  };
  struct A {
    Vector<S, 1> u = Vector<S, 1>::Constant(S(0.5));
  };
  return Row<T, A>("filter", "KalmanFilter::predict", "filter/kalman_filter.hpp",
                   [](T& t) {
                     typename F::Model m{};
                     m.f << S(1), S(0.1), S(0), S(1);
                     m.b << S(0), S(0.1);
                     m.q = Eigen::Matrix<S, 2, 2>::Identity() * S(0.01);
                     m.h << S(1), S(0);
                     (void)t.f.set_model(m);
                     (void)t.f.init(Vector2<S>(S(5), S(1)), Eigen::Matrix<S, 2, 2>::Identity());
                   },
                   A{}, [](T& t, const A& a) { return t.f.predict(a.u); })
      .observe([](const T& t) { return filter_state(t.f); })
      .nonfinite({[](A& a, double v) { a.u(0) = S(v); }})
      .note("a fixed-step linear model: no dt argument")
      .run();
}

template <class S>
RowResult kf_update_row() {
  struct T {
    Kf<S> f{};
  };
  struct A {
    S z = S(6);
    Gate<S> gate = Gate<S>::chi_square(Confidence::p99);
  };
  Row<T, A> row("filter", "KalmanFilter::update", "filter/kalman_filter.hpp", [](T& t) { kf_setup(t.f); }, A{},
                [](T& t, const A& a) { return t.f.update(Vector<S, 1>::Constant(a.z), a.gate); });
  row.observe([](const T& t) { return filter_state(t.f); })
      .nonfinite({[](A& a, double v) { a.z = S(v); }})
      .bad(c_jump, [](A& a) { a.z += S(1000); });
  for (const Gate<S>& g : bad_gates<S>()) row.bad(c_params, [g](A& a) { a.gate = g; });
  return row.run();
}

// A 3-state EKF on a random walk with a nonlinear range-like measurement of size 1 and a
// linear one of size 2 (the GNSS-like position).
template <class S>
struct Range {
  static constexpr int size = 1;
  Vector<S, 1> measure(const Vector<S, 3>& x) const noexcept { return Vector<S, 1>(x.template head<2>().norm()); }
  Eigen::Matrix<S, 1, 3> jacobian(const Vector<S, 3>& x) const noexcept {
    const S n = x.template head<2>().norm();
    Eigen::Matrix<S, 1, 3> h;
    h << x(0) / n, x(1) / n, S(0);
    return h;
  }
  Eigen::Matrix<S, 1, 1> noise() const noexcept { return Eigen::Matrix<S, 1, 1>::Constant(S(1)); }
};

template <class S>
RandomWalk<S, 3> walk() {
  RandomWalk<S, 3> w;
  w.density = Vector3<S>(S(0.1), S(0.1), S(0.01));
  return w;
}

template <class S>
LinearMeasurement<S, 2, 3> position2() {
  LinearMeasurement<S, 2, 3> m;
  m.h << S(1), S(0), S(0), S(0), S(1), S(0);
  m.r = Eigen::Matrix<S, 2, 2>::Identity() * S(4);
  return m;
}

template <class F>
void filter3_setup(F& f) {
  using S = typename F::StateVector::Scalar;
  (void)f.init(Vector3<S>(S(30), S(40), S(1)), Eigen::Matrix<S, 3, 3>::Identity() * S(2));
}

template <class F, class S>
RowResult set_params_row(const char* layer_entry, const char* header) {
  struct T {
    F f{};
  };
  struct A {
    typename F::Params p{};
  };
  return Row<T, A>("filter", layer_entry, header, [](T& t) { filter3_setup(t.f); }, A{},
                   [](T& t, const A& a) { return t.f.set_params(a.p); })
      .observe([](const T& t) { return filter_state(t.f); })
      .bad(c_params, [](A& a) { a.p.dt_max = S(0); })
      .bad(c_params, [](A& a) { a.p.dt_max = std::numeric_limits<S>::infinity(); })
      .bad(c_params, [](A& a) { a.p.dt_max = std::numeric_limits<S>::quiet_NaN(); })
      .bad(c_params, [](A& a) { a.p.bounds.variance_min(2) = S(-1); })
      .run();
}

template <class F, class S>
RowResult predict_row(const char* entry, const char* header) {
  struct T {
    F f{};
  };
  struct A {
    S dt = S(0.1);
  };
  return Row<T, A>("filter", entry, header, [](T& t) { filter3_setup(t.f); }, A{},
                   [](T& t, const A& a) { return t.f.predict(walk<S>(), a.dt); })
      .observe([](const T& t) { return filter_state(t.f); })
      .nonfinite({[](A& a, double v) { a.dt = S(v); }})
      .dt([](A& a, double v) { a.dt = S(v); }, accept, Expect::reject)
      .run();
}

template <class F, class S>
RowResult update_row(const char* entry, const char* header) {
  struct T {
    F f{};
  };
  struct A {
    Vector2<S> z = Vector2<S>(S(31), S(39));
    S range = S(51);
    bool use_range = false;
    Gate<S> gate = Gate<S>::chi_square(Confidence::p99);
  };
  Row<T, A> row("filter", entry, header, [](T& t) { filter3_setup(t.f); }, A{}, [](T& t, const A& a) {
    return a.use_range ? t.f.update(Range<S>{}, a.range, a.gate) : t.f.update(position2<S>(), a.z, a.gate);
  });
  row.observe([](const T& t) { return filter_state(t.f); })
      .nonfinite({[](A& a, double v) { a.z(1) = S(v); },
                  [](A& a, double v) {
                    a.use_range = true;
                    a.range = S(v);
                  }})
      .bad(c_jump, [](A& a) { a.z(0) += S(1000); })
      .bad(c_jump, [](A& a) {
        a.use_range = true;
        a.range += S(1000);
      });
  for (const Gate<S>& g : bad_gates<S>()) {
    row.bad(c_params, [g](A& a) { a.gate = g; });
    row.bad(c_params, [g](A& a) {
      a.gate = g;
      a.use_range = true;
    });
  }
  return row.run();
}

template <class S>
RowResult ukf_sigma_points_row() {
  using F = Ukf<S, 3>;
  struct T {
    F f{};
    typename F::SigmaPoints out = F::SigmaPoints::Zero();
  };
  struct A {};
  return Row<T, A>("filter", "Ukf::sigma_points", "filter/ukf.hpp", [](T& t) { filter3_setup(t.f); }, A{},
                   [](T& t, const A&) { return t.f.sigma_points(t.out); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.out);
        return o;
      })
      .bad_object(c_params, [](T& t) {
        // A covariance that is not positive definite (a filter initialized with a singular P).
        (void)t.f.init(Vector3<S>::Zero(), Eigen::Matrix<S, 3, 3>::Zero());
      })
      .note("bad params here: a filter whose covariance is singular (init with P = 0); no argument to vary")
      .run();
}

template <class S>
RowResult invert_row() {
  struct T {
    Eigen::Matrix<S, 3, 3> out = Eigen::Matrix<S, 3, 3>::Zero();
  };
  struct A {
    Eigen::Matrix<S, 3, 3> m = (Eigen::Matrix<S, 3, 3>() << S(4), S(1), S(0), S(1), S(3), S(1), S(0), S(1), S(2)).finished();
  };
  return Row<T, A>("filter", "invert (small_matrix)", "filter/small_matrix.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return invert<S, 3>(a.m, t.out); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.out);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.m(1, 2) = S(v); }})
      .bad(c_params, [](A& a) { a.m.row(2) = a.m.row(1); })  // singular
      .note("bad params here: a singular matrix (numerically_singular)")
      .run();
}

template <class S>
RowResult cholesky_row() {
  struct T {
    Eigen::Matrix<S, 3, 3> out = Eigen::Matrix<S, 3, 3>::Zero();
  };
  struct A {
    Eigen::Matrix<S, 3, 3> m = (Eigen::Matrix<S, 3, 3>() << S(4), S(1), S(0), S(1), S(3), S(1), S(0), S(1), S(2)).finished();
  };
  return Row<T, A>("filter", "cholesky (small_matrix)", "filter/small_matrix.hpp", [](T&) {}, A{},
                   [](T& t, const A& a) { return cholesky<S, 3>(a.m, t.out); })
      .observe([](const T& t) {
        Observed o;
        put(o, t.out);
        return o;
      })
      .nonfinite({[](A& a, double v) { a.m(2, 1) = S(v); }})
      .bad(c_params, [](A& a) { a.m(2, 2) = S(-1); })  // not positive definite
      .note("bad params here: a matrix that is not positive definite (numerically_singular)")
      .run();
}

template <class S>
RowResult ekf_set_params() {
  return set_params_row<Ekf<S, 3>, S>("Ekf::set_params", "filter/ekf.hpp");
}
template <class S>
RowResult ekf_predict() {
  return predict_row<Ekf<S, 3>, S>("Ekf::predict", "filter/ekf.hpp");
}
template <class S>
RowResult ekf_update() {
  return update_row<Ekf<S, 3>, S>("Ekf::update", "filter/ekf.hpp");
}
template <class S>
RowResult ukf_set_params() {
  return set_params_row<Ukf<S, 3>, S>("Ukf::set_params", "filter/ukf.hpp");
}
template <class S>
RowResult ukf_predict() {
  return predict_row<Ukf<S, 3>, S>("Ukf::predict", "filter/ukf.hpp");
}
template <class S>
RowResult ukf_update() {
  return update_row<Ukf<S, 3>, S>("Ukf::update", "filter/ukf.hpp");
}

}  // namespace

void add_filter_rows(Table& t) {
  RB_BOTH(t, kf_set_model_row);
  RB_BOTH(t, kf_set_params_row);
  RB_BOTH(t, kf_init_row);
  RB_BOTH(t, kf_predict_row);
  RB_BOTH(t, kf_update_row);
  RB_BOTH(t, ekf_set_params);
  RB_BOTH(t, ekf_predict);
  RB_BOTH(t, ekf_update);
  RB_BOTH(t, ukf_set_params);
  RB_BOTH(t, ukf_predict);
  RB_BOTH(t, ukf_update);
  RB_BOTH(t, ukf_sigma_points_row);
  RB_BOTH(t, invert_row);
  RB_BOTH(t, cholesky_row);
}

}  // namespace rb
