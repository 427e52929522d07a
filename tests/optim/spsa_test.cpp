// leeway::Spsa: known answers on injected perturbations for every gradient form, averaging,
// held perturbations, per-coordinate scales, user schedules and the observer.
// (spsa_statistics_test.cpp: unbiasedness, convergence, box, bias; spsa_api_test.cpp: rejection,
// Params, gains, perturbation sources, no allocation, configure.)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "leeway/optim.hpp"
#include "optim/quadratic.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;
using leeway::test::quad2;

namespace {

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

