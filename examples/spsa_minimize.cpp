// spsa_minimize: leeway::Spsa on a noisy loss, used two ways.
//  1. Offline: minimize() a 4-parameter loss whose every measurement carries N(0, 0.05^2)
//     noise, printing a short progress table from the observer (no extra evaluation).
//  2. Online, as firmware would: one measurement per control period through ask()/tell(),
//     with constant gains, while the optimum drifts; the point being flown is ask().
//
//   spsa_minimize [seed]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "leeway/core.hpp"
#include "leeway/optim.hpp"

namespace {
using Vec4 = leeway::Vector<double, 4>;

// A badly scaled quadratic with its minimum at `target`: weights 1, 4, 0.5, 2.
double true_loss(const Vec4& x, const Vec4& target) {
  const Vec4 w(1.0, 4.0, 0.5, 2.0);
  return (x - target).cwiseAbs2().dot(w);
}
}  // namespace

int main(int argc, char** argv) {
  const unsigned long seed = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 1ul;
  leeway::Pcg32 noise(seed + 1000u);
  const Vec4 target(0.5, -1.0, 2.0, 0.25);
  const Vec4 x0 = Vec4::Zero();

  // 1. Offline.
  leeway::Spsa<double, 4>::Params p;
  p.seed = seed;
  // a_0 = a / (1 + A)^0.602 with A = 200 (10% of 2000 iterations): 0.5 gives a_0 = 0.02, a first
  // step of about a_0 |g(x0)| = 0.02 * 9 ~ 0.2, and a_k * (largest curvature 8) well below 2.
  p.gains.a = 0.5;
  p.gains.c = 0.1;   // about twice the noise sd (Spall 1998: c near the noise level)
  leeway::Spsa<double, 4> opt(p);
  const auto measured = [&](const Vec4& x) { return true_loss(x, target) + leeway::normal(noise, 0.0, 0.05); };
  std::printf("offline: minimize a noisy 4-D quadratic, 4000 evaluations, noise sd 0.05\n");
  std::printf("%10s %12s %14s %14s %12s\n", "iteration", "evaluations", "a_k", "true loss", "|x - x*|");
  std::printf("%10d %12d %14s %14.6f %12.6f\n", 0, 0, "-", true_loss(x0, target), (x0 - target).norm());
  const auto result = opt.minimize(measured, x0, leeway::SpsaBudget::of_evaluations(4000), [&](const auto& it) {
    const long k = it.iteration + 1;
    if (k == 1 || k == 10 || k == 100 || k % 500 == 0) {
      std::printf("%10ld %12ld %14.6f %14.6f %12.6f\n", k, it.evaluations, it.gains.a, true_loss(it.point, target),
                  (it.point - target).norm());
    }
  });
  std::printf("status %s after %ld iterations, %ld evaluations; last measured loss %.4f\n",
              leeway::to_string(result.status), result.iterations, result.evaluations, result.last_loss);
  std::printf("x = (%.4f, %.4f, %.4f, %.4f), x* = (%.2f, %.2f, %.2f, %.2f)\n\n", result.x(0), result.x(1), result.x(2),
              result.x(3), target(0), target(1), target(2), target(3));

  // 2. Online: one measurement per 0.1 s control period, the optimum drifting 0.02 per second
  // along its first coordinate; constant gains so that the estimate keeps following.
  leeway::Spsa<double, 4>::Params q = p;
  q.gains.mode = leeway::GainMode::constant;
  q.gains.a = 0.02;
  q.gains.c = 0.1;
  leeway::Spsa<double, 4> tracker(q);
  if (tracker.reset(x0) != leeway::Status::ok) return 1;
  Vec4 moving = target;
  std::printf("online: ask()/tell() at 10 Hz, optimum drifting 0.02 per second, constant gains\n");
  std::printf("%8s %10s %12s %12s\n", "time s", "steps", "x*_0", "|x - x*|");
  for (int t = 0; t <= 3000; ++t) {  // 300 s
    moving(0) = target(0) + 0.02 * 0.1 * t;
    const Vec4& fly = tracker.ask();  // the setting applied for this control period
    const double y = true_loss(fly, moving) + leeway::normal(noise, 0.0, 0.05);  // measured a period later
    const leeway::Status st = tracker.tell(y);
    if (st != leeway::Status::ok) std::printf("  measurement refused: %s\n", leeway::to_string(st));
    if (t % 500 == 0) {
      std::printf("%8.1f %10ld %12.4f %12.4f\n", 0.1 * t, tracker.iteration(), moving(0), (tracker.x() - moving).norm());
    }
  }
  return 0;
}
