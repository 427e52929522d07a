// The autopilot's position filter: exact dead reckoning on a known model velocity, the
// velocity correction learnt from GNSS, jump gating and re-centring, bad input.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/autopilot/position_filter.hpp"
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
