// leeway::Spsa over frozen seeds: the gradient estimate is unbiased, the iterates converge, box
// constraints hold at every evaluated point, the one-measurement forms converge under a bias.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "leeway/optim.hpp"

using namespace leeway;

namespace {

// Mean and standard error of the two-measurement gradient estimate at theta over `draws`
// instances with distinct seeds, on f(x) = x'Ax + b'x, against the true gradient (A + A')x + b.
template <class S, int N>
void check_unbiased(std::uint64_t seed0, int draws) {
  Eigen::Matrix<double, N, N> a;
  Eigen::Matrix<double, N, 1> b, theta;
  Pcg32 g(seed0);
  for (int i = 0; i < N; ++i) {
    b(i) = uniform<double>(g, -1.0, 1.0);
    theta(i) = uniform<double>(g, -1.0, 1.0);
    for (int j = 0; j < N; ++j) a(i, j) = uniform<double>(g, -1.0, 1.0);
  }
  const Eigen::Matrix<S, N, N> as = a.template cast<S>();
  const Vector<S, N> bs = b.template cast<S>(), ts = theta.template cast<S>();
  const Eigen::Matrix<double, N, 1> truth = (a + a.transpose()) * theta + b;
  const auto f = [&](const Vector<S, N>& x) { return S(x.dot(as * x) + bs.dot(x)); };
  Eigen::Matrix<double, N, 1> sum = Eigen::Matrix<double, N, 1>::Zero(), sum2 = sum;
  typename Spsa<S, N>::Params p;
  p.gains.c = S(0.2);
  for (int d = 0; d < draws; ++d) {
    p.seed = seed0 * 100000u + static_cast<std::uint64_t>(d);
    Spsa<S, N> opt(p);
    REQUIRE(opt.reset(ts) == Status::ok);
    REQUIRE(opt.tell(f(opt.ask())) == Status::ok);
    REQUIRE(opt.tell(f(opt.ask())) == Status::ok);
    const Eigen::Matrix<double, N, 1> gd = opt.gradient().template cast<double>();
    sum += gd;
    sum2 += gd.cwiseProduct(gd);
  }
  const Eigen::Matrix<double, N, 1> mean = sum / draws;
  for (int i = 0; i < N; ++i) {
    const double var = sum2(i) / draws - mean(i) * mean(i);
    const double se = std::sqrt(var / draws);
    INFO("N " << N << " coordinate " << i << " mean " << mean(i) << " truth " << truth(i) << " se " << se);
    CHECK(std::abs(mean(i) - truth(i)) <= 4 * se + 1e-9);
  }
}

}  // namespace

TEMPLATE_TEST_CASE("the gradient estimate is unbiased on a quadratic (20000 draws, 4 se)", "[spsa][stat]", float,
                   double) {
  // On a quadratic, SPSA's estimate has no bias (the third derivative vanishes and E[Delta_j /
  // Delta_i] = 0 for i != j), so the sample mean is within 4 standard errors of the truth
  // with probability 1 - 6e-5 per coordinate; 12 coordinates: a false failure at most 1e-3.
  check_unbiased<TestType, 2>(3u, 20000);
  check_unbiased<TestType, 10>(4u, 20000);
}

TEMPLATE_TEST_CASE("convergence over 50 frozen seeds", "[spsa][stat]", float, double) {
  using S = TestType;
  // Default gains (a = 0.16, c = 0.3, A = 10% of the iterations, alpha 0.602, gamma 0.101).
  // Measured on these seeds: sphere |x| median 4.2e-4, max 9.4e-4; 10-D noisy quadratic
  // |x|/|x0| median 1.1e-2, max 1.9e-2. Thresholds: sphere |x| < 2e-3 (a 700-fold reduction
  // of |x0| = 1.41), noisy |x|/|x0| < 3e-2 (the noise floor, a_k sigma / c_k, is near 1e-2);
  // each in at least 48 of 50 seeds (a run at p = 0.99 passes with probability 0.986).
  int sphere_ok = 0, noisy_ok = 0;
  std::vector<double> noisy;
  for (int s = 0; s < 50; ++s) {
    typename Spsa<S, 2>::Params p;
    p.seed = 1000u + static_cast<std::uint64_t>(s);
    Spsa<S, 2> o(p);
    const auto r = o.minimize([](const Vector<S, 2>& x) { return x.squaredNorm(); }, Vector<S, 2>::Ones(),
                              SpsaBudget::of_evaluations(2000));
    REQUIRE(r.status == Status::ok);
    sphere_ok += r.x.norm() < S(2e-3f) ? 1 : 0;

    typename Spsa<S, 10>::Params q;
    q.seed = 2000u + static_cast<std::uint64_t>(s);
    Spsa<S, 10> o10(q);
    Pcg32 noise(5000u + static_cast<std::uint64_t>(s));
    const Vector<S, 10> x0 = Vector<S, 10>::Ones();
    const auto r10 = o10.minimize(
        [&](const Vector<S, 10>& x) { return x.squaredNorm() + normal<S>(noise, S(0), S(0.1)); }, x0,
        SpsaBudget::of_evaluations(3000));
    REQUIRE(r10.evaluations == 3000);
    const double e = static_cast<double>(r10.x.norm() / x0.norm());
    noisy.push_back(e);
    noisy_ok += e < 3e-2 ? 1 : 0;
  }
  std::sort(noisy.begin(), noisy.end());
  INFO("10-D noisy median |x|/|x0| " << noisy[25]);
  CHECK(sphere_ok >= 48);
  CHECK(noisy_ok >= 48);
}

TEMPLATE_TEST_CASE("box constraints hold at every evaluated point", "[spsa]", float, double) {
  using S = TestType;
  // Minimum of |x - (3, -3, 0.5)|^2 outside the box [-1, 1] x [-1, 1] x [0, 2]: the iterate
  // goes to the corner face (1, -1, 0.5).
  typename Spsa<S, 3>::Params p;
  p.lower = Vector<S, 3>(S(-1), S(-1), S(0));
  p.upper = Vector<S, 3>(S(1), S(1), S(2));
  p.gains.c = S(0.5);
  p.seed = 9u;
  Spsa<S, 3> opt(p);
  const Vector<S, 3> target(S(3), S(-3), S(0.5));
  bool inside = true;
  long evals = 0;
  const auto r = opt.minimize(
      [&](const Vector<S, 3>& x) {
        ++evals;
        inside = inside && (x.array() >= p.lower.array()).all() && (x.array() <= p.upper.array()).all();
        return (x - target).squaredNorm();
      },
      Vector<S, 3>(S(0.9), S(0.9), S(1.9)), SpsaBudget::of_evaluations(20000), [&](const auto& it) {
        inside = inside && (it.point.array() >= p.lower.array()).all() && (it.point.array() <= p.upper.array()).all();
      });
  CHECK(evals == 20000);
  CHECK(inside);
  // On a face, the clipped points of the bound coordinates add zero-mean noise of size
  // |f(1) - f(1 - c)|/(2 c) ~ 2 per bound coordinate to the free coordinate's estimate: at
  // a_k ~ 3e-4 (k = 10000) its stationary sd is sqrt(a_k 8 / 4) ~ 0.025; margin 0.1 = 4 sd.
  CHECK(r.x(0) > S(0.99));
  CHECK(r.x(1) < S(-0.99));
  CHECK(r.x(2) == Approx(0.5).margin(0.1));
  // A start outside the box is refused.
  CHECK(opt.reset(Vector<S, 3>(S(2), S(0), S(1))) == Status::rejected_out_of_range);
}

TEMPLATE_TEST_CASE("one-measurement forms converge under a constant bias of +5", "[spsa][stat]", float, double) {
  using S = TestType;
  // y = |x|^2 + 5. The bias enters the one-measurement estimate as 5/c Delta^-1, whose mean is
  // zero, so the iterate still converges (slowly: the variance is (f + 5)^2/c^2). Gains a =
  // 0.04, c = 1, 20000 evaluations from (1, 1). Measured on these seeds (Spall form): |x| median
  // 0.086, max 0.22; threshold |x| < 0.3 (|x0| = 1.41) in at least 47 of 50 seeds.
  for (GradientForm form : {GradientForm::one_measurement, GradientForm::one_measurement_granichin}) {
    int ok = 0;
    for (int s = 0; s < 50; ++s) {
      typename Spsa<S, 2>::Params p;
      p.form = form;
      p.gains.a = S(0.04);
      p.gains.c = S(1);
      p.seed = 3000u + static_cast<std::uint64_t>(s);
      Spsa<S, 2> o(p);
      const auto r = o.minimize([](const Vector<S, 2>& x) { return x.squaredNorm() + S(5); }, Vector<S, 2>::Ones(),
                                SpsaBudget::of_evaluations(20000));
      REQUIRE(r.evaluations == 20000);
      ok += r.x.norm() < S(0.3) ? 1 : 0;
    }
    INFO("form " << static_cast<int>(form));
    CHECK(ok >= 47);
  }
  // Granichin's form with segmented-uniform perturbations (not self-inverse): same claim.
  int ok = 0;
  for (int s = 0; s < 50; ++s) {
    using Opt = Spsa<S, 2, GainSchedule<S>, SegmentedUniformPerturbation<S, 2>>;
    typename Opt::Params p;
    p.form = GradientForm::one_measurement_granichin;
    p.gains.a = S(0.04);
    p.gains.c = S(1);
    p.seed = 4000u + static_cast<std::uint64_t>(s);
    Opt o(p);
    const auto r = o.minimize([](const Vector<S, 2>& x) { return x.squaredNorm() + S(5); }, Vector<S, 2>::Ones(),
                              SpsaBudget::of_evaluations(20000));
    ok += r.x.norm() < S(0.3) ? 1 : 0;
  }
  CHECK(ok >= 47);
}

