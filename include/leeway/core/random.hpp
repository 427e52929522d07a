// Random numbers that need no heap and give the same sequence on every platform: PCG32
// (O'Neill 2014, "PCG: a family of simple fast space-efficient statistically good algorithms
// for random number generation", pcg32 = XSH-RR 64/32) seeded through SplitMix64 (Steele,
// Lea, Flood 2014), and Rademacher, uniform and normal draws written here, independent of
// the standard library's distributions (those differ between libstdc++ versions and targets).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "leeway/core/scalar.hpp"

namespace leeway {

/// SplitMix64: a 64-bit generator used to expand one seed into well-mixed generator states.
class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}

  /// Next 64-bit output.
  constexpr std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

/// PCG32 (XSH-RR): 64-bit state, 32-bit output, 2^63 selectable streams. Satisfies
/// UniformRandomBitGenerator.
class Pcg32 {
 public:
  using result_type = std::uint32_t;

  /// The reference seeding of pcg32_srandom_r(initstate, initseq).
  constexpr Pcg32(std::uint64_t initstate, std::uint64_t initseq) noexcept
      : state_(0u), inc_((initseq << 1u) | 1u) {
    (void)step();
    state_ += initstate;
    (void)step();
  }

  /// One seed expanded by SplitMix64 into a state and a stream: nearby seeds give unrelated
  /// sequences.
  explicit constexpr Pcg32(std::uint64_t seed = 0u) noexcept : Pcg32(from_seed(seed)) {}

  static constexpr result_type min() noexcept { return 0u; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  /// Next 32-bit output.
  constexpr result_type operator()() noexcept { return step(); }

  friend constexpr bool operator==(const Pcg32& a, const Pcg32& b) noexcept {
    return a.state_ == b.state_ && a.inc_ == b.inc_;
  }
  friend constexpr bool operator!=(const Pcg32& a, const Pcg32& b) noexcept { return !(a == b); }

 private:
  static constexpr Pcg32 from_seed(std::uint64_t seed) noexcept {
    SplitMix64 sm(seed);
    const std::uint64_t initstate = sm.next();
    const std::uint64_t initseq = sm.next();
    return Pcg32(initstate, initseq);
  }

  constexpr result_type step() noexcept {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((0u - rot) & 31u));
  }

  std::uint64_t state_;
  std::uint64_t inc_;
};

/// Uniform draw in [0, 1): 24 random bits for float, 53 (two draws) for double.
template <class Scalar, class Gen>
inline Scalar uniform01(Gen& gen) noexcept {
  static_assert(std::is_floating_point_v<Scalar>, "uniform01 needs a floating-point Scalar");
  if constexpr (std::numeric_limits<Scalar>::digits <= 24) {
    const auto bits = static_cast<std::uint32_t>(gen()) >> 8u;
    return static_cast<Scalar>(bits) * Scalar(5.9604644775390625e-8f);  // 2^-24
  } else {
    const std::uint64_t hi = static_cast<std::uint32_t>(gen()) >> 5u;  // 27 bits
    const std::uint64_t lo = static_cast<std::uint32_t>(gen()) >> 6u;  // 26 bits
    return static_cast<Scalar>((hi << 26u) | lo) * Scalar(1.1102230246251565404e-16L);  // 2^-53
  }
}

/// Uniform draw in [lo, hi).
template <class Scalar, class Gen>
inline Scalar uniform(Gen& gen, Scalar lo, Scalar hi) noexcept {
  return lo + (hi - lo) * uniform01<Scalar>(gen);
}

/// Rademacher draw: -1 or +1 with probability 1/2 each (the top bit of one draw).
template <class Scalar, class Gen>
inline Scalar rademacher(Gen& gen) noexcept {
  return (static_cast<std::uint32_t>(gen()) & 0x80000000u) ? Scalar(1) : Scalar(-1);
}

/// Standard normal draw N(0, 1) by Marsaglia's polar method (one value per call; the second
/// value of the pair is discarded so that the draw needs no state beyond the generator).
template <class Scalar, class Gen>
inline Scalar normal(Gen& gen) noexcept {
  for (;;) {
    const Scalar u = Scalar(2) * uniform01<Scalar>(gen) - Scalar(1);
    const Scalar v = Scalar(2) * uniform01<Scalar>(gen) - Scalar(1);
    const Scalar s = u * u + v * v;
    if (s < Scalar(1) && s > Scalar(0)) {
      return u * std::sqrt(Scalar(-2) * std::log(s) / s);
    }
  }
}

/// Normal draw N(mean, sigma^2).
template <class Scalar, class Gen>
inline Scalar normal(Gen& gen, Scalar mean, Scalar sigma) noexcept {
  return mean + sigma * normal<Scalar>(gen);
}

}  // namespace leeway
