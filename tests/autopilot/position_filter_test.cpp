// The autopilot's position filter: exact dead reckoning on a known model velocity, the
// velocity correction learnt from GNSS, jump gating and re-centring, bad input; the closed-form
// per-axis filter against a hand-derived cycle and against the generic 4-state Ekf it replaced
// (statuses, state, covariance) over seeded random runs and at the overflow edges.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/autopilot/position_filter.hpp"
#include "leeway/core/random.hpp"
#include "leeway/filter/ekf.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("dead reckoning follows model velocity + learnt correction", "[autopilot][position]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  PositionFilter<S> f;
  REQUIRE(f.set_params(typename PositionFilter<S>::Params{}) == Status::ok);
  REQUIRE(f.init(V(S(0), S(0))) == Status::ok);
  // Truth: ground velocity (15, 3); the model (air + wind) says (14, 2): a (1, 1) m/s error the
  // correction state must learn from GNSS velocity.
  const V truth_v(S(15), S(3)), model_v(S(14), S(2));
  V p = V::Zero();
  const S dt = S(0.1);
  REQUIRE_NO_ALLOCATION({
    for (int k = 1; k <= 600; ++k) {
      p += dt * truth_v;
      REQUIRE(f.set_model_velocity(model_v) == Status::ok);
      REQUIRE(f.predict(dt) == Status::ok);
      if (k % 2 == 0) REQUIRE(f.update_gnss(p, truth_v) == Status::ok);
    }
  });
  CHECK((f.correction() - V(S(1), S(1))).norm() < S(0.05));
  CHECK((f.position() - p).norm() < S(0.2));
  // 10 s without GNSS: the learnt correction keeps the dead-reckoned position within 1 m
  // (0.05 m/s of correction error over 10 s, plus the 0.2 m start).
  for (int k = 0; k < 100; ++k) {
    p += dt * truth_v;
    REQUIRE(f.predict(dt) == Status::ok);
  }
  CHECK((f.position() - p).norm() < S(1));
  CHECK((f.velocity() - truth_v).norm() < S(0.05));
}

TEMPLATE_TEST_CASE("a GNSS jump is gated, then accepted as a new reference", "[autopilot][position]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  typename PositionFilter<S>::Params prm;
  prm.jump_accept_fixes = 10;
  PositionFilter<S> f;
  REQUIRE(f.set_params(prm) == Status::ok);
  REQUIRE(f.init(V::Zero()) == Status::ok);
  const V v(S(16), S(0));
  V p = V::Zero();
  auto tick = [&](const V& offset) {
    p += S(0.2) * v;
    (void)f.set_model_velocity(v);
    (void)f.predict(S(0.2));
    return f.update_gnss(p + offset, v);
  };
  for (int k = 0; k < 50; ++k) REQUIRE(tick(V::Zero()) == Status::ok);
  // A 50 m jump: the first 9 fixes are gated and the estimate does not move toward them.
  const V jump(S(0), S(50));
  for (int k = 0; k < 9; ++k) {
    CHECK(tick(jump) == Status::rejected_gated);
    CHECK((f.position() - p).norm() < S(1));
  }
  CHECK(f.rejected_fixes() == 9);
  // The tenth consecutive one re-centres the filter on the receiver and says so once.
  CHECK(tick(jump) == Status::sensor_fault);
  CHECK((f.position() - (p + jump)).norm() < S(0.01));
  CHECK(tick(jump) == Status::ok);
}

TEMPLATE_TEST_CASE("position filter rejects bad input and leaves its state", "[autopilot][position]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  PositionFilter<S> f;
  CHECK(f.predict(S(0.1)) == Status::not_initialized);
  REQUIRE(f.init(V(S(1), S(2))) == Status::ok);
  const S nan = std::numeric_limits<S>::quiet_NaN();
  CHECK(f.update_gnss(V(nan, S(0)), V::Zero()) == Status::rejected_non_finite);
  CHECK(f.set_model_velocity(V(S(0), nan)) == Status::rejected_non_finite);
  CHECK(f.predict(S(0)) == Status::rejected_bad_dt);
  CHECK(f.predict(S(-1)) == Status::rejected_bad_dt);
  CHECK(f.predict(S(5)) == Status::rejected_bad_dt);
  CHECK(f.position() == V(S(1), S(2)));
  typename PositionFilter<S>::Params bad;
  bad.gnss_position_sigma = S(-1);
  CHECK(f.set_params(bad) == Status::invalid_params);
}

// ---- The reference: the filter as it was, a generic Ekf<S, 4> on the full 4x4 covariance ----

namespace {

/// The previous PositionFilter, kept verbatim as the reference of the closed-form one: the same
/// public calls on an Ekf<S, 4> with the process and measurement models it used.
template <class S>
class ReferenceFilter {
 public:
  using State = Vector<S, 4>;
  using Params = typename PositionFilter<S>::Params;

  Status set_params(const Params& p) {
    if (!p.valid()) return Status::invalid_params;
    params_ = p;
    typename Ekf<S, 4>::Params ep;
    ep.dt_max = p.max_dt;
    return ekf_.set_params(ep);
  }
  bool initialized() const { return initialized_; }
  Vector2<S> position() const { return ekf_.state().template head<2>(); }
  Vector2<S> correction() const { return ekf_.state().template tail<2>(); }
  Vector2<S> velocity() const { return model_velocity_ + ekf_.state().template tail<2>(); }
  int rejected_fixes() const { return rejected_; }
  const Eigen::Matrix<S, 4, 4>& covariance() const { return ekf_.covariance(); }

  Status init(const Vector2<S>& position) {
    if (!all_finite(position)) return Status::rejected_non_finite;
    State x;
    x << position, Vector2<S>::Zero();
    Eigen::Matrix<S, 4, 4> p0 = Eigen::Matrix<S, 4, 4>::Zero();
    p0.diagonal() << square(params_.gnss_position_sigma), square(params_.gnss_position_sigma),
        square(params_.gnss_velocity_sigma), square(params_.gnss_velocity_sigma);
    const Status s = ekf_.init(x, p0);
    if (s == Status::ok) {
      initialized_ = true;
      rejected_ = 0;
    }
    return s;
  }
  Status set_model_velocity(const Vector2<S>& v) {
    if (!all_finite(v)) return Status::rejected_non_finite;
    model_velocity_ = v;
    return Status::ok;
  }
  Status predict(S dt) {
    if (!initialized_) return Status::not_initialized;
    if (!all_finite(dt)) return Status::rejected_non_finite;
    const Process proc{model_velocity_, params_.position_noise, params_.correction_noise};
    return ekf_.predict(proc, dt);
  }
  Status update_gnss(const Vector2<S>& position, const Vector2<S>& velocity) {
    if (!all_finite(position, velocity)) return Status::rejected_non_finite;
    if (!initialized_) return init(position);
    const PositionMeasurement pm{square(params_.gnss_position_sigma)};
    const Status s = ekf_.update(pm, position, Gate<S>::chi_square(params_.position_gate));
    if (s == Status::rejected_gated) {
      if (++rejected_ >= params_.jump_accept_fixes) {
        (void)init(position);
        return Status::sensor_fault;
      }
      return s;
    }
    if (s != Status::ok) return s;
    rejected_ = 0;
    const CorrectionMeasurement cm{square(params_.gnss_velocity_sigma)};
    return ekf_.update(cm, Vector2<S>(velocity - model_velocity_));
  }

 private:
  struct Process {
    Vector2<S> v_model;
    S q_position;
    S q_correction;
    State propagate(const State& x, S dt) const {
      State y = x;
      y.template head<2>() += dt * (v_model + x.template tail<2>());
      return y;
    }
    Eigen::Matrix<S, 4, 4> jacobian(const State&, S dt) const {
      Eigen::Matrix<S, 4, 4> f = Eigen::Matrix<S, 4, 4>::Identity();
      f(0, 2) = f(1, 3) = dt;
      return f;
    }
    Eigen::Matrix<S, 4, 4> noise(const State&, S dt) const {
      Eigen::Matrix<S, 4, 4> qm = Eigen::Matrix<S, 4, 4>::Zero();
      const S d3 = dt * dt * dt / S(3), d2 = dt * dt / S(2);
      qm(0, 0) = qm(1, 1) = q_position * dt + q_correction * d3;
      qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = q_correction * d2;
      qm(2, 2) = qm(3, 3) = q_correction * dt;
      return qm;
    }
  };
  struct PositionMeasurement {
    static constexpr int size = 2;
    S var;
    Vector2<S> measure(const State& x) const { return x.template head<2>(); }
    Eigen::Matrix<S, 2, 4> jacobian(const State&) const {
      Eigen::Matrix<S, 2, 4> h = Eigen::Matrix<S, 2, 4>::Zero();
      h(0, 0) = h(1, 1) = S(1);
      return h;
    }
    Eigen::Matrix<S, 2, 2> noise() const { return var * Eigen::Matrix<S, 2, 2>::Identity(); }
  };
  struct CorrectionMeasurement {
    static constexpr int size = 2;
    S var;
    Vector2<S> measure(const State& x) const { return x.template tail<2>(); }
    Eigen::Matrix<S, 2, 4> jacobian(const State&) const {
      Eigen::Matrix<S, 2, 4> h = Eigen::Matrix<S, 2, 4>::Zero();
      h(0, 2) = h(1, 3) = S(1);
      return h;
    }
    Eigen::Matrix<S, 2, 2> noise() const { return var * Eigen::Matrix<S, 2, 2>::Identity(); }
  };

  Params params_{};
  Ekf<S, 4> ekf_{};
  Vector2<S> model_velocity_{Vector2<S>::Zero()};
  bool initialized_{false};
  int rejected_{0};
};

/// The closed-form filter's whole estimate, to compare bit for bit across a rejected call.
template <class S>
struct Snapshot {
  S v[9];
  explicit Snapshot(const PositionFilter<S>& f) {
    const Vector2<S> p = f.position(), c = f.correction();
    const Eigen::Matrix<S, 2, 2> cov = f.axis_covariance();
    const S w[9] = {p(0), p(1), c(0), c(1), cov(0, 0), cov(0, 1), cov(1, 0), cov(1, 1), S(f.initialized() ? 1 : 0)};
    std::memcpy(v, w, sizeof(v));
  }
  bool operator==(const Snapshot& o) const { return std::memcmp(v, o.v, sizeof(v)) == 0; }
};

/// What a comparison run found: call and status counts, mismatches, the largest differences.
template <class S>
struct Comparison {
  int calls{0};
  int status_mismatches{0};        // a call answered differently by the two filters
  int other_mismatches{0};         // initialized() or rejected_fixes() differ
  int rejections_that_moved{0};    // a rejected call changed the closed-form filter's estimate
  int coupled_reference{0};        // a north-east covariance entry of the reference not exactly 0
  int unequal_reference_axes{0};   // the reference's north and east blocks not bit-equal
  int not_psd{0};                  // the closed-form covariance left positive semi-definite
  int count[static_cast<int>(Status::count_)] = {};
  S position_error{0}, correction_error{0}, covariance_error{0};
};

template <class S>
S max_of(S a, S b) {
  return a > b ? a : b;
}

/// Compares the two filters after a call and folds the differences into `c`.
template <class S>
void compare(const PositionFilter<S>& f, const ReferenceFilter<S>& g, Status sf, Status sg, Comparison<S>& c) {
  ++c.calls;
  ++c.count[static_cast<int>(sf)];
  if (sf != sg) ++c.status_mismatches;
  if (f.initialized() != g.initialized() || f.rejected_fixes() != g.rejected_fixes()) ++c.other_mismatches;
  const Eigen::Matrix<S, 4, 4>& p = g.covariance();
  // Every entry between a north state (0, 2) and an east state (1, 3) is exactly 0.
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if ((i % 2) != (j % 2) && p(i, j) != S(0)) ++c.coupled_reference;
    }
  }
  if (!(p(0, 0) == p(1, 1) && p(2, 2) == p(3, 3) && p(0, 2) == p(1, 3) && p(2, 0) == p(3, 1) && p(0, 2) == p(2, 0))) {
    ++c.unequal_reference_axes;
  }
  const Eigen::Matrix<S, 2, 2> q = f.axis_covariance();
  if (!(q(0, 0) > S(0) && q(1, 1) > S(0) && q(0, 1) == q(1, 0) &&
        q(0, 1) * q(0, 1) <= q(0, 0) * q(1, 1) * (S(1) + S(64) * std::numeric_limits<S>::epsilon()))) {
    ++c.not_psd;
  }
  if (!g.initialized()) return;
  // Differences relative to the magnitudes the rounding acts on: the position itself (1 m
  // floor), the correction (1 m/s floor: its rounding comes from residuals of that size), the
  // variances themselves and the cross-covariance against sqrt(P_pp P_cc).
  c.position_error = max_of(c.position_error, (f.position() - g.position()).template lpNorm<Eigen::Infinity>() /
                                                  (S(1) + g.position().template lpNorm<Eigen::Infinity>()));
  c.correction_error =
      max_of(c.correction_error, (f.correction() - g.correction()).template lpNorm<Eigen::Infinity>() /
                                     (S(1) + g.correction().template lpNorm<Eigen::Infinity>()));
  const S sab = std::sqrt(p(0, 0) * p(2, 2));
  c.covariance_error = max_of(c.covariance_error, std::abs(q(0, 0) - p(0, 0)) / p(0, 0));
  c.covariance_error = max_of(c.covariance_error, std::abs(q(1, 1) - p(2, 2)) / p(2, 2));
  c.covariance_error = max_of(c.covariance_error, std::abs(q(0, 1) - p(0, 2)) / sab);
}

/// One seeded flight of 6000 cycles driving both filters with the same calls: random dt (a
/// few bad or at the limit), a model velocity off by a slowly wandering bias, GNSS fixes on
/// about half the cycles with noise, outages of 15-60 s, outliers of 25-40 m, one 60 m jump
/// that lasts 15 s (gated, then accepted, then gated and accepted again on its way back), a few
/// non-finite readings, and a change of parameters half-way.
template <class S>
void random_run(std::uint64_t seed, const typename PositionFilter<S>::Params& prm, Comparison<S>& c) {
  using V = Vector2<S>;
  Pcg32 rng(seed);
  PositionFilter<S> f;
  ReferenceFilter<S> g;
  REQUIRE(f.set_params(prm) == Status::ok);
  REQUIRE(g.set_params(prm) == Status::ok);
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  V p(S(100), S(-50)), bias(S(0.6), S(-0.4));
  S heading = uniform<S>(rng, S(-3), S(3)), t = S(0), outage_end = S(-1);
  const S jump_start = S(300), jump_end = S(315);
  const V wind(S(3), S(-2));
  auto both = [&](Status sf, Status sg, const Snapshot<S>& before) {
    compare(f, g, sf, sg, c);
    if (sf != Status::ok && sf != Status::sensor_fault && !(Snapshot<S>(f) == before)) ++c.rejections_that_moved;
  };
  for (int k = 0; k < 6000; ++k) {
    // Time step: 1.5 % bad (0, negative, above max_dt, NaN, +inf), 1 % exactly max_dt.
    const S u = uniform01<S>(rng);
    S dt = uniform<S>(rng, S(0.02), S(0.25));
    if (u < S(0.015)) {
      const S bad[5] = {S(0), S(-0.1), S(1.5) * prm.max_dt, nan, inf};
      dt = bad[static_cast<int>(uniform01<S>(rng) * S(4.999))];
    } else if (u < S(0.025)) {
      dt = prm.max_dt;
    }
    const bool dt_good = dt > S(0) && dt <= prm.max_dt;
    const S dt_truth = dt_good ? dt : S(0.1);
    heading += S(0.2) * std::sqrt(dt_truth) * normal<S>(rng);
    const V v_truth = S(18) * V(std::cos(heading), std::sin(heading)) + wind;
    bias += S(0.02) * std::sqrt(dt_truth) * V(normal<S>(rng), normal<S>(rng));
    p += dt_truth * v_truth;
    t += dt_truth;
    V model = v_truth - bias + S(0.1) * V(normal<S>(rng), normal<S>(rng));
    if (uniform01<S>(rng) < S(0.01)) model(k % 2) = (k % 4 < 2) ? nan : inf;
    {
      const Snapshot<S> before(f);
      const Status sf = f.set_model_velocity(model), sg = g.set_model_velocity(model);
      both(sf, sg, before);
    }
    {
      const Snapshot<S> before(f);
      Status sf{}, sg{};
      REQUIRE_NO_ALLOCATION({ sf = f.predict(dt); });
      sg = g.predict(dt);
      both(sf, sg, before);
    }
    if (k == 3000) {  // half-way: noisier GNSS, a tighter gate (both valid), then an invalid set
      typename PositionFilter<S>::Params q = prm;
      q.gnss_position_sigma = S(2);
      q.gnss_velocity_sigma = S(0.4);
      q.position_gate = Confidence::p99;
      REQUIRE(f.set_params(q) == g.set_params(q));
      q.correction_noise = S(-1);
      REQUIRE(f.set_params(q) == Status::invalid_params);
      REQUIRE(g.set_params(q) == Status::invalid_params);
    }
    if (k > 5 && outage_end < t && uniform01<S>(rng) < S(0.002)) outage_end = t + uniform<S>(rng, S(15), S(60));
    if (k < 5 || t < outage_end || uniform01<S>(rng) < S(0.5)) continue;
    V fix = p + S(1.2) * V(normal<S>(rng), normal<S>(rng));
    V vel = v_truth + S(0.25) * V(normal<S>(rng), normal<S>(rng));
    if (t > jump_start && t < jump_end) fix += V(S(0), S(60));
    const S w = uniform01<S>(rng);
    if (w < S(0.02)) {
      const S a = uniform<S>(rng, S(-3.1), S(3.1)), d = uniform<S>(rng, S(25), S(40));
      fix += d * V(std::cos(a), std::sin(a));
    } else if (w < S(0.025)) {
      (k % 2 == 0 ? fix : vel)(k % 3 == 0 ? 0 : 1) = (k % 5 < 3) ? nan : -inf;
    }
    const Snapshot<S> before(f);
    Status sf{}, sg{};
    REQUIRE_NO_ALLOCATION({ sf = f.update_gnss(fix, vel); });
    sg = g.update_gnss(fix, vel);
    both(sf, sg, before);
  }
}

}  // namespace

TEMPLATE_TEST_CASE("position filter: one cycle against the hand-derived Kalman formulas", "[autopilot][position]",
                   float, double) {
  using S = TestType;
  using V = Vector2<S>;
  using L = long double;
  typename PositionFilter<S>::Params prm;  // q_p 0.5, q_c 0.05, sigma_p 1.5, sigma_v 0.3
  PositionFilter<S> f;
  REQUIRE(f.set_params(prm) == Status::ok);
  REQUIRE(f.init(V(S(0), S(0))) == Status::ok);
  REQUIRE(f.set_model_velocity(V(S(10), S(-4))) == Status::ok);
  const V fix(S(6), S(-2.5)), vel(S(10.4), S(-4.2));
  REQUIRE_NO_ALLOCATION({
    REQUIRE(f.predict(S(0.5)) == Status::ok);
    REQUIRE(f.update_gnss(fix, vel) == Status::ok);
  });
  // By hand, per axis, in the (position, correction) basis. Predict over dt = 0.5 from
  // P0 = diag(2.25, 0.09): F P0 F^T + Q with F = [[1, dt], [0, 1]],
  // a = 2.25 + dt^2 0.09 + 0.5 dt + 0.05 dt^3 / 3, b = dt 0.09 + 0.05 dt^2 / 2, c = 0.09 + 0.05 dt.
  const L dt = 0.5L, r = 2.25L, rv = 0.09L;
  const L a1 = 2.25L + dt * dt * 0.09L + 0.5L * dt + 0.05L * dt * dt * dt / 3, b1 = dt * 0.09L + 0.05L * dt * dt / 2,
          c1 = 0.09L + 0.05L * dt;
  // Position fix: S = a + r, K = (a, b) / S, P+ = (I - K H) P (the standard form, equal to the
  // Joseph form for the optimal gain): a r / S, b r / S, c - b^2 / S.
  const L s1 = a1 + r;
  const L pn = 5 + a1 / s1 * (6 - 5), pe = -2 + a1 / s1 * (-2.5L + 2);
  const L cn1 = b1 / s1 * (6 - 5), ce1 = b1 / s1 * (-2.5L + 2);
  const L a2 = a1 * r / s1, b2 = b1 * r / s1, c2 = c1 - b1 * b1 / s1;
  // Velocity: residual (v - model) - c, S_v = c + r_v, K = (b, c) / S_v.
  const L s2 = c2 + rv, yn = (10.4L - 10) - cn1, ye = (-4.2L + 4) - ce1;
  const L pn2 = pn + b2 / s2 * yn, pe2 = pe + b2 / s2 * ye, cn2 = cn1 + c2 / s2 * yn, ce2 = ce1 + c2 / s2 * ye;
  const L a3 = a2 - b2 * b2 / s2, b3 = b2 * rv / s2, c3 = c2 * rv / s2;
  // A handful of roundings of values of order 1-10: 1e-5 covers float (eps 1.2e-7), 1e-12 double.
  const S tol = std::is_same<S, float>::value ? S(1e-5f) : S(1e-12);
  CHECK(std::abs(f.position()(0) - S(pn2)) <= tol * S(6));
  CHECK(std::abs(f.position()(1) - S(pe2)) <= tol * S(6));
  CHECK(std::abs(f.correction()(0) - S(cn2)) <= tol);
  CHECK(std::abs(f.correction()(1) - S(ce2)) <= tol);
  const Eigen::Matrix<S, 2, 2> p = f.axis_covariance();
  CHECK(std::abs(p(0, 0) - S(a3)) <= tol * S(a3));
  CHECK(std::abs(p(0, 1) - S(b3)) <= tol * S(a3));
  CHECK(p(1, 0) == p(0, 1));
  CHECK(std::abs(p(1, 1) - S(c3)) <= tol * S(c3));
}

TEMPLATE_TEST_CASE("position filter: closed form equals the generic 4-state Ekf over seeded random runs",
                   "[autopilot][position]", float, double) {
  using S = TestType;
  // Frozen seeds, two parameter sets (the defaults; a tighter gate, a shorter jump acceptance
  // and max_dt 0.5 s). 12 runs x 6000 cycles, about 130 000 compared calls.
  const std::uint64_t seeds[6] = {1, 7, 42, 1234, 99991, 20261213};
  typename PositionFilter<S>::Params other;
  other.position_gate = Confidence::p99;
  other.jump_accept_fixes = 10;
  other.max_dt = S(0.5);
  other.position_noise = S(1);
  Comparison<S> c;
  for (const std::uint64_t seed : seeds) {
    random_run<S>(seed, typename PositionFilter<S>::Params{}, c);
    random_run<S>(seed + 1000, other, c);
  }
  // The two forms round differently (the gain 1 / S against the 2x2 adjugate S / S^2, the
  // Joseph form expanded per axis against M - (M H^T - K R) K^T with symmetrization): a few
  // ulps per update, which the filter contracts (the state error by 1 - gain per update, the
  // covariance error by the Riccati recursion) rather than accumulates. Measured over these
  // runs: float 1.3e-7 (position), 3.4e-6 (correction: 28 epsilons), 7.4e-7 (covariance);
  // double 2.2e-16, 1.4e-15, 1.4e-15. Bound: 400 epsilons of the type (float 4.8e-5, double
  // 8.9e-14), more than ten times the largest measured figure, far below any filter effect.
  const S tol = S(400) * std::numeric_limits<S>::epsilon();
  CAPTURE(c.calls, c.position_error, c.correction_error, c.covariance_error);
  CHECK(c.status_mismatches == 0);
  CHECK(c.other_mismatches == 0);
  CHECK(c.rejections_that_moved == 0);
  CHECK(c.coupled_reference == 0);
  CHECK(c.unequal_reference_axes == 0);
  CHECK(c.not_psd == 0);
  CHECK(c.position_error <= tol);
  CHECK(c.correction_error <= tol);
  CHECK(c.covariance_error <= tol);
  // The runs reached every path: accepted, gated, re-centred, bad dt, non-finite, uninitialized.
  for (const Status s : {Status::ok, Status::rejected_gated, Status::sensor_fault, Status::rejected_bad_dt,
                         Status::rejected_non_finite, Status::not_initialized}) {
    CAPTURE(to_string(s));
    CHECK(c.count[static_cast<int>(s)] > 0);
  }
}

TEMPLATE_TEST_CASE("position filter: the same statuses as the generic Ekf at the overflow edges",
                   "[autopilot][position]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  const S big = std::numeric_limits<S>::max() * S(0.9f);
  const S huge_sigma = std::sqrt(std::numeric_limits<S>::max()) * S(2);  // its square overflows
  using P = typename PositionFilter<S>::Params;
  PositionFilter<S> f;
  ReferenceFilter<S> g;
  auto same = [&](Status sf, Status sg) {
    CHECK(sf == sg);
    CHECK(f.initialized() == g.initialized());
    CHECK(f.rejected_fixes() == g.rejected_fixes());
    if (g.initialized()) {  // the rounding of the two forms differs (see the random runs)
      const S tol = std::is_same<S, float>::value ? S(1e-5f) : S(1e-13);
      CHECK((f.position() - g.position()).norm() <= tol * g.position().norm());
      CHECK((f.correction() - g.correction()).norm() <= tol * g.correction().norm());
    }
    return sf;
  };
  SECTION("a position variance that overflows: init refused") {
    P p;
    p.gnss_position_sigma = huge_sigma;
    REQUIRE(f.set_params(p) == Status::ok);
    REQUIRE(g.set_params(p) == Status::ok);
    CHECK(same(f.init(V::Zero()), g.init(V::Zero())) == Status::rejected_non_finite);
    CHECK(same(f.update_gnss(V::Zero(), V::Zero()), g.update_gnss(V::Zero(), V::Zero())) ==
          Status::rejected_non_finite);
  }
  SECTION("a measurement variance that overflows after init") {
    REQUIRE(same(f.init(V(S(1), S(2))), g.init(V(S(1), S(2)))) == Status::ok);
    P p;
    p.gnss_position_sigma = huge_sigma;
    REQUIRE(f.set_params(p) == Status::ok);
    REQUIRE(g.set_params(p) == Status::ok);
    const Snapshot<S> before(f);
    CHECK(same(f.update_gnss(V(S(1), S(2)), V::Zero()), g.update_gnss(V(S(1), S(2)), V::Zero())) ==
          Status::rejected_non_finite);
    CHECK(Snapshot<S>(f) == before);
    p = P{};
    p.gnss_velocity_sigma = huge_sigma;  // the position passes, the velocity update is refused
    REQUIRE(f.set_params(p) == Status::ok);
    REQUIRE(g.set_params(p) == Status::ok);
    CHECK(same(f.update_gnss(V(S(1), S(2)), V::Zero()), g.update_gnss(V(S(1), S(2)), V::Zero())) ==
          Status::rejected_non_finite);
  }
  SECTION("a process noise or a dead-reckoned position that overflows") {
    REQUIRE(same(f.init(V(big, S(0))), g.init(V(big, S(0)))) == Status::ok);
    P p;
    p.position_noise = big;
    REQUIRE(f.set_params(p) == Status::ok);
    REQUIRE(g.set_params(p) == Status::ok);
    REQUIRE(same(f.predict(S(1)), g.predict(S(1))) == Status::ok);  // P_pp = 2.25 + big
    const Snapshot<S> before(f);
    CHECK(same(f.predict(S(1)), g.predict(S(1))) == Status::rejected_non_finite);  // P_pp + big
    CHECK(Snapshot<S>(f) == before);
    REQUIRE(same(f.init(V(big, S(0))), g.init(V(big, S(0)))) == Status::ok);
    REQUIRE(f.set_params(P{}) == Status::ok);
    REQUIRE(g.set_params(P{}) == Status::ok);
    REQUIRE(same(f.set_model_velocity(V(big, S(0))), g.set_model_velocity(V(big, S(0)))) == Status::ok);
    const Snapshot<S> moved(f);
    CHECK(same(f.predict(S(1)), g.predict(S(1))) == Status::rejected_non_finite);  // big + big
    CHECK(Snapshot<S>(f) == moved);
  }
  SECTION("the one deliberate difference: an innovation variance whose square overflows") {
    P p;
    p.gnss_position_sigma = std::sqrt(std::sqrt(std::numeric_limits<S>::max())) * S(2);  // S^2 = 16 max
    REQUIRE(f.set_params(p) == Status::ok);
    REQUIRE(g.set_params(p) == Status::ok);
    REQUIRE(same(f.init(V(S(1), S(2))), g.init(V(S(1), S(2)))) == Status::ok);
    // The Ekf's adjugate inverse of S I overflows det = S^2 and refuses every fix from now on;
    // the closed form fuses it (gain a / (a + r) = 1/2) and stays finite.
    CHECK(g.update_gnss(V(S(3), S(2)), V::Zero()) == Status::numerically_singular);
    CHECK(f.update_gnss(V(S(3), S(2)), V::Zero()) == Status::ok);
    CHECK(std::abs(f.position()(0) - S(2)) <= S(1e-5f));
    CHECK(std::isfinite(f.axis_covariance()(0, 0)));
  }
  SECTION("a residual that overflows is gated; a velocity - model velocity that overflows is non-finite") {
    REQUIRE(same(f.init(V(big, S(0))), g.init(V(big, S(0)))) == Status::ok);
    const Snapshot<S> before(f);
    CHECK(same(f.update_gnss(V(-big, S(0)), V::Zero()), g.update_gnss(V(-big, S(0)), V::Zero())) ==
          Status::rejected_gated);
    CHECK(Snapshot<S>(f) == before);
    CHECK(f.rejected_fixes() == 1);
    // The position fix passes (zero residual); GNSS velocity - model velocity = big + big.
    REQUIRE(same(f.set_model_velocity(V(-big, S(0))), g.set_model_velocity(V(-big, S(0)))) == Status::ok);
    CHECK(same(f.update_gnss(V(big, S(0)), V(big, S(0))), g.update_gnss(V(big, S(0)), V(big, S(0)))) ==
          Status::rejected_non_finite);
    CHECK(f.rejected_fixes() == 0);  // the position passed
    // A finite velocity - model velocity whose residual against the correction overflows: the
    // correction is first driven to about -big / 2 by ungated velocity updates.
    REQUIRE(same(f.init(V(S(0), S(0))), g.init(V(S(0), S(0)))) == Status::ok);
    REQUIRE(same(f.set_model_velocity(V::Zero()), g.set_model_velocity(V::Zero())) == Status::ok);
    Status sf = Status::ok;
    for (int i = 0; i < 200 && sf == Status::ok && !(f.correction()(0) < -big / S(2)); ++i) {
      sf = same(f.update_gnss(V::Zero(), V(-big, S(0))), g.update_gnss(V::Zero(), V(-big, S(0))));
    }
    REQUIRE(sf == Status::ok);
    REQUIRE(f.correction()(0) < -big / S(2));
    // The position fix passes and is fused (same() compares the result), then the velocity
    // residual big - (-big / 2 or less) overflows and is gated.
    CHECK(same(f.update_gnss(V::Zero(), V(big, S(0))), g.update_gnss(V::Zero(), V(big, S(0)))) ==
          Status::rejected_gated);
    CHECK(f.rejected_fixes() == 0);
  }
}
