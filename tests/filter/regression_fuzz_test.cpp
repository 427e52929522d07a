// Regression tests from the fuzz harnesses (tests/fuzz): each case is an input class a harness
// found, reduced by hand to one call, with the fix's expected result.
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/filter/ekf.hpp"
#include "leeway/filter/kalman_filter.hpp"
#include "leeway/filter/ukf.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("fuzz_kalman_filter / fuzz_ekf / fuzz_ukf: init with a covariance that overflows is rejected",
                   "[filter][fuzz]", float, double) {
  using S = TestType;
  // Found by all three filter harnesses: a finite P0 with entries at the largest value passed
  // init's checks (sqrt(P_ii P_jj) overflows to inf, so |P_ij| <= inf), and (P + P^T) / 2 then
  // overflowed: Status::ok with an infinite covariance.
  const S big = std::numeric_limits<S>::max();
  const Vector<S, 3> x0 = Vector<S, 3>::Zero();
  const Eigen::Matrix<S, 3, 3> p0 = Eigen::Matrix<S, 3, 3>::Constant(big);
  Ekf<S, 3> ekf;
  Ukf<S, 3> ukf;
  KalmanFilter<S, 3, 1> kf;
  REQUIRE_NO_ALLOCATION({
    CHECK(ekf.init(x0, p0) == Status::rejected_out_of_range);
    CHECK(ukf.init(x0, p0) == Status::rejected_out_of_range);
    CHECK(kf.init(x0, p0) == Status::rejected_out_of_range);
  });
  CHECK_FALSE(ekf.initialized());
  CHECK_FALSE(ukf.initialized());
  CHECK_FALSE(kf.initialized());
  CHECK(ekf.covariance() == Eigen::Matrix<S, 3, 3>::Identity());  // unchanged default
  // Half the largest value is still representable after (P + P^T) / 2: accepted as given.
  const Eigen::Matrix<S, 3, 3> half = Eigen::Matrix<S, 3, 3>::Constant(big / S(2));
  REQUIRE(ekf.init(x0, half) == Status::ok);
  CHECK(ekf.covariance() == half);
}
