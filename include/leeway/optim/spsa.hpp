// leeway::Spsa: simultaneous perturbation stochastic approximation (Spall 1992, IEEE TAC 37(3);
// practical guide Spall 1998, IEEE TAES 34(3)), theta_{k+1} = Pi(theta_k - a_k g_k), with the
// two-measurement gradient g = (y+ - y-)/(2 c_k) Delta^-1, Spall's one-measurement form
// g = y+/c_k Delta^-1 (Automatica 33(1), 1997) and Granichin's randomized form g = y+ Delta/(c_k E
// Delta^2) (consistent under biased, non-random noise independent of Delta). One implementation:
// online ask()/tell() for firmware; minimize() is a loop over it. Pi projects on a box.
#pragma once

#include <cstdint>
#include <limits>

#include "leeway/core/random.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/optim/gain_schedule.hpp"
#include "leeway/optim/perturbation.hpp"

namespace leeway {

/// How one gradient estimate is formed from measurements at perturbed points.
enum class GradientForm : std::uint8_t {
  /// Basic SPSA, two measurements y+- = y(theta +- c Delta): g_i = (y+ - y-)/(2 c Delta_i).
  two_measurement,
  /// Spall 1997, one measurement y+ = y(theta + c Delta): g_i = y+/(c Delta_i).
  one_measurement,
  /// Granichin's randomized form, one measurement: g_i = y+ Delta_i/(c E[Delta_i^2]). Stays
  /// consistent when the noise is biased or non-random, as long as Delta is independent of it.
  /// With Rademacher perturbations it equals one_measurement.
  one_measurement_granichin,
};

/// The budget of a minimize() run; a limit <= 0 is no limit, at least one must be set.
struct SpsaBudget {
  long iterations = 0;   ///< accepted iterations (steps)
  long evaluations = 0;  ///< loss evaluations (rejected ones count too)
  static constexpr SpsaBudget of_iterations(long n) noexcept { return {n, 0}; }
  static constexpr SpsaBudget of_evaluations(long n) noexcept { return {0, n}; }
};

/// What minimize() returns.
template <class Scalar, int N>
struct SpsaResult {
  Vector<Scalar, N> x = Vector<Scalar, N>::Zero();  ///< final iterate
  long evaluations = 0;                             ///< loss evaluations spent
  long iterations = 0;                              ///< accepted iterations
  /// Mean of the measurements of the last accepted iteration: the loss measured near (at
  /// distance c_k from) the iterate before its last step; NaN when no iteration was accepted.
  Scalar last_loss = std::numeric_limits<Scalar>::quiet_NaN();
  bool has_last_loss = false;  ///< true when last_loss holds a measurement
  /// ok: the budget was spent; too_many_rejections: repeated non-finite losses ended the run;
  /// invalid_params, rejected_non_finite, rejected_out_of_range: the run did not start.
  Status status = Status::ok;
};

/// What an observer sees after every accepted iteration (references into the optimizer,
/// valid during the call only).
template <class Scalar, int N>
struct SpsaIteration {
  long iteration;                  ///< index k of the step just taken (0 for the first)
  const Vector<Scalar, N>& point;  ///< new iterate theta_{k+1}
  const Vector<Scalar, N>& gradient;  ///< gradient estimate g_k
  const Vector<Scalar, N>& step;   ///< theta_{k+1} - theta_k (after projection)
  long evaluations;                ///< loss evaluations spent so far
  SpsaGains<Scalar> gains;         ///< a_k, c_k used by this step
};

/// The default observer: does nothing.
struct SpsaNoObserver {
  template <class Info>
  void operator()(const Info&) const noexcept {}
};

/// SPSA optimizer of a loss over R^N (or a box in it).
/// Schedule: gain policy (GainSchedule or a user type with the same interface).
/// Perturbation: Delta source (RademacherPerturbation, SegmentedUniformPerturbation,
/// FixedPerturbation or a user type with the same interface).
template <class Scalar, int N, class Schedule = GainSchedule<Scalar>,
          class Perturbation = RademacherPerturbation<Scalar, N>>
class Spsa {
  static_assert(std::is_floating_point_v<Scalar>, "Spsa needs a floating-point Scalar");
  static_assert(N >= 1, "Spsa needs a fixed size N >= 1");

 public:
  using VectorN = Vector<Scalar, N>;
  using Result = SpsaResult<Scalar, N>;
  using Iteration = SpsaIteration<Scalar, N>;

  struct Params {
    typename Schedule::Params gains{};            ///< gain sequence parameters
    typename Perturbation::Params perturbation{};  ///< perturbation source parameters
    GradientForm form = GradientForm::two_measurement;
    /// Gradient estimates averaged per iteration, each with its own Delta (Spall 1998 sec. III).
    int averages = 1;
    /// A Delta is kept for this many consecutive iterations before a new one is drawn (an
    /// online trial perturbation applied for a window of control steps). Needs averages == 1.
    int hold_steps = 1;
    /// Per-coordinate perturbation scale s: points are theta +- c_k (s .* Delta), so that
    /// coordinates of different units are perturbed in proportion. Must be > 0.
    VectorN scale = VectorN::Ones();
    /// Box constraints lower <= theta <= upper (infinite: unbounded). The iterate is projected
    /// on the box and every evaluation point is clipped into it.
    VectorN lower = VectorN::Constant(-std::numeric_limits<Scalar>::infinity());
    VectorN upper = VectorN::Constant(std::numeric_limits<Scalar>::infinity());
    /// Consecutive rejected iterations (non-finite loss or step) after which tell() reports
    /// too_many_rejections and minimize() ends.
    int max_rejections = 10;
    /// Seed of this instance's generator (Delta draws); reset() restarts the stream.
    std::uint64_t seed = 0u;

    bool valid() const noexcept {
      if (!gains.valid() || !perturbation.valid()) return false;
      if (averages < 1 || hold_steps < 1 || (averages > 1 && hold_steps > 1) || max_rejections < 1) return false;
      if (!is_finite(scale) || !(scale.array() > Scalar(0)).all()) return false;
      // NaN bounds fail the comparison; -inf <= +inf passes.
      if (!(lower.array() <= upper.array()).all()) return false;
      if ((lower.array() == std::numeric_limits<Scalar>::infinity()).any()) return false;
      if ((upper.array() == -std::numeric_limits<Scalar>::infinity()).any()) return false;
      return true;
    }
  };

  /// An optimizer with these parameters; reset() must be called before ask()/tell()
  /// (minimize() does it).
  explicit Spsa(const Params& p = Params()) noexcept
      : p_(p), schedule_(p.gains), source_(p.perturbation), rng_(p.seed), params_ok_(p.valid()) {
    bounded_ = (p_.lower.array() > -std::numeric_limits<Scalar>::infinity()).any() ||
               (p_.upper.array() < std::numeric_limits<Scalar>::infinity()).any();
    scaled_ = !(p_.scale.array() == Scalar(1)).all();
    theta_.setZero();
    point_.setZero();
    delta_.setOnes();
    pert_.setZero();
    weight_.setOnes();
    grad_.setZero();
    step_.setZero();
  }

  /// Starts a run at x0: restarts the generator from the seed and the perturbation source,
  /// fixes the automatic A from planned_iterations (0: unknown, A = 0).
  /// invalid_params, rejected_non_finite (x0), rejected_out_of_range (x0 outside the box).
  [[nodiscard]] Status reset(const VectorN& x0, long planned_iterations = 0) noexcept {
    if (!params_ok_) return Status::invalid_params;
    if (!is_finite(x0)) return Status::rejected_non_finite;
    if (bounded_ && !((x0.array() >= p_.lower.array()).all() && (x0.array() <= p_.upper.array()).all())) {
      return Status::rejected_out_of_range;
    }
    schedule_.plan(planned_iterations);
    source_.reset();
    rng_ = Pcg32(p_.seed);
    theta_ = x0;
    grad_.setZero();
    step_.setZero();
    k_ = 0;
    evaluations_ = 0;
    rejections_ = 0;
    held_ = p_.hold_steps;  // forces a draw
    loss_sum_ = Scalar(0);
    loss_count_ = 0;
    stepped_ = false;
    initialized_ = true;
    begin_iteration_();
    return Status::ok;
  }

  /// The point whose loss the next tell() expects (inside the box).
  const VectorN& ask() const noexcept { return point_; }

  /// The measured loss at ask()'s point. After the last measurement of an iteration the step
  /// is made (stepped() turns true). A non-finite y, or a step that would leave the finite
  /// numbers, rejects the iteration: the iterate stays as it was, the measurements of this
  /// iteration are dropped, a new Delta is drawn, and rejected_non_finite is returned
  /// (too_many_rejections once max_rejections iterations in a row were rejected).
  /// not_initialized before reset().
  [[nodiscard]] Status tell(Scalar y) noexcept {
    if (!initialized_) return Status::not_initialized;
    stepped_ = false;
    ++evaluations_;
    if (!is_finite(y)) return reject_();
    Scalar coeff;  // the gradient estimate of this Delta is coeff * weight_
    if (p_.form == GradientForm::two_measurement) {
      if (!minus_next_) {
        y_plus_ = y;
        minus_next_ = true;
        ++phase_;
        point_ = theta_ - pert_;
        if (bounded_) point_ = point_.cwiseMax(p_.lower).cwiseMin(p_.upper);
        return Status::ok;
      }
      minus_next_ = false;
      y_sum_ += y_plus_ + y;
      coeff = (y_plus_ - y) / (Scalar(2) * gains_.c);
    } else {
      y_sum_ += y;
      coeff = y / gains_.c;
    }
    ++phase_;
    VectorN next;
    if (p_.averages == 1) {
      grad_ = coeff * weight_;
      next = theta_ - (gains_.a * coeff) * weight_;
    } else {
      if (average_ == 0) {
        grad_ = coeff * weight_;
      } else {
        grad_ += coeff * weight_;
      }
      if (++average_ < p_.averages) {
        draw_();
        set_point_();
        return Status::ok;
      }
      grad_ /= static_cast<Scalar>(p_.averages);
      next = theta_ - gains_.a * grad_;
    }
    if (bounded_) next = next.cwiseMax(p_.lower).cwiseMin(p_.upper);
    // One check for all coordinates: a NaN or an infinity anywhere makes the sum non-finite
    // (a finite vector whose sum overflows, |x| near the largest float, is refused as well).
    if (!is_finite(next.sum())) return reject_();
    step_ = next - theta_;
    theta_ = next;
    step_gains_ = gains_;
    loss_sum_ = y_sum_;
    loss_count_ = phase_;
    ++k_;
    ++held_;
    rejections_ = 0;
    stepped_ = true;
    begin_iteration_();
    return Status::ok;
  }

  /// Minimizes loss (a callable VectorN -> Scalar) from x0 within the budget, through
  /// reset()/ask()/tell(). The observer (callable with const Iteration&) runs after every
  /// accepted iteration and costs no evaluation. An iteration is started only when its
  /// evaluations fit in the budget.
  template <class Loss, class Observer = SpsaNoObserver>
  Result minimize(Loss&& loss, const VectorN& x0, SpsaBudget budget, Observer&& observer = Observer()) noexcept {
    Result r;
    r.x = x0;
    if (budget.iterations <= 0 && budget.evaluations <= 0) {
      r.status = Status::invalid_params;
      return r;
    }
    const long per = evaluations_per_iteration();
    long planned = budget.iterations > 0 ? budget.iterations : std::numeric_limits<long>::max();
    if (budget.evaluations > 0 && budget.evaluations / per < planned) planned = budget.evaluations / per;
    r.status = reset(x0, planned);
    if (r.status != Status::ok) return r;
    for (;;) {
      if (budget.iterations > 0 && k_ >= budget.iterations) break;
      if (budget.evaluations > 0 && evaluations_ + (per - phase_) > budget.evaluations) break;
      const Scalar y = static_cast<Scalar>(loss(static_cast<const VectorN&>(point_)));
      const Status st = tell(y);
      if (st == Status::too_many_rejections) {
        r.status = st;
        break;
      }
      if (stepped_) observer(last_iteration());
    }
    r.x = theta_;
    r.evaluations = evaluations_;
    r.iterations = k_;
    r.last_loss = last_loss();
    r.has_last_loss = loss_count_ > 0;
    return r;
  }

  /// Loss evaluations one iteration needs: 2 x averages (two-measurement) or averages.
  long evaluations_per_iteration() const noexcept {
    return static_cast<long>(p_.form == GradientForm::two_measurement ? 2 * p_.averages : p_.averages);
  }

  /// The current iterate theta_k.
  const VectorN& x() const noexcept { return theta_; }
  /// Accepted iterations so far (the k of the next iteration).
  long iteration() const noexcept { return k_; }
  /// Loss evaluations told so far, rejected ones included.
  long evaluations() const noexcept { return evaluations_; }
  /// Measurements told within the current iteration.
  int phase() const noexcept { return phase_; }
  /// Consecutive rejected iterations.
  int rejections() const noexcept { return rejections_; }
  /// True right after the tell() that completed an iteration and moved the iterate.
  bool stepped() const noexcept { return stepped_; }
  /// Last gradient estimate, last step, the Delta now in use, the gains now in use.
  const VectorN& gradient() const noexcept { return grad_; }
  const VectorN& last_step() const noexcept { return step_; }
  const VectorN& perturbation() const noexcept { return delta_; }
  SpsaGains<Scalar> gains() const noexcept { return gains_; }
  /// Mean measurement of the last accepted iteration (NaN before the first).
  Scalar last_loss() const noexcept {
    return loss_count_ > 0 ? loss_sum_ / static_cast<Scalar>(loss_count_) : std::numeric_limits<Scalar>::quiet_NaN();
  }
  /// The accepted iteration just finished, as an observer sees it.
  Iteration last_iteration() const noexcept { return {k_ - 1, theta_, grad_, step_, evaluations_, step_gains_}; }

  const Params& params() const noexcept { return p_; }
  const Schedule& schedule() const noexcept { return schedule_; }
  Perturbation& source() noexcept { return source_; }

 private:
  // A new Delta: its points' offset pert_ = c_k s .* Delta and its gradient weight, so that
  // the estimate is coeff * weight_ in every form: weight_ = 1 ./ (s .* Delta) (Spall's
  // forms) or Delta ./ (s E[Delta^2]) (Granichin's).
  void draw_() noexcept {
    source_.draw(rng_, delta_);
    if (p_.form == GradientForm::one_measurement_granichin) {
      const Scalar inv_m2 = Scalar(1) / source_.second_moment();
      if (scaled_) {
        weight_ = inv_m2 * delta_.cwiseQuotient(p_.scale);
      } else {
        weight_ = inv_m2 * delta_;
      }
    } else if (scaled_) {
      weight_ = p_.scale.cwiseProduct(delta_).cwiseInverse();
    } else if constexpr (Perturbation::self_inverse) {
      weight_ = delta_;
    } else {
      weight_ = delta_.cwiseInverse();
    }
    set_offset_();
  }

  void set_offset_() noexcept {
    if (scaled_) {
      pert_ = gains_.c * p_.scale.cwiseProduct(delta_);
    } else {
      pert_ = gains_.c * delta_;
    }
  }

  void set_point_() noexcept {
    point_ = theta_ + pert_;
    if (bounded_) point_ = point_.cwiseMax(p_.lower).cwiseMin(p_.upper);
  }

  void begin_iteration_() noexcept {
    gains_ = schedule_.at(k_);
    if (held_ >= p_.hold_steps) {
      held_ = 0;
      draw_();
    } else {
      set_offset_();  // the same Delta with this iteration's c_k
    }
    phase_ = 0;
    average_ = 0;
    minus_next_ = false;
    y_sum_ = Scalar(0);
    set_point_();
  }

  Status reject_() noexcept {
    held_ = p_.hold_steps;  // a fresh Delta: retrying the rejected point rarely helps
    if (rejections_ < std::numeric_limits<int>::max()) ++rejections_;
    begin_iteration_();
    return rejections_ >= p_.max_rejections ? Status::too_many_rejections : Status::rejected_non_finite;
  }

  Params p_;
  Schedule schedule_;
  Perturbation source_;
  Pcg32 rng_;
  bool params_ok_;
  bool bounded_ = false;
  bool scaled_ = false;
  bool initialized_ = false;
  bool stepped_ = false;
  bool minus_next_ = false;
  VectorN theta_;
  VectorN point_;
  VectorN delta_;
  VectorN pert_;
  VectorN weight_;
  VectorN grad_;
  VectorN step_;
  SpsaGains<Scalar> gains_{Scalar(0), Scalar(0)};
  SpsaGains<Scalar> step_gains_{Scalar(0), Scalar(0)};
  Scalar y_plus_ = Scalar(0);
  Scalar y_sum_ = Scalar(0);
  Scalar loss_sum_ = Scalar(0);
  long k_ = 0;
  long evaluations_ = 0;
  int phase_ = 0;
  int loss_count_ = 0;
  int average_ = 0;
  int held_ = 0;
  int rejections_ = 0;
};

}  // namespace leeway
