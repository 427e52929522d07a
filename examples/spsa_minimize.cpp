// spsa_minimize: leeway::Spsa on a noisy loss, the two ways it is used (docs/tools.md).
//  quadratic (offline): minimize() a badly scaled 4-parameter quadratic whose every
//     measurement carries N(0, sd^2) noise, with decaying gains, printing a short progress
//     table from the observer (no extra evaluation).
//  drifting (online, as firmware would): one measurement per 0.1 s control period through
//     ask()/tell(), with constant gains, while the optimum drifts 0.02 per second along its
//     first coordinate; the point being flown is ask().
// With --seeds N > 1 each problem is solved for every seed and a last table gives the final
// distance to the optimum per seed.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.hpp"
#include "csv.hpp"
#include "leeway/core.hpp"
#include "leeway/optim.hpp"

namespace {
using Vec4 = leeway::Vector<double, 4>;
namespace cli = leeway::loop::cli;

// A badly scaled quadratic with its minimum at `target`: weights 1, 4, 0.5, 2.
double true_loss(const Vec4& x, const Vec4& target) {
  const Vec4 w(1.0, 4.0, 0.5, 2.0);
  return (x - target).cwiseAbs2().dot(w);
}

struct Settings {
  long evaluations = 4000;  // quadratic: loss measurements
  long steps = 3000;        // drifting: control periods of 0.1 s
  // quadratic, decaying gains: a_0 = a / (1 + A)^0.602 with A = 200 (10% of 2000 iterations):
  // a = 0.5 gives a_0 = 0.02, a first step of about a_0 |g(x0)| = 0.02 * 9 ~ 0.2, and a_k times
  // the largest curvature (8) well below 2; c about twice the noise sd (Spall 1998: c near the
  // noise level); A < 0: automatic.
  double a = 0.5, c = 0.1, stability = -1, alpha = 0.602, gamma = 0.101;
  double online_a = 0.02, online_c = 0.1;                                // drifting, constant
  double noise_sd = 0.05;
};

// One offline minimization; returns |x - x*| at the end (the table only for `verbose`).
double quadratic(const Settings& s, std::uint64_t seed, bool verbose) {
  leeway::Pcg32 noise(seed + 1000u);
  const Vec4 target(0.5, -1.0, 2.0, 0.25);
  const Vec4 x0 = Vec4::Zero();
  leeway::Spsa<double, 4>::Params p;
  p.seed = seed;
  p.gains.a = s.a;
  p.gains.c = s.c;
  p.gains.stability = s.stability;
  p.gains.alpha = s.alpha;
  p.gains.gamma = s.gamma;
  leeway::Spsa<double, 4> opt(p);
  const auto measured = [&](const Vec4& x) { return true_loss(x, target) + leeway::normal(noise, 0.0, s.noise_sd); };
  if (verbose) {
    std::printf("quadratic (offline), seed %llu: minimize a noisy 4-D quadratic, %ld evaluations, noise sd %g, "
                "a %g, c %g, A %s, alpha %g, gamma %g\n",
                static_cast<unsigned long long>(seed), s.evaluations, s.noise_sd, s.a, s.c,
                s.stability < 0 ? "10% of the iterations" : leeway::loop::format_general(s.stability, 6).c_str(), s.alpha,
                s.gamma);
    std::printf("%10s %12s %14s %14s %12s\n", "iteration", "evaluations", "a_k", "true loss", "|x - x*|");
    std::printf("%10d %12d %14s %14.6f %12.6f\n", 0, 0, "-", true_loss(x0, target), (x0 - target).norm());
  }
  const auto result = opt.minimize(measured, x0, leeway::SpsaBudget::of_evaluations(s.evaluations), [&](const auto& it) {
    const long k = it.iteration + 1;
    if (verbose && (k == 1 || k == 10 || k == 100 || k % 500 == 0)) {
      std::printf("%10ld %12ld %14.6f %14.6f %12.6f\n", k, it.evaluations, it.gains.a, true_loss(it.point, target),
                  (it.point - target).norm());
    }
  });
  if (verbose) {
    std::printf("status %s after %ld iterations, %ld evaluations; last measured loss %.4f\n",
                leeway::to_string(result.status), result.iterations, result.evaluations, result.last_loss);
    std::printf("x = (%.4f, %.4f, %.4f, %.4f), x* = (%.2f, %.2f, %.2f, %.2f)\n\n", result.x(0), result.x(1),
                result.x(2), result.x(3), target(0), target(1), target(2), target(3));
  }
  return (result.x - target).norm();
}

// One online run; returns |x - x*| at the end, or NaN when the optimizer refused its settings.
double drifting(const Settings& s, std::uint64_t seed, bool verbose) {
  leeway::Pcg32 noise(seed + 1000u);
  const Vec4 target(0.5, -1.0, 2.0, 0.25);
  leeway::Spsa<double, 4>::Params q;
  q.seed = seed;
  q.gains.mode = leeway::GainMode::constant;
  q.gains.a = s.online_a;
  q.gains.c = s.online_c;
  leeway::Spsa<double, 4> tracker(q);
  if (tracker.reset(Vec4::Zero()) != leeway::Status::ok) return std::nan("");
  Vec4 moving = target;
  if (verbose) {
    std::printf("drifting (online), seed %llu: ask()/tell() at 10 Hz for %ld steps, optimum drifting 0.02 per second, "
                "constant gains a %g, c %g, noise sd %g\n",
                static_cast<unsigned long long>(seed), s.steps, s.online_a, s.online_c, s.noise_sd);
    std::printf("%8s %10s %12s %12s\n", "time s", "steps", "x*_0", "|x - x*|");
  }
  for (long t = 0; t <= s.steps; ++t) {
    moving(0) = target(0) + 0.02 * 0.1 * static_cast<double>(t);
    const Vec4& fly = tracker.ask();  // the setting applied for this control period
    const double y = true_loss(fly, moving) + leeway::normal(noise, 0.0, s.noise_sd);  // measured a period later
    const leeway::Status st = tracker.tell(y);
    if (st != leeway::Status::ok && verbose) std::printf("  measurement refused: %s\n", leeway::to_string(st));
    if (verbose && (t % 500 == 0 || t == s.steps)) {
      std::printf("%8.1f %10ld %12.4f %12.4f\n", 0.1 * static_cast<double>(t), tracker.iteration(), moving(0),
                  (tracker.x() - moving).norm());
    }
  }
  if (verbose) std::printf("\n");
  return (tracker.x() - moving).norm();
}
}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kTool = "spsa_minimize";
  CLI::App app{"leeway::Spsa on a noisy loss: offline minimize() and online ask()/tell() (docs/tools.md)"};
  Settings s;
  std::vector<std::string> problems{"quadratic", "drifting"};
  int seeds = 1;
  std::uint64_t first_seed = 1;
  cli::add_names(app, "--problem", problems, {"quadratic", "drifting"},
                 "problems: quadratic (offline, decaying gains), drifting (online, constant gains)");
  cli::add_seeds(app, seeds);
  cli::add_first_seed(app, first_seed);
  auto positive = [&](const std::string& flag, double& v, const std::string& what) {
    app.add_option(flag, v, what + ", > 0 (default: " + leeway::loop::format_general(v, 6) + ")")
        ->type_name("X")
        ->check(cli::positive_number());
  };
  app.add_option("--evaluations", s.evaluations, "quadratic: budget of loss measurements, >= 2 (default: 4000)")
      ->type_name("N")
      ->check(CLI::Range(2l, 100000000l));
  app.add_option("--steps", s.steps, "drifting: control periods of 0.1 s, >= 1 (default: 3000)")
      ->type_name("N")
      ->check(CLI::Range(1l, 100000000l));
  positive("--gain-a", s.a, "quadratic: step gain numerator a");
  positive("--gain-c", s.c, "quadratic: perturbation size numerator c");
  app.add_option("--gain-A", s.stability,
                 "quadratic: stability constant A >= 0 (default: automatic, 10% of the iterations)")
      ->type_name("X")
      ->check(cli::non_negative_number());
  app.add_option("--alpha", s.alpha, "quadratic: step-gain decay, 0..2 (default: 0.602)")
      ->type_name("X")
      ->check(cli::number_in(0.0, 2.0));
  app.add_option("--gamma", s.gamma, "quadratic: perturbation decay, 0..2 (default: 0.101)")
      ->type_name("X")
      ->check(cli::number_in(0.0, 2.0));
  positive("--online-gain-a", s.online_a, "drifting: constant step gain a");
  positive("--online-gain-c", s.online_c, "drifting: constant perturbation size c");
  app.add_option("--noise-sd", s.noise_sd, "standard deviation of the measurement noise, >= 0 (default: 0.05)")
      ->type_name("X")
      ->check(cli::non_negative_number());
  if (const int rc = cli::parse(app, argc, argv, kTool); rc >= 0) return rc;
  if (s.c > 1e6 || s.online_c > 1e6) {
    std::fprintf(stderr, "%s: --gain-c and --online-gain-c must be at most 1e6 (see %s --help)\n", kTool, kTool);
    return cli::kUsageError;
  }

  for (const auto& problem : problems) {
    std::vector<double> final_distance;
    for (int k = 0; k < seeds; ++k) {
      const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(k);
      final_distance.push_back(problem == "quadratic" ? quadratic(s, seed, k == 0) : drifting(s, seed, k == 0));
    }
    if (seeds > 1) {
      std::printf("%s: final |x - x*| per seed\n%10s %12s\n", problem.c_str(), "seed", "|x - x*|");
      double sum = 0;
      for (int k = 0; k < seeds; ++k) {
        std::printf("%10llu %12.6f\n", static_cast<unsigned long long>(first_seed) + static_cast<unsigned long long>(k),
                    final_distance[static_cast<std::size_t>(k)]);
        sum += final_distance[static_cast<std::size_t>(k)];
      }
      std::printf("%10s %12.6f\n\n", "mean", sum / seeds);
    }
  }
  return 0;
}
