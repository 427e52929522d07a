// leeway::Spsa: known answers on injected perturbations for every gradient form, unbiasedness
// of the gradient estimate, convergence over frozen seeds, box constraints, biased noise,
// rejection of non-finite losses, and the absence of heap allocations up to N = 100.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "leeway/optim.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

// f(x) = x0^2 + 3 x1^2 + x0, gradient (2 x0 + 1, 6 x1).
template <class S>
S quad2(const Vector<S, 2>& x) {
  return x(0) * x(0) + S(3) * x(1) * x(1) + x(0);
}

template <class S>
using Fixed2 = Spsa<S, 2, GainSchedule<S>, FixedPerturbation<S, 2>>;

template <class S>
typename Fixed2<S>::Params fixed_params(const std::array<Vector<S, 2>, 3>& seq, GradientForm form) {
  typename Fixed2<S>::Params p;
  p.form = form;
  p.perturbation.values = seq.data();
  p.perturbation.count = 3;
  p.perturbation.second_moment = S(1.25);
  p.gains.stability = S(2);  // A = 2, given
  return p;
}

// The reference formula of one iteration, written out independently of the class, in double.
struct Ref {
  double x0, x1;
};
double ref_f(double x0, double x1) { return x0 * x0 + 3 * x1 * x1 + x0; }

Ref ref_step(Ref t, double d0, double d1, double a, double c, GradientForm form, double m2) {
  double g0 = 0, g1 = 0;
  if (form == GradientForm::two_measurement) {
    const double yp = ref_f(t.x0 + c * d0, t.x1 + c * d1);
    const double ym = ref_f(t.x0 - c * d0, t.x1 - c * d1);
    g0 = (yp - ym) / (2 * c * d0);
    g1 = (yp - ym) / (2 * c * d1);
  } else if (form == GradientForm::one_measurement) {
    const double yp = ref_f(t.x0 + c * d0, t.x1 + c * d1);
    g0 = yp / (c * d0);
    g1 = yp / (c * d1);
  } else {
    const double yp = ref_f(t.x0 + c * d0, t.x1 + c * d1);
    g0 = yp * d0 / (c * m2);
    g1 = yp * d1 / (c * m2);
  }
  return {t.x0 - a * g0, t.x1 - a * g1};
}

template <class S>
double tol() {
  return std::is_same_v<S, float> ? 2e-5 : 1e-12;
}

}  // namespace

TEMPLATE_TEST_CASE("two-measurement SPSA: one iteration by hand", "[spsa]", float, double) {
  using S = TestType;
  // Constant gains a = 0.1, c = 0.5, Delta = (1, -1), theta = (1, 1):
  // theta + c Delta = (1.5, 0.5): f = 2.25 + 0.75 + 1.5 = 4.5
  // theta - c Delta = (0.5, 1.5): f = 0.25 + 6.75 + 0.5 = 7.5
  // g = (4.5 - 7.5) / (2 * 0.5) ./ Delta = (-3, 3);  theta' = (1, 1) - 0.1 (-3, 3) = (1.3, 0.7).
  const std::array<Vector<S, 2>, 3> seq{Vector<S, 2>(S(1), S(-1)), Vector<S, 2>(S(1), S(1)),
                                        Vector<S, 2>(S(-1), S(1))};
  auto p = fixed_params<S>(seq, GradientForm::two_measurement);
  p.gains.mode = GainMode::constant;
  p.gains.a = S(0.1);
  p.gains.c = S(0.5);
  Fixed2<S> opt(p);
  REQUIRE(opt.reset(Vector<S, 2>(S(1), S(1))) == Status::ok);
  CHECK(opt.ask()(0) == Approx(1.5));
  CHECK(opt.ask()(1) == Approx(0.5));
  REQUIRE_NO_ALLOCATION({ REQUIRE(opt.tell(S(4.5)) == Status::ok); });
  CHECK_FALSE(opt.stepped());
  CHECK(opt.ask()(0) == Approx(0.5));
  CHECK(opt.ask()(1) == Approx(1.5));
  REQUIRE_NO_ALLOCATION({ REQUIRE(opt.tell(S(7.5)) == Status::ok); });
  CHECK(opt.stepped());
  CHECK(opt.gradient()(0) == Approx(-3.0));
  CHECK(opt.gradient()(1) == Approx(3.0));
  CHECK(opt.x()(0) == Approx(1.3));
  CHECK(opt.x()(1) == Approx(0.7));
  CHECK(opt.iteration() == 1);
  CHECK(opt.evaluations() == 2);
  CHECK(opt.last_loss() == Approx(6.0));  // (4.5 + 7.5) / 2
  // k=1 Delta (1, 1): f(1.8, 1.2) = 3.24 + 4.32 + 1.8 = 9.36, f(0.8, 0.2) = 0.64 + 0.12 + 0.8 =
  //   1.56, g = 7.8 ./ Delta -> theta2 = (1.3 - 0.78, 0.7 - 0.78) = (0.52, -0.08).
  // k=2 Delta (-1, 1): f(0.02, 0.42) = 0.0004 + 0.5292 + 0.02 = 0.5496, f(1.02, -0.58) = 1.0404 +
  //   1.0092 + 1.02 = 3.0696, g = -2.52 ./ Delta = (2.52, -2.52) -> theta3 = (0.268, 0.172).
  for (int i = 0; i < 4; ++i) REQUIRE(opt.tell(quad2(opt.ask())) == Status::ok);
  CHECK(opt.x()(0) == Approx(0.268).epsilon(1e-5));
  CHECK(opt.x()(1) == Approx(0.172).epsilon(1e-5));
  CHECK(opt.last_loss() == Approx(1.8096).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("every gradient form: three iterations equal the reference formula", "[spsa]", float, double) {
  using S = TestType;
  const std::array<Vector<S, 2>, 3> seq{Vector<S, 2>(S(1), S(-1)), Vector<S, 2>(S(0.5), S(2)),
                                        Vector<S, 2>(S(-1.5), S(1))};
  for (GradientForm form : {GradientForm::two_measurement, GradientForm::one_measurement,
                            GradientForm::one_measurement_granichin}) {
    auto p = fixed_params<S>(seq, form);
    p.gains.a = S(0.05);
    p.gains.c = S(0.2);
    Fixed2<S> opt(p);
    Ref t{1.0, -0.5};
    Vector<S, 2> x0(S(1), S(-0.5));
    const auto r = opt.minimize([](const Vector<S, 2>& x) { return quad2(x); }, x0, SpsaBudget::of_iterations(3));
    REQUIRE(r.status == Status::ok);
    REQUIRE(r.iterations == 3);
    for (int k = 0; k < 3; ++k) {
      // a_k = a / (k + 1 + A)^alpha, c_k = c / (k + 1)^gamma with A = 2 (Spall 1998).
      const double ak = 0.05 / std::pow(k + 1 + 2.0, 0.602);
      const double ck = 0.2 / std::pow(k + 1.0, 0.101);
      t = ref_step(t, static_cast<double>(seq[static_cast<std::size_t>(k)](0)),
                   static_cast<double>(seq[static_cast<std::size_t>(k)](1)), ak, ck, form, 1.25);
    }
    INFO("form " << static_cast<int>(form));
    CHECK(static_cast<double>(r.x(0)) == Approx(t.x0).epsilon(tol<S>()));
    CHECK(static_cast<double>(r.x(1)) == Approx(t.x1).epsilon(tol<S>()));
    CHECK(r.evaluations == (form == GradientForm::two_measurement ? 6 : 3));
  }
}

TEMPLATE_TEST_CASE("averaged gradient: the mean of the per-Delta estimates", "[spsa]", float, double) {
  using S = TestType;
  // Two Deltas per iteration; by the reference formula each gives g = 2-point estimate; the
  // step uses their mean. Iteration 1 with constant gains a = 0.1, c = 0.5 at theta = (1, 1):
  // Delta (1, -1): g = (-3, 3) (see the hand case above).
  // Delta (1, 1): f(1.5, 1.5) = 2.25 + 6.75 + 1.5 = 10.5, f(0.5, 0.5) = 0.25 + 0.75 + 0.5 = 1.5,
  //   g = 9 / 1 ./ (1, 1) = (9, 9). Mean (3, 6): theta' = (1 - 0.3, 1 - 0.6) = (0.7, 0.4).
  const std::array<Vector<S, 2>, 3> seq{Vector<S, 2>(S(1), S(-1)), Vector<S, 2>(S(1), S(1)),
                                        Vector<S, 2>(S(-1), S(1))};
  auto p = fixed_params<S>(seq, GradientForm::two_measurement);
  p.gains.mode = GainMode::constant;
  p.gains.a = S(0.1);
  p.gains.c = S(0.5);
  p.averages = 2;
  Fixed2<S> opt(p);
  CHECK(opt.evaluations_per_iteration() == 4);
  const auto r = opt.minimize([](const Vector<S, 2>& x) { return quad2(x); }, Vector<S, 2>(S(1), S(1)),
                              SpsaBudget::of_iterations(1));
  CHECK(r.evaluations == 4);
  CHECK(r.x(0) == Approx(0.7));
  CHECK(r.x(1) == Approx(0.4));
  CHECK(opt.gradient()(0) == Approx(3.0));
  CHECK(opt.gradient()(1) == Approx(6.0));
}

TEMPLATE_TEST_CASE("held perturbation, per-coordinate scale, user schedule", "[spsa]", float, double) {
  using S = TestType;
  SECTION("a Delta is kept for hold_steps iterations") {
    typename Spsa<S, 4>::Params p;
    p.hold_steps = 3;
    p.seed = 11u;
    Spsa<S, 4> opt(p);
    REQUIRE(opt.reset(Vector<S, 4>::Ones()) == Status::ok);
    std::vector<Vector<S, 4>> seen;
    for (int k = 0; k < 9; ++k) {
      seen.push_back(opt.perturbation());
      REQUIRE(opt.tell(opt.ask().squaredNorm()) == Status::ok);
      REQUIRE(opt.tell(opt.ask().squaredNorm()) == Status::ok);
    }
    CHECK(seen[0] == seen[1]);
    CHECK(seen[1] == seen[2]);
    CHECK(seen[3] == seen[4]);
    CHECK(seen[6] == seen[8]);
    // Three fresh Rademacher 4-vectors: all equal with probability 2^-8 each; seed 11 differs.
    CHECK((seen[0] != seen[3] || seen[3] != seen[6]));
  }
  SECTION("scale s: points at theta +- c s .* Delta, g_i divided by s_i") {
    const std::array<Vector<S, 2>, 3> seq{Vector<S, 2>(S(1), S(-1)), Vector<S, 2>(S(1), S(1)),
                                          Vector<S, 2>(S(-1), S(1))};
    auto p = fixed_params<S>(seq, GradientForm::two_measurement);
    p.gains.mode = GainMode::constant;
    p.gains.a = S(0.1);
    p.gains.c = S(0.5);
    p.scale = Vector<S, 2>(S(2), S(1));
    Fixed2<S> opt(p);
    REQUIRE(opt.reset(Vector<S, 2>(S(1), S(1))) == Status::ok);
    // theta + c s Delta = (1 + 1, 1 - 0.5) = (2, 0.5): f = 4 + 0.75 + 2 = 6.75
    // theta - c s Delta = (0, 1.5): f = 0 + 6.75 + 0 = 6.75 -> g = 0.
    CHECK(opt.ask()(0) == Approx(2.0));
    CHECK(opt.ask()(1) == Approx(0.5));
    REQUIRE(opt.tell(quad2(opt.ask())) == Status::ok);
    CHECK(opt.ask()(0) == Approx(0.0).margin(1e-7));
    REQUIRE(opt.tell(quad2(opt.ask())) == Status::ok);
    CHECK(opt.gradient()(0) == Approx(0.0).margin(1e-6));
    // Second iteration, Delta (1, 1), theta (1, 1): points (2, 1.5) f = 4 + 6.75 + 2 = 12.75,
    // (0, 0.5) f = 0.75: g = 12 / (2 * 0.5) ./ (2, 1) = (6, 12).
    REQUIRE(opt.tell(quad2(opt.ask())) == Status::ok);
    REQUIRE(opt.tell(quad2(opt.ask())) == Status::ok);
    CHECK(opt.gradient()(0) == Approx(6.0));
    CHECK(opt.gradient()(1) == Approx(12.0));
  }
  SECTION("a user gain schedule replaces the default") {
    struct Harmonic {
      struct Params {
        S a = S(0.5);
        bool valid() const { return a > S(0); }
      };
      explicit Harmonic(const Params& q) : q_(q) {}
      void plan(long) {}
      SpsaGains<S> at(long k) const { return {q_.a / static_cast<S>(k + 1), S(0.1)}; }
      Params q_;
    };
    typename Spsa<S, 2, Harmonic>::Params p;
    Spsa<S, 2, Harmonic> opt(p);
    long k_seen = 0;
    bool gains_ok = true;
    const auto r = opt.minimize([](const Vector<S, 2>& x) { return x.squaredNorm(); }, Vector<S, 2>::Ones(),
                                SpsaBudget::of_iterations(5), [&](const auto& it) {
                                  gains_ok = gains_ok && it.gains.a == S(0.5) / static_cast<S>(it.iteration + 1) &&
                                             it.gains.c == S(0.1);
                                  ++k_seen;
                                });
    CHECK(r.iterations == 5);
    CHECK(k_seen == 5);
    CHECK(gains_ok);
  }
}

TEMPLATE_TEST_CASE("the observer sees every step and costs no evaluation", "[spsa]", float, double) {
  using S = TestType;
  typename Spsa<S, 3>::Params p;
  p.seed = 5u;
  Spsa<S, 3> opt(p);
  long calls = 0, evals = 0;
  bool consistent = true;
  Vector<S, 3> prev = Vector<S, 3>::Ones();
  const auto loss = [&](const Vector<S, 3>& x) {
    ++evals;
    return x.squaredNorm();
  };
  const auto r = opt.minimize(loss, prev, SpsaBudget::of_evaluations(101), [&](const auto& it) {
    consistent = consistent && it.iteration == calls && it.evaluations == 2 * (calls + 1) &&
                 (it.point - prev - it.step).norm() <= S(1e-6f) &&
                 (it.step + it.gains.a * it.gradient).norm() <= S(1e-5f);
    prev = it.point;
    ++calls;
  });
  CHECK(consistent);
  CHECK(calls == 50);  // 101 evaluations hold 50 whole iterations
  CHECK(r.iterations == 50);
  CHECK(r.evaluations == 100);
  CHECK(evals == 100);
  CHECK(r.has_last_loss);
  // Same seed, same result, bit for bit; the observer does not change the run.
  Spsa<S, 3> again(p);
  const auto r2 = again.minimize([](const Vector<S, 3>& x) { return x.squaredNorm(); }, Vector<S, 3>::Ones(),
                                 SpsaBudget::of_evaluations(101));
  CHECK(r2.x == r.x);
  const auto r3 = again.minimize([](const Vector<S, 3>& x) { return x.squaredNorm(); }, Vector<S, 3>::Ones(),
                                 SpsaBudget::of_evaluations(101));
  CHECK(r3.x == r.x);  // minimize restarts the seeded stream
}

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

TEMPLATE_TEST_CASE("a non-finite loss rejects the iteration and leaves the iterate unchanged", "[spsa]", float,
                   double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  typename Spsa<S, 2>::Params p;
  p.max_rejections = 3;
  Spsa<S, 2> opt(p);
  CHECK(opt.tell(S(1)) == Status::not_initialized);
  const Vector<S, 2> x0(S(0.5), S(-0.25));
  REQUIRE(opt.reset(x0) == Status::ok);
  REQUIRE(opt.tell(S(1)) == Status::ok);
  REQUIRE_NO_ALLOCATION({ REQUIRE(opt.tell(nan) == Status::rejected_non_finite); });
  CHECK(opt.x() == x0);
  CHECK(opt.iteration() == 0);
  CHECK(opt.phase() == 0);  // the iteration restarts
  CHECK(opt.tell(std::numeric_limits<S>::infinity()) == Status::rejected_non_finite);
  CHECK(opt.tell(nan) == Status::too_many_rejections);
  CHECK(opt.x() == x0);
  // A good iteration clears the count.
  REQUIRE(opt.tell(S(1)) == Status::ok);
  REQUIRE(opt.tell(S(2)) == Status::ok);
  CHECK(opt.iteration() == 1);
  CHECK(opt.rejections() == 0);
  // A step that overflows is rejected too.
  const Vector<S, 2> x1 = opt.x();
  REQUIRE(opt.tell(std::numeric_limits<S>::max()) == Status::ok);
  CHECK(opt.tell(-std::numeric_limits<S>::max()) == Status::rejected_non_finite);
  CHECK(opt.x() == x1);

  // minimize on a loss that is always NaN ends with too_many_rejections at x0.
  Spsa<S, 2> o2(p);
  const auto r = o2.minimize([&](const Vector<S, 2>&) { return nan; }, x0, SpsaBudget::of_evaluations(1000));
  CHECK(r.status == Status::too_many_rejections);
  CHECK(r.x == x0);
  CHECK(r.evaluations == 3);
  CHECK(r.iterations == 0);
  CHECK_FALSE(r.has_last_loss);
  // A loss that is NaN on part of the plane that half of the first points reach
  // (x0 + x1 = 0.25 - 2 c = -0.35 when Delta = +-(1, 1)): those iterations are dropped, the run
  // goes on, the iterate stays finite and converges.
  typename Spsa<S, 2>::Params q;
  q.max_rejections = 50;
  Spsa<S, 2> o3(q);
  const auto r3 = o3.minimize(
      [&](const Vector<S, 2>& x) { return x(0) + x(1) < S(-0.3) ? nan : (x - Vector<S, 2>(S(1), S(0))).squaredNorm(); },
      x0, SpsaBudget::of_evaluations(2000));
  CHECK(r3.status == Status::ok);
  CHECK(is_finite(r3.x));
  CHECK((r3.x - Vector<S, 2>(S(1), S(0))).norm() < S(0.1));
}

TEMPLATE_TEST_CASE("Params, reset and budget checks", "[spsa]", float, double) {
  using S = TestType;
  using P = typename Spsa<S, 2>::Params;
  CHECK(P().valid());
  P p;
  p.averages = 0;
  CHECK_FALSE(p.valid());
  p = P();
  p.averages = 2;
  p.hold_steps = 2;
  CHECK_FALSE(p.valid());
  p = P();
  p.scale(1) = S(0);
  CHECK_FALSE(p.valid());
  p = P();
  p.lower(0) = S(1);
  p.upper(0) = S(0);
  CHECK_FALSE(p.valid());
  p = P();
  p.lower(0) = std::numeric_limits<S>::quiet_NaN();
  CHECK_FALSE(p.valid());
  p = P();
  p.gains.a = S(-1);
  CHECK_FALSE(p.valid());
  p = P();
  p.gains.alpha = std::numeric_limits<S>::infinity();
  CHECK_FALSE(p.valid());
  p = P();
  p.max_rejections = 0;
  CHECK_FALSE(p.valid());
  CHECK_FALSE(typename FixedPerturbation<S, 2>::Params().valid());
  typename SegmentedUniformPerturbation<S, 2>::Params sp;
  sp.lo = S(0);
  CHECK_FALSE(sp.valid());

  p = P();
  p.gains.a = S(0);
  Spsa<S, 2> bad(p);
  CHECK(bad.reset(Vector<S, 2>::Zero()) == Status::invalid_params);
  const auto rb = bad.minimize([](const Vector<S, 2>& x) { return x.squaredNorm(); }, Vector<S, 2>::Ones(),
                               SpsaBudget::of_iterations(10));
  CHECK(rb.status == Status::invalid_params);
  CHECK(rb.evaluations == 0);
  Spsa<S, 2> good;
  CHECK(good.reset(Vector<S, 2>(std::numeric_limits<S>::quiet_NaN(), S(0))) == Status::rejected_non_finite);
  CHECK(good.minimize([](const Vector<S, 2>& x) { return x.squaredNorm(); }, Vector<S, 2>::Ones(), SpsaBudget{})
            .status == Status::invalid_params);
  // Iteration budget and evaluation budget, whichever comes first.
  const auto r = good.minimize([](const Vector<S, 2>& x) { return x.squaredNorm(); }, Vector<S, 2>::Ones(),
                               SpsaBudget{7, 100});
  CHECK(r.iterations == 7);
  CHECK(r.evaluations == 14);
}

TEMPLATE_TEST_CASE("gain schedule: Spall's sequences, automatic A, constant mode", "[spsa]", float, double) {
  using S = TestType;
  typename GainSchedule<S>::Params gp;
  gp.a = S(2);
  gp.c = S(0.5);
  GainSchedule<S> g(gp);
  g.plan(1000);
  CHECK(g.stability() == Approx(100.0));  // 10% of 1000 iterations
  const auto g9 = g.at(9);
  CHECK(g9.a == Approx(2.0 / std::pow(110.0, 0.602)));
  CHECK(g9.c == Approx(0.5 / std::pow(10.0, 0.101)));
  g.plan(0);
  CHECK(g.stability() == S(0));
  gp.stability = S(7);
  GainSchedule<S> fixed(gp);
  fixed.plan(1000);
  CHECK(fixed.stability() == S(7));
  // Carried forward for consecutive k: close to the formulas at every k up to 200000.
  gp.stability = S(-1);
  GainSchedule<S> seq(gp);
  seq.plan(20000);
  double worst = 0;
  for (long k = 0; k < 200000; ++k) {
    const auto got = seq.at(k);
    const auto want = seq.exact(k);
    worst = std::max(worst, std::abs(static_cast<double>(got.a / want.a) - 1.0));
    worst = std::max(worst, std::abs(static_cast<double>(got.c / want.c) - 1.0));
  }
  INFO("largest relative difference " << worst);
  CHECK(worst < (std::is_same_v<S, float> ? 1e-5 : 2e-14));
  // A jump (not k + 1) falls back on the formulas.
  CHECK(seq.at(5).a == seq.exact(5).a);
  gp.mode = GainMode::constant;
  GainSchedule<S> c(gp);
  CHECK(c.at(12345).a == S(2));
  CHECK(c.at(12345).c == S(0.5));
}

TEMPLATE_TEST_CASE("perturbation sources: signs from bits, moments", "[spsa][stat]", float, double) {
  using S = TestType;
  // Rademacher: bit j of one 32-bit draw is the sign of component j; 40 components use 2 draws.
  RademacherPerturbation<S, 40> rp;
  Pcg32 g(21u), ref(21u);
  Vector<S, 40> d;
  REQUIRE_NO_ALLOCATION({ rp.draw(g, d); });
  const std::uint32_t b0 = ref(), b1 = ref();
  for (int i = 0; i < 40; ++i) {
    const std::uint32_t bits = i < 32 ? b0 : b1;
    const bool plus = ((bits >> static_cast<unsigned>(i % 32)) & 1u) != 0u;
    REQUIRE(d(i) == (plus ? S(1) : S(-1)));
  }
  CHECK(g == ref);
  // Segmented uniform on +-[0.5, 1.5]: |Delta| in range, mean 0, E[Delta^2] = 13/12.
  SegmentedUniformPerturbation<S, 8> su;
  double s1 = 0, s2 = 0;
  bool in_range = true;
  const int n = 4000;
  Vector<S, 8> e;
  for (int k = 0; k < n; ++k) {
    su.draw(g, e);
    for (int i = 0; i < 8; ++i) {
      const double v = static_cast<double>(e(i));
      in_range = in_range && std::abs(v) >= 0.5 && std::abs(v) <= 1.5;
      s1 += v;
      s2 += v * v;
    }
  }
  const double m = 8.0 * n;
  CHECK(in_range);
  // sd of Delta is sqrt(13/12) = 1.04: 5 se of the mean = 5 * 1.04 / sqrt(32000) = 0.029; sd of
  // Delta^2 is about 0.62: 5 se = 0.017.
  CHECK(std::abs(s1 / m) < 0.029);
  CHECK(std::abs(s2 / m - 13.0 / 12.0) < 0.017);
  CHECK(static_cast<double>(su.second_moment()) == Approx(13.0 / 12.0));
}

TEMPLATE_TEST_CASE("constant gains track a drifting optimum online", "[spsa][stat]", float, double) {
  using S = TestType;
  // The optimum moves at 0.001 per step along x; with constant a = 0.05, c = 0.05 the iterate
  // follows with a lag of about v / (2 a) = 0.01 plus perturbation noise. After 4000 steps the
  // optimum is at (4, 0); a decaying schedule would have fallen behind (a_k -> 0).
  typename Spsa<S, 2>::Params p;
  p.gains.mode = GainMode::constant;
  p.gains.a = S(0.05);
  p.gains.c = S(0.05);
  p.seed = 77u;
  Spsa<S, 2> opt(p);
  REQUIRE(opt.reset(Vector<S, 2>::Zero()) == Status::ok);
  Vector<S, 2> target = Vector<S, 2>::Zero();
  REQUIRE_NO_ALLOCATION({
    for (int t = 0; t < 8000; ++t) {
      if (t % 2 == 0) target(0) += S(0.001);
      const Status st = opt.tell((opt.ask() - target).squaredNorm());
      if (st != Status::ok) break;
    }
  });
  CHECK(opt.iteration() == 4000);
  CHECK((opt.x() - target).norm() < S(0.05));
}

namespace {
template <class S, int N>
void no_alloc_run() {
  typename Spsa<S, N>::Params p;
  p.seed = 3u;
  p.lower = Vector<S, N>::Constant(S(-2));
  p.upper = Vector<S, N>::Constant(S(2));
  p.averages = 2;
  Spsa<S, N> opt(p);
  Pcg32 noise(4u);
  SpsaResult<S, N> r;
  long seen = 0;
  REQUIRE_NO_ALLOCATION({
    r = opt.minimize([&](const Vector<S, N>& x) { return x.squaredNorm() + normal<S>(noise, S(0), S(0.01)); },
                     Vector<S, N>::Ones(), SpsaBudget::of_iterations(200), [&](const auto&) { ++seen; });
  });
  CHECK(r.iterations == 200);
  CHECK(seen == 200);
  CHECK(r.x.norm() < Vector<S, N>::Ones().norm());
  for (GradientForm form : {GradientForm::one_measurement, GradientForm::one_measurement_granichin}) {
    typename Spsa<S, N, GainSchedule<S>, SegmentedUniformPerturbation<S, N>>::Params q;
    q.form = form;
    q.scale = Vector<S, N>::Constant(S(0.5));
    Spsa<S, N, GainSchedule<S>, SegmentedUniformPerturbation<S, N>> o(q);
    REQUIRE_NO_ALLOCATION({
      (void)o.minimize([](const Vector<S, N>& x) { return x.squaredNorm(); }, Vector<S, N>::Ones(),
                       SpsaBudget::of_evaluations(50));
    });
  }
}
}  // namespace

TEMPLATE_TEST_CASE("no heap allocation for N = 1, 2, 10, 33, 100", "[spsa]", float, double) {
  no_alloc_run<TestType, 1>();
  no_alloc_run<TestType, 2>();
  no_alloc_run<TestType, 10>();
  no_alloc_run<TestType, 33>();
  no_alloc_run<TestType, 100>();
}

TEMPLATE_TEST_CASE("configure() in place equals a freshly constructed optimizer", "[spsa]", float, double) {
  // The tracker re-configures its optimizer in place (a temporary costs 0.8 KB of stack on the
  // MCU); after reset() the run must be bit for bit the one of a new object with those params.
  using S = TestType;
  using Opt = Spsa<S, 2>;
  typename Opt::Params first;
  first.seed = 7;
  first.gains.a = S(0.3f);
  typename Opt::Params second;
  second.seed = 99;
  second.gains.a = S(0.1f);
  second.gains.c = S(0.05f);
  second.lower = Vector<S, 2>(S(-2), S(-2));
  second.upper = Vector<S, 2>(S(2), S(2));
  Opt used(first);
  REQUIRE(used.reset(Vector<S, 2>(S(1), S(1))) == Status::ok);
  for (int k = 0; k < 25; ++k) REQUIRE(used.tell(quad2<S>(used.ask())) == Status::ok);  // dirty state
  REQUIRE_NO_ALLOCATION({ used.configure(second); });
  Opt fresh(second);
  const Vector<S, 2> x0(S(1.5f), S(-0.5f));
  REQUIRE(used.reset(x0) == Status::ok);
  REQUIRE(fresh.reset(x0) == Status::ok);
  for (int k = 0; k < 40; ++k) {
    REQUIRE(used.ask() == fresh.ask());
    const S y = quad2<S>(fresh.ask());
    REQUIRE(used.tell(y) == fresh.tell(y));
  }
  CHECK(used.x() == fresh.x());
  CHECK(used.iteration() == fresh.iteration());
  CHECK(used.evaluations() == fresh.evaluations());
  // Invalid parameters are reported by reset(), as for a constructed optimizer.
  second.gains.a = S(-1);
  used.configure(second);
  CHECK(used.reset(x0) == Status::invalid_params);
}
