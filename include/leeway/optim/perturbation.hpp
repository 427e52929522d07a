// SPSA perturbation sources: the random direction Delta_k of each gradient estimate.
// Spall 1998 (IEEE TAES 34(3)): the components must be independent, symmetric about zero, with
// finite inverse moments E|Delta_i|^-2 (so no uniform or normal draws); Rademacher +-1 is the
// asymptotically optimal choice. A source is a policy of leeway::Spsa: a nested Params (with
// valid()), a constructor from it, reset(), draw(gen, delta), second_moment() = E[Delta_i^2]
// and the flag self_inverse (true when 1/Delta_i == Delta_i for every draw).
#pragma once

#include <cstdint>
#include <cstring>

#include "leeway/core/random.hpp"
#include "leeway/core/scalar.hpp"

namespace leeway {

/// Rademacher +-1 components, 32 signs from the bits of one 32-bit draw (bit j of draw m is the
/// sign of component 32 m + j; 1 means +1). Each 4 bits pick a row of a 16 x 4 table of
/// signs, copied as a block.
template <class Scalar, int N>
class RademacherPerturbation {
 public:
  struct Params {
    bool valid() const noexcept { return true; }
  };
  static constexpr bool self_inverse = true;

  explicit RademacherPerturbation(const Params& = Params()) noexcept {}
  void reset() noexcept {}
  static constexpr Scalar second_moment() noexcept { return Scalar(1); }

  template <class Gen>
  void draw(Gen& gen, Vector<Scalar, N>& delta) noexcept {
    Scalar* out = delta.data();
    for (int base = 0; base < N; base += 32) {
      const auto bits = static_cast<std::uint32_t>(gen());
      for (int q = 0; q < 8 && base + 4 * q < N; ++q) {
        const Row& row = signs_.rows[(bits >> static_cast<unsigned>(4 * q)) & 15u];
        const int at = base + 4 * q;
        if (at + 4 <= N) {
          std::memcpy(out + at, row.v, sizeof(row.v));
        } else {
          for (int j = 0; at + j < N; ++j) out[at + j] = row.v[j];
        }
      }
    }
  }

 private:
  struct Row {
    Scalar v[4];
  };
  struct Table {
    Row rows[16];
  };
  static constexpr Table make_table() noexcept {
    Table t{};
    for (unsigned n = 0; n < 16u; ++n) {
      for (unsigned j = 0; j < 4u; ++j) t.rows[n].v[j] = ((n >> j) & 1u) ? Scalar(1) : Scalar(-1);
    }
    return t;
  }
  static constexpr Table signs_ = make_table();
};

/// Segmented uniform components: |Delta_i| uniform on [lo, hi] (0 < lo <= hi), sign +-1 with
/// probability 1/2 (Spall 1998 names it among the valid alternatives to Rademacher).
template <class Scalar, int N>
class SegmentedUniformPerturbation {
 public:
  struct Params {
    Scalar lo = Scalar(0.5);  ///< smallest magnitude (> 0 keeps E|Delta|^-2 finite)
    Scalar hi = Scalar(1.5);  ///< largest magnitude
    bool valid() const noexcept { return all_finite(lo, hi) && lo > Scalar(0) && lo <= hi; }
  };
  static constexpr bool self_inverse = false;

  explicit SegmentedUniformPerturbation(const Params& p = Params()) noexcept : p_(p) {}
  void reset() noexcept {}
  /// E[Delta_i^2] = (hi^3 - lo^3) / (3 (hi - lo)) = (hi^2 + hi lo + lo^2) / 3.
  Scalar second_moment() const noexcept { return (p_.hi * p_.hi + p_.hi * p_.lo + p_.lo * p_.lo) / Scalar(3); }

  template <class Gen>
  void draw(Gen& gen, Vector<Scalar, N>& delta) noexcept {
    for (int base = 0; base < N; base += 32) {
      const auto bits = static_cast<std::uint32_t>(gen());
      const int m = N - base < 32 ? N - base : 32;
      for (int j = 0; j < m; ++j) {
        const Scalar mag = uniform<Scalar>(gen, p_.lo, p_.hi);
        delta(base + j) = ((bits >> static_cast<unsigned>(j)) & 1u) ? mag : -mag;
      }
    }
  }

 private:
  Params p_;
};

/// A fixed, caller-owned sequence of perturbations, repeated cyclically (for known-answer
/// tests and for replaying a recorded run). The array must outlive the source.
template <class Scalar, int N>
class FixedPerturbation {
 public:
  struct Params {
    const Vector<Scalar, N>* values = nullptr;  ///< first of `count` perturbations
    int count = 0;                              ///< number of perturbations in the sequence
    Scalar second_moment = Scalar(1);           ///< E[Delta_i^2] used by Granichin's form
    bool valid() const noexcept {
      if (values == nullptr || count <= 0 || !is_finite(second_moment) || !(second_moment > Scalar(0))) {
        return false;
      }
      for (int i = 0; i < count; ++i) {
        if (!is_finite(values[i]) || (values[i].array() == Scalar(0)).any()) return false;
      }
      return true;
    }
  };
  static constexpr bool self_inverse = false;

  explicit FixedPerturbation(const Params& p = Params()) noexcept : p_(p) {}
  void reset() noexcept { next_ = 0; }
  Scalar second_moment() const noexcept { return p_.second_moment; }

  template <class Gen>
  void draw(Gen&, Vector<Scalar, N>& delta) noexcept {
    if (p_.values == nullptr || p_.count <= 0) return;
    delta = p_.values[next_];
    next_ = next_ + 1 < p_.count ? next_ + 1 : 0;
  }

 private:
  Params p_;
  int next_ = 0;
};

}  // namespace leeway
