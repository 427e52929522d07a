// leeway::Spsa's contract: a non-finite loss rejects the iteration, Params / reset / budget
// checks, the gain schedule, the perturbation sources, constant gains online, no heap
// allocation up to N = 100, configure() in place.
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

