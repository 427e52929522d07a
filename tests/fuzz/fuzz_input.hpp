// Shared by the libFuzzer harnesses of tests/fuzz: decodes the fuzzer's bytes into inputs
// (finite values of a physical scale, special and extreme values, raw bit patterns) and checks
// the invariants every harness asserts. A failed check prints where and why, then aborts, which
// libFuzzer reports as a crash and saves the input (see tests/fuzz/README section in the note).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <Eigen/Core>

#include "leeway/core/status.hpp"

namespace leeway::fuzz {

[[noreturn]] inline void fail(const char* what, const char* file, int line) {
  std::fprintf(stderr, "\nFUZZ CHECK FAILED: %s (%s:%d)\n", what, file, line);
  std::fflush(stderr);
  std::abort();
}

/// Aborts with the failed condition when `cond` is false.
#define LEEWAY_FUZZ_CHECK(cond)                                   \
  do {                                                            \
    if (!(cond)) ::leeway::fuzz::fail(#cond, __FILE__, __LINE__); \
  } while (false)

/// Reads typed values from the fuzzer's bytes; once the bytes run out every read returns 0
/// (and done() turns true), so a harness loop `while (!in.done())` always ends.
class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {}

  bool done() const noexcept { return pos_ >= size_; }

  std::uint8_t byte() noexcept { return pos_ < size_ ? data_[pos_++] : std::uint8_t{0}; }

  /// An integer in [lo, hi] (one byte; lo <= hi, hi - lo < 256).
  int range(int lo, int hi) noexcept { return lo + static_cast<int>(byte() % static_cast<unsigned>(hi - lo + 1)); }

  bool boolean() noexcept { return (byte() & 1u) != 0; }

  /// A value of typical magnitude `scale` most of the time, else a special or extreme value
  /// or an arbitrary bit pattern. One selector byte:
  ///   0-159   a 16-bit fraction of [-scale, scale] (two more bytes),
  ///   160-223 a special value (zero, signed zero, tiny, denormal, huge, max, inf, NaN, ...),
  ///   224-255 the raw bits of a Scalar (sizeof(Scalar) more bytes).
  template <class Scalar>
  Scalar scalar(Scalar scale = Scalar(1)) noexcept {
    const std::uint8_t sel = byte();
    if (sel < 160) {
      const auto hi = static_cast<std::uint16_t>(byte());
      const auto lo = static_cast<std::uint16_t>(byte());
      const auto raw = static_cast<std::int16_t>(static_cast<std::uint16_t>((hi << 8) | lo));
      return scale * static_cast<Scalar>(raw) / Scalar(32768);
    }
    if (sel < 224) return special<Scalar>(sel - 160, scale);
    Scalar v;
    unsigned char bytes[sizeof(Scalar)];
    for (unsigned char& b : bytes) b = byte();
    std::memcpy(&v, bytes, sizeof(Scalar));
    return v;
  }

  /// As scalar(), but a non-negative magnitude: |scalar(scale)| (NaN stays NaN).
  template <class Scalar>
  Scalar magnitude(Scalar scale = Scalar(1)) noexcept {
    const Scalar v = scalar<Scalar>(scale);
    return v < Scalar(0) ? -v : v;
  }

  /// A fixed-size Eigen matrix or vector, element by element.
  template <class Matrix>
  Matrix matrix(typename Matrix::Scalar scale = 1) noexcept {
    Matrix m;
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = scalar<typename Matrix::Scalar>(scale);
    return m;
  }

 private:
  template <class Scalar>
  static Scalar special(int i, Scalar scale) noexcept {
    using L = std::numeric_limits<Scalar>;
    switch (i % 32) {
      case 0: return Scalar(0);
      case 1: return -Scalar(0);
      case 2: return Scalar(1);
      case 3: return Scalar(-1);
      case 4: return scale;
      case 5: return -scale;
      case 6: return L::quiet_NaN();
      case 7: return L::infinity();
      case 8: return -L::infinity();
      case 9: return L::max();
      case 10: return L::lowest();
      case 11: return L::min();           // smallest normal
      case 12: return L::denorm_min();    // smallest subnormal
      case 13: return -L::denorm_min();
      case 14: return L::epsilon();
      case 15: return Scalar(1e-6f);
      case 16: return Scalar(-1e-6f);
      case 17: return Scalar(1e-3f);
      case 18: return Scalar(1e6f);
      case 19: return Scalar(-1e6f);
      case 20: return Scalar(1e15f);
      case 21: return Scalar(-1e15f);
      case 22: return Scalar(1e30f);
      case 23: return Scalar(-1e30f);
      case 24: return Scalar(3.14159265358979f);
      case 25: return Scalar(-3.14159265358979f);
      case 26: return Scalar(1.57079632679490f);
      case 27: return Scalar(6.28318530717959f);
      case 28: return Scalar(1e3f) * scale;
      case 29: return -Scalar(1e3f) * scale;
      case 30: return std::sqrt(L::max());
      default: return Scalar(1e-3f) * scale;
    }
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_{0};
};

/// set_params with the check every harness makes: accepted exactly when p.valid().
template <class Block, class Params>
Status set_params_checked(Block& b, const Params& p) {
  const Status st = b.set_params(p);
  LEEWAY_FUZZ_CHECK((st == Status::ok) == p.valid());
  return st;
}

/// True when every coefficient is finite.
template <class Derived>
bool finite(const Eigen::DenseBase<Derived>& m) noexcept {
  return m.derived().array().isFinite().all();
}

/// The covariance invariant: finite, exactly symmetric, diagonal >= 0.
template <class Derived>
bool covariance_ok(const Eigen::MatrixBase<Derived>& p) noexcept {
  if (!finite(p)) return false;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    if (!(p(i, i) >= 0)) return false;
    for (Eigen::Index j = 0; j < i; ++j)
      if (!(p(i, j) == p(j, i))) return false;
  }
  return true;
}

/// Bitwise equality of two fixed-size matrices (a rejected update must leave the state exactly
/// as it was, and NaN == NaN here).
template <class A, class B>
bool same_bits(const Eigen::DenseBase<A>& a, const Eigen::DenseBase<B>& b) noexcept {
  using S = typename A::Scalar;
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const S x = a.derived().coeff(i, j), y = b.derived().coeff(i, j);
      if (std::memcmp(&x, &y, sizeof(S)) != 0) return false;
    }
  return true;
}

template <class S>
bool same_bits(S a, S b) noexcept {
  return std::memcmp(&a, &b, sizeof(S)) == 0;
}

}  // namespace leeway::fuzz

/// Defines the libFuzzer entry point of a harness whose `template <class S> void run(Input&)`
/// runs one Scalar: the first byte picks float (odd) or double (even), the rest is run's.
#define LEEWAY_FUZZ_FLOAT_AND_DOUBLE(run)                                              \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    ::leeway::fuzz::Input in(data, size);                                              \
    if (in.boolean()) {                                                                \
      run<float>(in);                                                                  \
    } else {                                                                           \
      run<double>(in);                                                                 \
    }                                                                                  \
    return 0;                                                                          \
  }
