// Dryden turbulence (MIL-F-8785C low altitude): the scale formulas, and over a long sample the
// standard deviations (within 5%) and correlation lengths (within 10%) of all three axes.
#include <cmath>
#include <cstdlib>
#include <vector>

#include <catch2/catch.hpp>

#include "leeway/sim/dryden.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;
using sim::DrydenTurbulence;
using sim::Turbulence;

namespace {

bool long_mode() {
  const char* s = std::getenv("LEEWAY_LONG_TESTS");
  return s != nullptr && s[0] == '1';
}

// Sample autocorrelation of x (mean removed) at lag k.
double acf(const std::vector<double>& x, double mean, double var, std::size_t k) {
  double s = 0;
  const std::size_t n = x.size() - k;
  for (std::size_t i = 0; i < n; ++i) s += (x[i] - mean) * (x[i + k] - mean);
  return s / double(n) / var;
}

// The distance at which the sample autocorrelation first falls to `target` (linear
// interpolation between lags spaced `spacing` metres apart).
double crossing(const std::vector<double>& x, double spacing, double target) {
  double mean = 0, var = 0;
  for (double v : x) mean += v;
  mean /= double(x.size());
  for (double v : x) var += (v - mean) * (v - mean);
  var /= double(x.size());
  double prev = 1.0;
  for (std::size_t k = 1; k < x.size() / 10; ++k) {
    const double r = acf(x, mean, var, k);
    if (r <= target) return spacing * (double(k - 1) + (prev - target) / (prev - r));
    prev = r;
  }
  return -1;
}

double stddev(const std::vector<double>& x) {
  double mean = 0, var = 0;
  for (double v : x) mean += v;
  mean /= double(x.size());
  for (double v : x) var += (v - mean) * (v - mean);
  return std::sqrt(var / double(x.size()));
}

}  // namespace

TEST_CASE("Dryden low-altitude scales follow MIL-F-8785C", "[sim][dryden]") {
  for (const double h_ft : {10.0, 100.0, 300.0, 1000.0}) {
    const double w20 = 30 * 0.5144444;  // moderate
    const auto s = DrydenTurbulence<double>::scales(w20, h_ft * 0.3048);
    const double x = 0.177 + 0.000823 * h_ft;
    CHECK(s.length_w == Approx(h_ft * 0.3048).epsilon(1e-6));
    CHECK(s.length_u == Approx(h_ft / std::pow(x, 1.2) * 0.3048).epsilon(1e-6));
    CHECK(s.length_v == s.length_u);
    CHECK(s.sigma_w == Approx(0.1 * w20).epsilon(1e-6));
    CHECK(s.sigma_u == Approx(0.1 * w20 / std::pow(x, 0.4)).epsilon(1e-6));
    CHECK(s.sigma_v == s.sigma_u);
  }
  // At 1000 ft the model is isotropic in intensity (x = 1).
  const auto top = DrydenTurbulence<double>::scales(10.0, 1000 * 0.3048);
  CHECK(top.sigma_u == Approx(top.sigma_w).epsilon(1e-3));
  // Outside 10-1000 ft the altitude is clamped.
  const auto low = DrydenTurbulence<double>::scales(10.0, 0.5);
  CHECK(low.length_w == Approx(10 * 0.3048).epsilon(1e-6));
  const auto high = DrydenTurbulence<double>::scales(10.0, 2000.0);
  CHECK(high.length_w == Approx(1000 * 0.3048).epsilon(1e-6));
  CHECK(DrydenTurbulence<double>::Params::of(Turbulence::light).w20 == Approx(15 * 0.5144444).epsilon(1e-6));
  CHECK(DrydenTurbulence<double>::Params::of(Turbulence::severe).w20 == Approx(45 * 0.5144444).epsilon(1e-6));
  CHECK(DrydenTurbulence<float>::Params::of(Turbulence::none).w20 == 0.0f);
}

// Statistics over a long flight. Moderate turbulence, h = 100 ft (L_u = L_v = 154 m, L_w = 30.5 m,
// sigma_u = sigma_v = 2.65 m/s, sigma_w = 1.54 m/s), V = 16 m/s, dt = 0.02 s (the plant rate),
// 12000 L_u of path per seed = 5.78 M steps, stored every 5th step (1.6 m apart). The expected
// scatter of a Gauss-Markov variance estimate is sqrt(2 L / length): 1.3% for sigma^2, 0.65%
// for sigma, so 5% is ~8 sigma. The crossing estimate of L scatters more: measured over seeds
// 1..10 in float and double (20 runs), rms 2.1% and max 5.1% for L_u, L_v, max 1.6% for L_w
// (and max 1.2% for the sigmas), so 10% is about 4.5 rms. Seeds frozen: 1, 2 (CI); 1..10
// (LEEWAY_LONG_TESTS=1). Every seed must pass.
TEMPLATE_TEST_CASE("Dryden turbulence has the specified sigmas and correlation lengths", "[sim][dryden]", float,
                   double) {
  using S = TestType;
  const int seeds = long_mode() ? 10 : 2;
  const double v = 16, h = 100 * 0.3048, dt = 0.02;
  const auto p = DrydenTurbulence<S>::Params::of(Turbulence::moderate);
  const auto sc = DrydenTurbulence<double>::scales(double(p.w20), h);
  const std::size_t steps = static_cast<std::size_t>(12000 * sc.length_u / (v * dt));
  const int decim = 5;
  for (int seed = 1; seed <= seeds; ++seed) {
    DrydenTurbulence<S> d;
    REQUIRE(d.configure(p) == Status::ok);
    Pcg32 gen(static_cast<std::uint64_t>(seed));
    d.reset(gen);
    std::vector<double> u, vv, w;
    u.reserve(steps / decim + 1);
    vv.reserve(steps / decim + 1);
    w.reserve(steps / decim + 1);
    Vector3<S> g;
    bool all_ok = true;
    // Course 0: u is north, v east, w down.
    for (std::size_t i = 0; i < steps; ++i) {
      all_ok &= d.step(S(v), S(h), S(0), S(dt), gen, g) == Status::ok;
      if (i % decim == 0) {
        u.push_back(double(g(0)));
        vv.push_back(double(g(1)));
        w.push_back(double(g(2)));
      }
    }
    REQUIRE(all_ok);
    const double spacing = v * dt * decim;
    const double su = stddev(u), sv = stddev(vv), sw = stddev(w);
    // u: rho(x) = exp(-x / L); v, w: rho(x) = (1 - x / (2 L)) exp(-x / L), = exp(-1) / 2 at x = L.
    const double lu = crossing(u, spacing, std::exp(-1.0));
    const double lv = crossing(vv, spacing, 0.5 * std::exp(-1.0));
    const double lw = crossing(w, spacing, 0.5 * std::exp(-1.0));
    INFO("seed " << seed << ": sigma u v w " << su << " " << sv << " " << sw << " (want " << sc.sigma_u << " "
                 << sc.sigma_v << " " << sc.sigma_w << "), L u v w " << lu << " " << lv << " " << lw << " (want "
                 << sc.length_u << " " << sc.length_v << " " << sc.length_w << ")");
    CHECK(su == Approx(sc.sigma_u).epsilon(0.05));
    CHECK(sv == Approx(sc.sigma_v).epsilon(0.05));
    CHECK(sw == Approx(sc.sigma_w).epsilon(0.05));
    CHECK(lu == Approx(sc.length_u).epsilon(0.10));
    CHECK(lv == Approx(sc.length_v).epsilon(0.10));
    CHECK(lw == Approx(sc.length_w).epsilon(0.10));
  }
}

TEMPLATE_TEST_CASE("Dryden statistics do not depend on the step (exact discretization)", "[sim][dryden]", float,
                   double) {
  using S = TestType;
  // The same path flown at 10 Hz and at 200 Hz: both give sigma_w within 5% (10000 L_w of path:
  // the scatter of sigma is about sqrt(L / (2 length)) = 0.7%, so 5% is 7 sigma).
  const auto p = DrydenTurbulence<S>::Params::of(Turbulence::light);
  const double v = 20, h = 50 * 0.3048;
  const auto sc = DrydenTurbulence<double>::scales(double(p.w20), h);
  for (const double dt : {0.1, 0.005}) {
    DrydenTurbulence<S> d;
    REQUIRE(d.configure(p) == Status::ok);
    Pcg32 gen(7u);
    d.reset(gen);
    const std::size_t n = static_cast<std::size_t>(10000 * sc.length_w / (v * dt));
    double s2 = 0;
    Vector3<S> g;
    bool all_ok = true;
    for (std::size_t i = 0; i < n; ++i) {
      all_ok &= d.step(S(v), S(h), S(0.3f), S(dt), gen, g) == Status::ok;
      s2 += double(g(2)) * double(g(2));
    }
    REQUIRE(all_ok);
    INFO("dt " << dt);
    CHECK(std::sqrt(s2 / double(n)) == Approx(sc.sigma_w).epsilon(0.05));
  }
}

TEMPLATE_TEST_CASE("Dryden rejects bad inputs, is seeded and allocation-free", "[sim][dryden]", float, double) {
  using S = TestType;
  DrydenTurbulence<S> a, b;
  REQUIRE(a.configure(DrydenTurbulence<S>::Params::of(Turbulence::severe)) == Status::ok);
  REQUIRE(b.configure(DrydenTurbulence<S>::Params::of(Turbulence::severe)) == Status::ok);
  Pcg32 ga(3u), gb(3u);
  a.reset(ga);
  b.reset(gb);
  Vector3<S> x, y;
  bool ok = true, same = true;
  REQUIRE_NO_ALLOCATION({
    for (int i = 0; i < 1000; ++i) {
      ok &= a.step(S(16), S(80), S(1), S(0.02f), ga, x) == Status::ok;
      ok &= b.step(S(16), S(80), S(1), S(0.02f), gb, y) == Status::ok;
      same &= x == y;
    }
  });
  CHECK(ok);
  CHECK(same);
  const Vector3<S> before = a.gust();
  const Pcg32 gen_before = ga;
  CHECK(a.step(S(0), S(80), S(1), S(0.02f), ga, x) == Status::rejected_out_of_range);
  CHECK(a.step(S(16), S(80), S(1), S(0), ga, x) == Status::rejected_bad_dt);
  CHECK(a.step(S(16), std::numeric_limits<S>::infinity(), S(1), S(0.02f), ga, x) == Status::rejected_non_finite);
  CHECK(a.gust() == before);
  CHECK(ga == gen_before);
  typename DrydenTurbulence<S>::Params bad;
  bad.w20 = S(-1);
  CHECK(a.configure(bad) == Status::invalid_params);
  // Off: no gust.
  DrydenTurbulence<S> off;
  Pcg32 g0(1u);
  REQUIRE(off.step(S(16), S(80), S(1), S(0.02f), g0, x) == Status::ok);
  CHECK(x == Vector3<S>::Zero());
}
