// Small-matrix kernels: closed-form inverses (1x1 to 4x4) against the identity and a hand
// example, singular and non-finite rejection, the Cholesky factor, symmetrization, the
// chi-square table and the gates (NaN never passes).
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "leeway/filter/gating.hpp"
#include "leeway/filter/small_matrix.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

template <class S, int N>
Eigen::Matrix<S, N, N> random_spd(Pcg32& g) {
  Eigen::Matrix<S, N, N> a;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) a(i, j) = uniform(g, S(-1), S(1));
  return a * a.transpose() + S(0.5) * Eigen::Matrix<S, N, N>::Identity();
}

template <class S, int N>
Eigen::Matrix<S, N, N> random_general(Pcg32& g) {
  Eigen::Matrix<S, N, N> a;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) a(i, j) = uniform(g, S(-2), S(2));
  return a + S(3) * Eigen::Matrix<S, N, N>::Identity();  // diagonally dominant: well conditioned
}

template <class S, int N>
void check_inverse_identity(int trials) {
  Pcg32 g(11u + static_cast<unsigned>(N));
  const S tol = std::is_same_v<S, float> ? S(2e-5f) : S(1e-12);
  for (int t = 0; t < trials; ++t) {
    const Eigen::Matrix<S, N, N> a = (t % 2 == 0) ? random_spd<S, N>(g) : random_general<S, N>(g);
    Eigen::Matrix<S, N, N> inv = Eigen::Matrix<S, N, N>::Zero();
    REQUIRE_NO_ALLOCATION({ REQUIRE(invert<S, N>(a, inv) == Status::ok); });
    const S err = (a * inv - Eigen::Matrix<S, N, N>::Identity()).cwiseAbs().maxCoeff();
    REQUIRE(err < tol);
  }
}

}  // namespace

TEMPLATE_TEST_CASE("closed-form inverses give A inv(A) = I", "[filter][small_matrix]", float, double) {
  using S = TestType;
  check_inverse_identity<S, 1>(50);
  check_inverse_identity<S, 2>(200);
  check_inverse_identity<S, 3>(200);
  check_inverse_identity<S, 4>(200);
}

TEMPLATE_TEST_CASE("2x2 and 3x3 inverses: hand-derived known answers", "[filter][small_matrix]", float, double) {
  using S = TestType;
  // [[3,1],[1,2]]: det 5, inverse [[2,-1],[-1,3]]/5.
  Eigen::Matrix<S, 2, 2> a;
  a << S(3), S(1), S(1), S(2);
  Eigen::Matrix<S, 2, 2> inv = Eigen::Matrix<S, 2, 2>::Zero();
  REQUIRE(invert<S, 2>(a, inv) == Status::ok);
  CHECK(inv(0, 0) == Approx(0.4));
  CHECK(inv(0, 1) == Approx(-0.2));
  CHECK(inv(1, 0) == Approx(-0.2));
  CHECK(inv(1, 1) == Approx(0.6));
  // [[2,0,0],[0,4,0],[1,0,1]]: det 8; inverse [[1/2,0,0],[0,1/4,0],[-1/2,0,1]].
  Eigen::Matrix<S, 3, 3> b;
  b << S(2), S(0), S(0), S(0), S(4), S(0), S(1), S(0), S(1);
  Eigen::Matrix<S, 3, 3> binv = Eigen::Matrix<S, 3, 3>::Zero();
  REQUIRE(invert<S, 3>(b, binv) == Status::ok);
  CHECK(binv(0, 0) == Approx(0.5));
  CHECK(binv(1, 1) == Approx(0.25));
  CHECK(binv(2, 0) == Approx(-0.5));
  CHECK(binv(2, 2) == Approx(1.0));
  CHECK(binv(0, 2) == Approx(0.0).margin(1e-12));
}

TEMPLATE_TEST_CASE("singular and non-finite matrices are rejected, output untouched", "[filter][small_matrix]", float,
                   double) {
  using S = TestType;
  Eigen::Matrix<S, 3, 3> sing;
  sing << S(1), S(2), S(3), S(2), S(4), S(6), S(0), S(1), S(1);  // row 2 = 2 x row 1
  Eigen::Matrix<S, 3, 3> out = Eigen::Matrix<S, 3, 3>::Constant(S(7));
  CHECK(invert<S, 3>(sing, out) == Status::numerically_singular);
  CHECK((out.array() == S(7)).all());
  Eigen::Matrix<S, 4, 4> z4 = Eigen::Matrix<S, 4, 4>::Identity();
  z4(3, 3) = S(0);
  Eigen::Matrix<S, 4, 4> o4 = Eigen::Matrix<S, 4, 4>::Zero();
  CHECK(invert<S, 4>(z4, o4) == Status::numerically_singular);
  Eigen::Matrix<S, 2, 2> n2 = Eigen::Matrix<S, 2, 2>::Identity();
  n2(1, 0) = std::numeric_limits<S>::quiet_NaN();
  Eigen::Matrix<S, 2, 2> o2 = Eigen::Matrix<S, 2, 2>::Zero();
  CHECK(invert<S, 2>(n2, o2) == Status::rejected_non_finite);
  Eigen::Matrix<S, 1, 1> z1 = Eigen::Matrix<S, 1, 1>::Zero();
  Eigen::Matrix<S, 1, 1> o1 = Eigen::Matrix<S, 1, 1>::Zero();
  CHECK(invert<S, 1>(z1, o1) == Status::numerically_singular);
}

TEMPLATE_TEST_CASE("Cholesky: known factor, L L^T = A, failure through Status", "[filter][small_matrix]", float,
                   double) {
  using S = TestType;
  // A = [[4,2],[2,5]] = L L^T with L = [[2,0],[1,2]].
  Eigen::Matrix<S, 2, 2> a;
  a << S(4), S(2), S(2), S(5);
  Eigen::Matrix<S, 2, 2> l = Eigen::Matrix<S, 2, 2>::Zero();
  REQUIRE_NO_ALLOCATION({ REQUIRE(cholesky<S, 2>(a, l) == Status::ok); });
  CHECK(l(0, 0) == Approx(2.0));
  CHECK(l(1, 0) == Approx(1.0));
  CHECK(l(1, 1) == Approx(2.0));
  CHECK(l(0, 1) == S(0));
  Pcg32 g(5u);
  for (int t = 0; t < 100; ++t) {
    const Eigen::Matrix<S, 4, 4> p = random_spd<S, 4>(g);
    Eigen::Matrix<S, 4, 4> f = Eigen::Matrix<S, 4, 4>::Zero();
    REQUIRE(cholesky<S, 4>(p, f) == Status::ok);
    REQUIRE((f * f.transpose() - p).cwiseAbs().maxCoeff() < (std::is_same_v<S, float> ? S(1e-5f) : S(1e-13)));
  }
  // Indefinite (eigenvalues 3 and -1) and semi-definite matrices are not factored.
  Eigen::Matrix<S, 2, 2> ind;
  ind << S(1), S(2), S(2), S(1);
  Eigen::Matrix<S, 2, 2> keep = Eigen::Matrix<S, 2, 2>::Constant(S(9));
  CHECK(cholesky<S, 2>(ind, keep) == Status::numerically_singular);
  CHECK((keep.array() == S(9)).all());
  Eigen::Matrix<S, 2, 2> semi;
  semi << S(1), S(1), S(1), S(1);
  CHECK(cholesky<S, 2>(semi, keep) == Status::numerically_singular);
  semi(0, 0) = std::numeric_limits<S>::infinity();
  CHECK(cholesky<S, 2>(semi, keep) == Status::rejected_non_finite);
}

TEMPLATE_TEST_CASE("symmetrize makes a matrix exactly symmetric", "[filter][small_matrix]", float, double) {
  using S = TestType;
  Eigen::Matrix<S, 3, 3> a;
  a << S(1), S(2), S(3), S(4), S(5), S(6), S(7), S(8), S(9);
  symmetrize<S, 3>(a);
  CHECK(a == a.transpose());
  CHECK(a(0, 1) == S(3));
  CHECK(a(0, 2) == S(5));
  CHECK(a(1, 1) == S(5));
}

TEMPLATE_TEST_CASE("chi-square table and gates", "[filter][gating]", float, double) {
  using S = TestType;
  // 1 dof at 95%: 1.96^2 = 3.8415; 2 dof: -2 ln(0.05) = 5.9915 (closed form for 2 dof);
  // 4 dof at 99%: 13.277.
  CHECK(chi_square_quantile<S>(1, Confidence::p95) == Approx(1.959964 * 1.959964).epsilon(1e-4));
  CHECK(chi_square_quantile<S>(2, Confidence::p95) == Approx(-2.0 * std::log(0.05)).epsilon(1e-4));
  CHECK(chi_square_quantile<S>(2, Confidence::p999) == Approx(-2.0 * std::log(0.001)).epsilon(1e-4));
  CHECK(chi_square_quantile<S>(4, Confidence::p99) == Approx(13.277).epsilon(1e-4));
  CHECK(std::isnan(chi_square_quantile<S>(5, Confidence::p95)));
  CHECK(std::isnan(chi_square_quantile<S>(0, Confidence::p95)));
  // Increasing in the level and in the degrees of freedom.
  for (int d = 1; d <= 4; ++d) {
    for (int c = 1; c < static_cast<int>(Confidence::count_); ++c) {
      CHECK(chi_square_quantile<S>(d, static_cast<Confidence>(c)) >
            chi_square_quantile<S>(d, static_cast<Confidence>(c - 1)));
    }
    if (d > 1) CHECK(chi_square_quantile<S>(d, Confidence::p99) > chi_square_quantile<S>(d - 1, Confidence::p99));
  }
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const Gate<S> none = Gate<S>::none(), chi = Gate<S>::chi_square(Confidence::p99), sig = Gate<S>::sigma(S(3));
  CHECK(none.passes(S(1e30f), 1));
  CHECK_FALSE(none.passes(nan, 1));
  CHECK(sig.passes(S(8.99f), 1));
  CHECK_FALSE(sig.passes(S(9.01f), 1));
  CHECK_FALSE(sig.passes(nan, 1));
  CHECK(chi.passes(S(6.6f), 1));
  CHECK_FALSE(chi.passes(S(6.7f), 1));
  CHECK_FALSE(chi.passes(nan, 2));
  CHECK_FALSE(chi.passes(S(0), 5));  // outside the table: rejects everything
  CHECK(none.valid());
  CHECK(chi.valid());
  CHECK(sig.valid());
  CHECK_FALSE(Gate<S>::sigma(S(0)).valid());
  CHECK_FALSE(Gate<S>::sigma(nan).valid());
}
