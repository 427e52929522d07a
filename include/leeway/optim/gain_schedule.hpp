// SPSA gain sequences: the step gain a_k and the perturbation size c_k of iteration k.
// Spall, "Implementation of the simultaneous perturbation algorithm for stochastic
// optimization", IEEE Trans. Aerospace and Electronic Systems 34(3), 1998: a_k = a/(k+1+A)^alpha,
// c_k = c/(k+1)^gamma, alpha = 0.602, gamma = 0.101, A about 10% of the planned iterations.
// k counts accepted iterations from 0. A schedule is a policy of leeway::Spsa: any type with a
// nested Params (with valid()), a constructor from it, plan(iterations) and at(k) will do
// (Spsa asks for k = 0, 1, 2, ... in order, and again from 0 after plan()).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "leeway/core/scalar.hpp"

namespace leeway {

/// The two gains of one SPSA iteration.
template <class Scalar>
struct SpsaGains {
  Scalar a;  ///< step gain a_k (the iterate moves by -a_k g_k)
  Scalar c;  ///< perturbation size c_k (points measured at x +- c_k Delta)
};

/// How GainSchedule turns its parameters into a_k and c_k.
enum class GainMode : std::uint8_t {
  decaying,  ///< a_k = a/(k+1+A)^alpha, c_k = c/(k+1)^gamma (converges to a fixed optimum)
  constant,  ///< a_k = a, c_k = c for every k (tracks a drifting optimum; the firmware mode)
};

/// The default gain schedule: Spall's decaying power sequences, or constant gains.
template <class Scalar>
class GainSchedule {
 public:
  struct Params {
    GainMode mode = GainMode::decaying;
    /// a: step gain numerator. 0.16 and c = 0.3 are the defaults of mlpack/ensmallen's SPSA;
    /// there is no universal value: scale a so that the first steps have a sensible size.
    Scalar a = Scalar(0.16);
    /// c: perturbation size numerator; Spall 1998 suggests about the standard deviation of
    /// the loss noise (at least a small positive value when the loss is exact).
    Scalar c = Scalar(0.3);
    /// A: stability constant. Negative means automatic: 10% of the planned iterations (Spall
    /// 1998), or 0 when no plan is given.
    Scalar stability = Scalar(-1);
    /// alpha: step-gain decay, 0.602 (Spall 1998; 1 is the asymptotically optimal value).
    Scalar alpha = Scalar(0.602);
    /// gamma: perturbation decay, 0.101 (Spall 1998; 1/6 is the asymptotically optimal value).
    Scalar gamma = Scalar(0.101);

    /// a, c > 0; alpha, gamma in [0, 2]; A finite (any negative value means automatic).
    /// c at most 1e6: with a perturbation scale of at most 1e6 (Spsa::Params) no query point
    /// theta +- c_k s Delta can overflow, whatever the finite iterate (found by fuzz_spsa).
    bool valid() const noexcept {
      return all_finite(a, c, stability, alpha, gamma) && a > Scalar(0) && c > Scalar(0) && c <= Scalar(1e6f) &&
             alpha >= Scalar(0) && alpha <= Scalar(2) && gamma >= Scalar(0) && gamma <= Scalar(2);
    }
  };

  explicit GainSchedule(const Params& p = Params()) noexcept : p_(p) { plan(0); }

  /// Fixes the automatic A from the number of iterations the run plans (0: unknown).
  void plan(long iterations) noexcept {
    big_a_ = p_.stability >= Scalar(0)
                 ? p_.stability
                 : Scalar(0.1) * static_cast<Scalar>(iterations > 0 ? iterations : 0);
    last_k_ = -1;
  }

  /// The gains of iteration k (k >= 0), as the optimizer asks for them: k = 0, 1, 2, ... For
  /// consecutive k the decaying gains are carried forward, a_k = a_{k-1} (1 - 1/(k+1+A))^alpha
  /// and c_k = c_{k-1} (1 - 1/(k+1))^gamma, each factor by a series once its base is at least
  /// 64, with enough terms to be exact to rounding, and re-anchored
  /// on exact() every 64 iterations: no pow call in 63 of 64 iterations, and a relative
  /// difference from exact(k) of at most 63 roundings (below 1e-5 in float, 2e-14 in double).
  SpsaGains<Scalar> at(long k) noexcept {
    if (p_.mode == GainMode::constant) return {p_.a, p_.c};
    const Scalar k1 = static_cast<Scalar>(k + 1);
    if (k == last_k_ + 1 && (k & 63) != 0 && k1 >= series_from) {
      last_.a *= power_of_one_minus(Scalar(1) / (k1 + big_a_), p_.alpha);
      last_.c *= power_of_one_minus(Scalar(1) / k1, p_.gamma);
    } else {
      last_ = exact(k);
    }
    last_k_ = k;
    return last_;
  }

  /// a_k and c_k straight from the formulas (two pow calls).
  SpsaGains<Scalar> exact(long k) const noexcept {
    if (p_.mode == GainMode::constant) return {p_.a, p_.c};
    const Scalar k1 = static_cast<Scalar>(k + 1);
    return {p_.a / std::pow(k1 + big_a_, p_.alpha), p_.c / std::pow(k1, p_.gamma)};
  }

  /// Replaces a, c and A (gain calibration; a negative A stays automatic).
  void set_gains(Scalar a, Scalar c, Scalar stability) noexcept {
    p_.a = a;
    p_.c = c;
    p_.stability = stability;
    plan(0);
  }

  /// The stability constant A in use (after plan()).
  Scalar stability() const noexcept { return big_a_; }
  const Params& params() const noexcept { return p_; }

 private:
  // Smallest base 1/t for the series (t <= 1/64).
  static constexpr Scalar series_from = Scalar(64);

  // (1 - t)^e = exp(e log(1 - t)) by the series of log and exp, t <= 1/64, |e| <= 2, with
  // enough terms that the truncation is below half an ulp: float 4 + 4 terms (t^5/5 ~ 2e-10),
  // double 9 + 8 (t^10/10 ~ 1e-19, z^9/9! ~ 1e-19 for |z| <= 1/32).
  static Scalar power_of_one_minus(Scalar t, Scalar e) noexcept {
    if constexpr (std::numeric_limits<Scalar>::digits <= 24) {
      const Scalar l = -t * (Scalar(1) + t * (Scalar(0.5) + t * (Scalar(1) / Scalar(3) + t * Scalar(0.25))));
      const Scalar z = e * l;
      return Scalar(1) +
             z * (Scalar(1) + z * (Scalar(0.5) + z * (Scalar(1) / Scalar(6) + z * (Scalar(1) / Scalar(24)))));
    } else {
      // log(1 - t) = -t (1 + t/2 + ... + t^8/9); exp(z) = sum z^n/n!, n <= 8 (Horner).
      const Scalar l = Scalar(1) +
                       t * (Scalar(0.5L) +
                            t * (Scalar(1.0L / 3) +
                                 t * (Scalar(0.25L) +
                                      t * (Scalar(0.2L) +
                                           t * (Scalar(1.0L / 6) +
                                                t * (Scalar(1.0L / 7) + t * (Scalar(0.125L) + t * Scalar(1.0L / 9))))))));
      const Scalar z = -e * t * l;
      return Scalar(1) +
             z * (Scalar(1) +
                  z * (Scalar(0.5L) +
                       z * (Scalar(1.0L / 6) +
                            z * (Scalar(1.0L / 24) +
                                 z * (Scalar(1.0L / 120) +
                                      z * (Scalar(1.0L / 720) + z * (Scalar(1.0L / 5040) + z * Scalar(1.0L / 40320))))))));
    }
  }

  Params p_;
  Scalar big_a_ = Scalar(0);
  SpsaGains<Scalar> last_{Scalar(0), Scalar(0)};
  long last_k_ = -1;
};

/// Constant gains a_k = a, c_k = c as a schedule of their own: the same gains as
/// GainSchedule in GainMode::constant, without the decaying branch, so a firmware that only
/// tracks (the SPSA wind tracker) does not link the power function (about 2 KB of float libm
/// on a Cortex-M4F). Not calibratable (Spsa::calibrate needs GainSchedule).
template <class Scalar>
class ConstantGains {
 public:
  struct Params {
    Scalar a = Scalar(0.16);  ///< step gain (as GainSchedule::Params::a)
    Scalar c = Scalar(0.3);   ///< perturbation size (as GainSchedule::Params::c; at most 1e6)
    /// a, c > 0 and finite, c at most 1e6 (GainSchedule's ranges).
    bool valid() const noexcept {
      return all_finite(a, c) && a > Scalar(0) && c > Scalar(0) && c <= Scalar(1e6f);
    }
  };

  explicit ConstantGains(const Params& p = Params()) noexcept : p_(p) {}

  /// Nothing to plan: the gains do not depend on the run's length.
  void plan(long /*iterations*/) noexcept {}
  /// The gains of iteration k: always (a, c).
  SpsaGains<Scalar> at(long /*k*/) const noexcept { return {p_.a, p_.c}; }
  /// As at(k).
  SpsaGains<Scalar> exact(long /*k*/) const noexcept { return {p_.a, p_.c}; }
  /// No stability constant: 0.
  Scalar stability() const noexcept { return Scalar(0); }
  const Params& params() const noexcept { return p_; }

 private:
  Params p_;
};

}  // namespace leeway
