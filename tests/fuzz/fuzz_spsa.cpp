// Fuzz harness: Spsa ask/tell (optim/spsa.hpp), first order on 3 parameters and 2SPSA on 2.
// Bytes -> parameters (gain mode and values, gradient form, averaging, blocking, box, step
// clipping; invalid ones must be refused), then a sequence of resets and measured losses
// (finite, extreme, non-finite). After every call: iterate and query point finite, the point
// inside the box; a rejected measurement leaves the iterate and the 2SPSA Hessian estimate bit
// for bit; the Hessian estimate finite and symmetric.
#include "fuzz_input.hpp"
#include "leeway/optim/spsa.hpp"

namespace {

template <class Opt>
typename Opt::Params decode_params(leeway::fuzz::Input& in) {
  using S = typename Opt::VectorN::Scalar;
  using namespace leeway;
  typename Opt::Params p;
  p.gains.mode = in.boolean() ? GainMode::constant : GainMode::decaying;
  if (in.boolean()) p.gains.a = in.scalar<S>(S(1));
  if (in.boolean()) p.gains.c = in.scalar<S>(S(1));
  if (in.boolean()) p.gains.stability = in.scalar<S>(S(10));
  if (in.boolean()) p.gains.alpha = in.scalar<S>(S(1));
  if (in.boolean()) p.gains.gamma = in.scalar<S>(S(0.2));
  if (in.boolean()) p.form = static_cast<GradientForm>(in.range(0, 2));
  if (in.boolean()) p.averages = in.range(0, 3);
  if (in.boolean()) p.hold_steps = in.range(0, 3);
  p.blocking = in.boolean();
  if (p.blocking) p.blocking_tolerance = in.scalar<S>(S(1));
  if (in.boolean()) p.max_step = in.scalar<S>(S(1));
  if (in.boolean()) p.max_rejections = in.range(0, 4);
  if (in.boolean()) {
    for (int i = 0; i < p.lower.size(); ++i) {
      p.lower(i) = in.scalar<S>(S(10));
      p.upper(i) = in.scalar<S>(S(10));
    }
  }
  if (in.boolean())
    for (int i = 0; i < p.scale.size(); ++i) p.scale(i) = in.scalar<S>(S(2));
  p.seed = in.byte();
  return p;
}

template <class Opt>
void check(const Opt& opt, const typename Opt::Params& p) {
  using leeway::fuzz::finite;
  LEEWAY_FUZZ_CHECK(finite(opt.x()));
  LEEWAY_FUZZ_CHECK(finite(opt.ask()));
  LEEWAY_FUZZ_CHECK((opt.ask().array() >= p.lower.array()).all() && (opt.ask().array() <= p.upper.array()).all());
  LEEWAY_FUZZ_CHECK((opt.x().array() >= p.lower.array()).all() && (opt.x().array() <= p.upper.array()).all());
  LEEWAY_FUZZ_CHECK(finite(opt.hessian()));
  LEEWAY_FUZZ_CHECK(opt.hessian().isApprox(opt.hessian().transpose()) || opt.hessian().isZero());
}

template <class Opt>
void run(leeway::fuzz::Input& in) {
  using S = typename Opt::VectorN::Scalar;
  using namespace leeway;
  const typename Opt::Params p = decode_params<Opt>(in);
  Opt opt(p);
  bool ready = false;
  while (!in.done()) {
    if (!ready || in.range(0, 15) == 0) {
      const typename Opt::VectorN x0 = in.matrix<typename Opt::VectorN>(S(5));
      const Status st = opt.reset(x0, in.range(0, 255));
      if (!p.valid()) LEEWAY_FUZZ_CHECK(st == Status::invalid_params);
      if (st != Status::ok) {
        LEEWAY_FUZZ_CHECK(opt.tell(S(1)) == Status::not_initialized || ready);
        if (!ready) continue;
      } else {
        ready = true;
      }
      check(opt, p);
      continue;
    }
    const typename Opt::VectorN before = opt.x();
    const typename Opt::MatrixH h_before = opt.hessian();
    // A loss near a quadratic of the query point most of the time, else any value.
    const S y = in.boolean() ? opt.ask().squaredNorm() + in.scalar<S>(S(0.1)) : in.scalar<S>(S(100));
    const Status st = opt.tell(y);
    if (st != Status::ok) {
      LEEWAY_FUZZ_CHECK(fuzz::same_bits(opt.x(), before));
      LEEWAY_FUZZ_CHECK(fuzz::same_bits(opt.hessian(), h_before));
    }
    if (!opt.stepped()) LEEWAY_FUZZ_CHECK(fuzz::same_bits(opt.x(), before));
    check(opt, p);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  leeway::fuzz::Input in(data, size);
  switch (in.range(0, 3)) {
    case 0: run<leeway::Spsa<float, 3>>(in); break;
    case 1: run<leeway::Spsa<double, 3>>(in); break;
    case 2: run<leeway::Spsa<float, 2, leeway::GainSchedule<float>, leeway::RademacherPerturbation<float, 2>, true>>(in); break;
    default: run<leeway::Spsa<double, 2, leeway::GainSchedule<double>, leeway::RademacherPerturbation<double, 2>, true>>(in); break;
  }
  return 0;
}
