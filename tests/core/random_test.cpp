// PCG32 against its reference outputs, seeding, and the moments of each distribution.
#include <cmath>
#include <cstdint>
#include <random>

#include <catch2/catch.hpp>

#include "leeway/core/random.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;


TEST_CASE("PCG32 reproduces the reference sequence", "[random]") {
  // pcg32_srandom_r(&rng, 42u, 54u) in the PCG reference implementation (pcg32-demo).
  Pcg32 g(42u, 54u);
  CHECK(g() == 0xa15c02b7u);
  CHECK(g() == 0x7b47f409u);
  CHECK(g() == 0xba1d3330u);
  CHECK(g() == 0x83d2f293u);
  CHECK(g() == 0xbfa4784bu);
  CHECK(g() == 0xcbed606eu);
}

TEST_CASE("SplitMix64 reproduces the reference sequence", "[random]") {
  // Reference outputs of splitmix64.c (Vigna) for seed 1234567.
  SplitMix64 s(1234567u);
  CHECK(s.next() == 6457827717110365317ull);
  CHECK(s.next() == 3203168211198807973ull);
  CHECK(s.next() == 9817491932198370423ull);
}

TEST_CASE("PCG32 is a UniformRandomBitGenerator usable by the standard library", "[random]") {
  static_assert(std::is_same_v<Pcg32::result_type, std::uint32_t>);
  static_assert(Pcg32::min() == 0u && Pcg32::max() == 0xffffffffu);
  Pcg32 g(7u);
  std::uniform_int_distribution<int> d(1, 6);
  for (int i = 0; i < 100; ++i) {
    const int v = d(g);
    REQUIRE(v >= 1);
    REQUIRE(v <= 6);
  }
}

TEST_CASE("seeding: same seed same stream, different seeds differ", "[random]") {
  Pcg32 a(99u), b(99u), c(100u);
  CHECK(a == b);
  CHECK(a != c);
  int equal = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto va = a(), vb = b(), vc = c();
    REQUIRE(va == vb);
    equal += (va == vc) ? 1 : 0;
  }
  CHECK(equal < 3);
  REQUIRE_NO_ALLOCATION({
    Pcg32 d(5u);
    (void)d();
  });
}

namespace {
struct Moments {
  double mean = 0, var = 0, skew = 0, kurt = 0;
};
template <class F>
Moments moments(F draw, int n) {
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  std::vector<double> x(static_cast<std::size_t>(n));
  for (auto& v : x) {
    v = draw();
    s1 += v;
  }
  const double m = s1 / n;
  for (const double v : x) {
    const double d = v - m;
    s2 += d * d;
    s3 += d * d * d;
    s4 += d * d * d * d;
  }
  Moments r;
  r.mean = m;
  r.var = s2 / (n - 1);
  r.skew = (s3 / n) / std::pow(s2 / n, 1.5);
  r.kurt = (s4 / n) / ((s2 / n) * (s2 / n));
  return r;
}
}  // namespace

// n = 200000 draws: the standard error of the mean of a unit-variance variable is 0.0022, of the
// variance about 0.0032 (normal) or less; bounds below are 5 standard errors.
TEMPLATE_TEST_CASE("uniform draws: range and moments", "[random]", float, double) {
  using S = TestType;
  Pcg32 g(11u);
  S lo = S(1), hi = S(0);
  const auto m = moments(
      [&] {
        const S u = uniform01<S>(g);
        lo = std::min(lo, u);
        hi = std::max(hi, u);
        return static_cast<double>(u);
      },
      200000);
  CHECK(lo >= S(0));
  CHECK(hi < S(1));
  // U(0,1): mean 1/2 (se 0.00065), variance 1/12 (se 0.00019), skew 0, kurtosis 1.8.
  CHECK(m.mean == Approx(0.5).margin(5 * 0.00065));
  CHECK(m.var == Approx(1.0 / 12).margin(5 * 0.00019));
  CHECK(m.skew == Approx(0.0).margin(0.03));
  CHECK(m.kurt == Approx(1.8).margin(0.02));
  Pcg32 g2(12u);
  for (int i = 0; i < 10000; ++i) {
    const S v = uniform(g2, S(-3), S(5));
    REQUIRE(v >= S(-3));
    REQUIRE(v < S(5));
  }
}

TEMPLATE_TEST_CASE("Rademacher draws: exactly +-1, mean 0, variance 1", "[random]", float, double) {
  using S = TestType;
  Pcg32 g(13u);
  int plus = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const S r = rademacher<S>(g);
    REQUIRE((r == S(1) || r == S(-1)));
    plus += (r > S(0)) ? 1 : 0;
  }
  // Binomial(n, 1/2): sd sqrt(n)/2 = 224; 5 sd = 1118.
  CHECK(std::abs(plus - n / 2) < 1118);
  // Consecutive draws are not correlated: the product of neighbours averages to 0.
  Pcg32 h(14u);
  double prod = 0;
  S prev = rademacher<S>(h);
  for (int i = 0; i < n; ++i) {
    const S cur = rademacher<S>(h);
    prod += static_cast<double>(prev * cur);
    prev = cur;
  }
  CHECK(std::abs(prod / n) < 5.0 / std::sqrt(double(n)));
}

TEMPLATE_TEST_CASE("normal draws: moments of N(0,1) and of N(mu, sigma^2)", "[random]", float, double) {
  using S = TestType;
  Pcg32 g(15u);
  const auto m = moments([&] { return static_cast<double>(normal<S>(g)); }, 200000);
  // N(0,1): se(mean) 0.0022, se(var) 0.0032, se(skew) 0.0055, se(kurtosis) 0.011.
  CHECK(m.mean == Approx(0.0).margin(5 * 0.0022));
  CHECK(m.var == Approx(1.0).margin(5 * 0.0032));
  CHECK(m.skew == Approx(0.0).margin(5 * 0.0055));
  CHECK(m.kurt == Approx(3.0).margin(5 * 0.011));
  // Tail mass beyond 2 sigma is 4.55%; binomial se at n = 200000 is 0.047%.
  Pcg32 t(16u);
  int tail = 0;
  for (int i = 0; i < 200000; ++i) tail += (std::abs(normal<S>(t)) > S(2)) ? 1 : 0;
  CHECK(tail / 200000.0 == Approx(0.0455).margin(5 * 0.00047));
  Pcg32 g2(17u);
  const auto m2 = moments([&] { return static_cast<double>(normal(g2, S(3), S(0.5))); }, 200000);
  CHECK(m2.mean == Approx(3.0).margin(5 * 0.0011));
  CHECK(m2.var == Approx(0.25).margin(5 * 0.0008));
}

TEMPLATE_TEST_CASE("draws are deterministic for a seed", "[random]", float, double) {
  using S = TestType;
  Pcg32 a(21u), b(21u);
  for (int i = 0; i < 1000; ++i) {
    REQUIRE(normal<S>(a) == normal<S>(b));
    REQUIRE(uniform01<S>(a) == uniform01<S>(b));
  }
}
