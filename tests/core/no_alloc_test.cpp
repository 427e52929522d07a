// The no-allocation guard itself: it must see operator new and Eigen's malloc, and stay
// silent for fixed-size Eigen arithmetic.
#include <vector>

#include <catch2/catch.hpp>

#include "leeway/core/scalar.hpp"
#include "support/no_alloc.hpp"

using leeway::test::count_allocations;

TEST_CASE("the guard counts operator new and delete", "[no_alloc]") {
  const auto r = count_allocations([] {
    std::vector<int> v(16, 1);
    REQUIRE(v.size() == 16u);
  });
  CHECK(r.news == 1u);
  CHECK(r.deletes == 1u);
  CHECK_FALSE(r.eigen_malloc);
  CHECK(r.total() == 2u);
}

TEST_CASE("the guard sees an Eigen heap allocation", "[no_alloc]") {
  const auto r = count_allocations([] {
    Eigen::MatrixXd m(8, 8);
    m.setOnes();
  });
  CHECK(r.eigen_malloc);
  CHECK(r.total() >= 1u);
  // The check is disarmed again once the scope ends.
  Eigen::MatrixXd after(4, 4);
  after.setZero();
  CHECK(after.sum() == 0.0);
}

TEST_CASE("fixed-size Eigen arithmetic does not allocate", "[no_alloc]") {
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Identity();
  leeway::Vector<double, 6> x = leeway::Vector<double, 6>::Ones();
  REQUIRE_NO_ALLOCATION({
    a = a * a.transpose() + a;
    x = a * x;
  });
  CHECK(x(0) == 2.0);
}

TEST_CASE("nested guards restore the outer state", "[no_alloc]") {
  leeway::test::AllocationReport inner;
  const auto outer = count_allocations([&] {
    inner = count_allocations([] {
      std::vector<double> v(4, 2.0);
      REQUIRE(v.back() == 2.0);
    });
  });
  CHECK(inner.news == 1u);
  CHECK(outer.news == 1u);  // the inner allocation is seen by both scopes
  CHECK(Eigen::internal::is_malloc_allowed());
}
