// leeway::ConstantGains: the constant-gain schedule without the decaying branch (no pow) runs
// an SPSA tracking run bit for bit as GainSchedule in GainMode::constant, and validates the
// same ranges.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/optim.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

TEMPLATE_TEST_CASE("ConstantGains: same iterates as GainSchedule in constant mode, bit for bit", "[spsa]", float,
                   double) {
  using S = TestType;
  // A drifting quadratic with a box and clipping (the tracker's use: two measurements, constant
  // gains, bounded); both optimizers see the same losses at the same points, so any difference
  // in the gains would show in the iterates at once.
  typename Spsa<S, 4>::Params pa;
  pa.gains.mode = GainMode::constant;
  pa.gains.a = S(0.15);
  pa.gains.c = S(0.2);
  pa.seed = 11u;
  pa.lower = Vector<S, 4>::Constant(S(-3));
  pa.upper = Vector<S, 4>::Constant(S(3));
  typename Spsa<S, 4, ConstantGains<S>>::Params pb;
  pb.gains.a = pa.gains.a;
  pb.gains.c = pa.gains.c;
  pb.seed = pa.seed;
  pb.lower = pa.lower;
  pb.upper = pa.upper;
  Spsa<S, 4> a(pa);
  Spsa<S, 4, ConstantGains<S>> b(pb);
  const Vector<S, 4> x0(S(0.5), S(-1), S(2), S(0));
  REQUIRE(a.reset(x0) == Status::ok);
  REQUIRE(b.reset(x0) == Status::ok);
  Vector<S, 4> target(S(1), S(2), S(-1), S(0.5));
  int differences = 0;
  REQUIRE_NO_ALLOCATION({
    for (int t = 0; t < 2000; ++t) {
      if (t % 2 == 0) target(0) += S(0.001);
      if (!(a.ask().array() == b.ask().array()).all()) ++differences;
      const S ya = (a.ask() - target).squaredNorm();
      const S yb = (b.ask() - target).squaredNorm();
      if (a.tell(ya) != b.tell(yb)) ++differences;
    }
  });
  CHECK(differences == 0);
  CHECK((a.x().array() == b.x().array()).all());
  CHECK(a.iteration() == 1000);
  CHECK(b.iteration() == 1000);
  // The gains are the parameters whatever k.
  ConstantGains<S> g(pb.gains);
  g.plan(500);
  CHECK(g.at(0).a == S(0.15));
  CHECK(g.at(12345).c == S(0.2));
  CHECK(g.stability() == S(0));
}

TEMPLATE_TEST_CASE("ConstantGains: the ranges of GainSchedule's a and c; not calibratable", "[spsa]", float, double) {
  using S = TestType;
  typename ConstantGains<S>::Params p;
  CHECK(p.valid());
  p.a = S(0);
  CHECK_FALSE(p.valid());
  p.a = S(1);
  p.c = S(2e6f);
  CHECK_FALSE(p.valid());
  p.c = std::numeric_limits<S>::quiet_NaN();
  CHECK_FALSE(p.valid());
  typename Spsa<S, 2, ConstantGains<S>>::Params q;
  CHECK(q.valid());
  q.calibration.enabled = true;
  CHECK_FALSE(q.valid());  // calibration needs GainSchedule
}

TEMPLATE_TEST_CASE("Spsa::set_bounds + reset runs bit for bit as configure with the new box", "[spsa]", float, double) {
  using S = TestType;
  // The wind tracker's use: configured once without a box, the box set at each start. Against
  // an optimizer configured with the box from scratch, over a run that hits the bounds.
  using Opt = Spsa<S, 4, ConstantGains<S>>;
  typename Opt::Params p;
  p.gains.a = S(0.3);
  p.gains.c = S(0.2);
  p.seed = 5u;
  typename Opt::Params boxed = p;
  boxed.lower = Vector<S, 4>(S(-1), S(-1), S(-0.5), S(-2));
  boxed.upper = Vector<S, 4>(S(1), S(0.5), S(0.5), S(2));
  Opt a;
  a.configure(p);
  Opt b;
  b.configure(boxed);
  const Vector<S, 4> x0(S(0.2), S(0.1), S(0), S(-1));
  // A run of a first, as the tracker's optimizer has run before it restarts.
  REQUIRE(a.reset(x0) == Status::ok);
  for (int t = 0; t < 20; ++t) (void)a.tell(a.ask().squaredNorm());
  // Invalid boxes change nothing.
  Vector<S, 4> bad_lower = boxed.lower;
  bad_lower(1) = S(2);
  const Vector<S, 4> before = a.ask();
  CHECK(a.set_bounds(bad_lower, boxed.upper) == Status::invalid_params);
  bad_lower(1) = std::numeric_limits<S>::quiet_NaN();
  CHECK(a.set_bounds(bad_lower, boxed.upper) == Status::invalid_params);
  bad_lower(1) = std::numeric_limits<S>::infinity();
  CHECK(a.set_bounds(bad_lower, Vector<S, 4>::Constant(std::numeric_limits<S>::infinity())) == Status::invalid_params);
  CHECK((a.ask().array() == before.array()).all());
  CHECK(a.tell(a.ask().squaredNorm()) == Status::ok);
  // Set the box: reset() is needed again, then the runs agree bit for bit.
  REQUIRE(a.set_bounds(boxed.lower, boxed.upper) == Status::ok);
  CHECK(a.tell(S(1)) == Status::not_initialized);
  REQUIRE(a.reset(x0) == Status::ok);
  REQUIRE(b.reset(x0) == Status::ok);
  const Vector<S, 4> target(S(3), S(-3), S(0.2), S(0.1));  // outside the box: the bounds act
  int differences = 0;
  REQUIRE_NO_ALLOCATION({
    for (int t = 0; t < 400; ++t) {
      if (!(a.ask().array() == b.ask().array()).all()) ++differences;
      if (a.tell((a.ask() - target).squaredNorm()) != b.tell((b.ask() - target).squaredNorm())) ++differences;
    }
  });
  CHECK(differences == 0);
  CHECK((a.x().array() == b.x().array()).all());
  CHECK(a.x()(0) == S(1));  // on the bound
  CHECK(a.x()(1) == S(-1));
}
