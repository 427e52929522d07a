// Fuzz harness: the wind triangle and air density (wind/wind_triangle.hpp, wind/air_density.hpp).
// Bytes -> a sequence of calls in float or double: the 3-D triangle both ways (quaternion and
// Euler forms), the Pitot-only 2-D form, ISA density, density from p and T, EAS <-> TAS.
// Asserts: an output is written only on ok (rejected: bit for bit as before); a non-finite
// input is never accepted and rejected_non_finite only for one; on ok every output finite and
// in its range; at physical magnitudes each form inverts the other and the forms agree.
#include <cmath>
#include <limits>

#include "leeway/wind/air_density.hpp"
#include "wind_fuzz.hpp"

namespace {

using namespace leeway;
using namespace leeway::fuzz;

template <class S>
bool kinematics_finite(const Kinematics<S>& k) {
  return finite(k.ground_velocity) && finite(k.attitude.coeffs()) && finite(k.body_rates) && finite(k.lever_arm);
}

template <class S>
bool air_finite(const AirData<S>& a) {
  return std::isfinite(a.true_airspeed) && std::isfinite(a.alpha) && std::isfinite(a.beta);
}

// Largest speed in the triangle: |v_e| + V + |Omega| |O| (the scale of the rounding errors).
template <class S>
S triangle_scale(const Kinematics<S>& k, S airspeed) {
  return k.ground_velocity.norm() + std::abs(airspeed) + k.body_rates.norm() * k.lever_arm.norm();
}

// A unit-ish attitude at physical magnitudes (the raw-coefficient quaternions are scaled).
template <class S>
bool physical(const Kinematics<S>& k) {
  const S n = k.attitude.norm();
  return kinematics_finite(k) && n > S(1e-3f) && n < S(1e3f) && k.ground_velocity.norm() < S(1e4f) &&
         k.body_rates.norm() < S(1e2f) && k.lever_arm.norm() < S(1e2f);
}

template <class S>
void air_to_wind(Input& in) {
  const Kinematics<S> k = decode_kinematics<S>(in);
  const AirData<S> a = decode_air_data<S>(in);
  const Vector3<S> sentinel(S(12345), S(-1), S(7));
  Vector3<S> w = sentinel;
  const Status st = wind_from_air_data(k, a, w);
  const bool inputs_finite = kinematics_finite(k) && air_finite(a);
  if (!inputs_finite) LEEWAY_FUZZ_CHECK(st != Status::ok);
  if (st == Status::rejected_non_finite) LEEWAY_FUZZ_CHECK(!inputs_finite);
  if (st != Status::ok) {
    LEEWAY_FUZZ_CHECK(same_bits(w, sentinel));
    return;
  }
  LEEWAY_FUZZ_CHECK(finite(w));
  // The inverse reads back the air data (tolerance: 64 roundings of the largest speed).
  const S v = a.true_airspeed;
  const S eps = std::numeric_limits<S>::epsilon();
  if (physical(k) && v > S(1) && v < S(1e4f) && std::abs(a.alpha) < S(1.4) && std::abs(a.beta) < S(1.4)) {
    AirData<S> back;
    LEEWAY_FUZZ_CHECK(air_data_from_wind(k, w, back) == Status::ok);
    const S big = triangle_scale(k, v);
    const S tol_v = S(64) * eps * big + std::numeric_limits<S>::min();  // + the underflow floor
    const S tol_angle = S(256) * eps * big / (v * std::cos(a.alpha) * std::cos(a.beta));
    LEEWAY_FUZZ_CHECK(std::abs(back.true_airspeed - v) <= tol_v);
    LEEWAY_FUZZ_CHECK(std::abs(back.alpha - a.alpha) <= tol_angle);
    LEEWAY_FUZZ_CHECK(std::abs(back.beta - a.beta) <= tol_angle);
  }
}

template <class S>
void wind_to_air(Input& in) {
  const Kinematics<S> k = decode_kinematics<S>(in);
  const Vector3<S> wind = in.matrix<Vector3<S>>(S(20));
  AirData<S> out;
  out.true_airspeed = S(-12345);
  out.alpha = S(9);
  out.beta = S(-9);
  const Status st = air_data_from_wind(k, wind, out);
  const bool inputs_finite = kinematics_finite(k) && finite(wind);
  if (!inputs_finite) LEEWAY_FUZZ_CHECK(st != Status::ok);
  if (st == Status::rejected_non_finite) LEEWAY_FUZZ_CHECK(!inputs_finite);
  if (st != Status::ok) {
    LEEWAY_FUZZ_CHECK(out.true_airspeed == S(-12345) && out.alpha == S(9) && out.beta == S(-9));
    return;
  }
  LEEWAY_FUZZ_CHECK(air_finite(out));
  LEEWAY_FUZZ_CHECK(out.true_airspeed > S(0));
  LEEWAY_FUZZ_CHECK(std::abs(out.alpha) <= half_pi<S> && std::abs(out.beta) <= half_pi<S>);
  // Forward again gives the wind back, away from the edges of the angle ranges.
  if (physical(k) && finite(wind) && wind.norm() < S(1e4f) && out.true_airspeed > S(1) &&
      std::abs(out.alpha) < S(1.4) && std::abs(out.beta) < S(1.4)) {
    Vector3<S> w;
    LEEWAY_FUZZ_CHECK(wind_from_air_data(k, out, w) == Status::ok);
    const S tol = S(64) * std::numeric_limits<S>::epsilon() * (triangle_scale(k, out.true_airspeed) + wind.norm()) +
                  std::numeric_limits<S>::min();
    LEEWAY_FUZZ_CHECK((w - wind).cwiseAbs().maxCoeff() <= tol);
  }
}

template <class S>
void euler_form(Input& in) {
  const Vector3<S> vg = in.matrix<Vector3<S>>(S(30));
  const Euler<S> e = decode_euler<S>(in);
  const Vector3<S> rates = in.matrix<Vector3<S>>(S(1));
  const Vector3<S> lever = in.matrix<Vector3<S>>(S(1));
  const AirData<S> a = decode_air_data<S>(in);
  const Vector3<S> sentinel(S(12345), S(-1), S(7));
  Vector3<S> w = sentinel;
  const Status st = wind_from_air_data(vg, e, rates, lever, a, w);
  if (st != Status::ok) LEEWAY_FUZZ_CHECK(same_bits(w, sentinel));
  if (st == Status::ok) LEEWAY_FUZZ_CHECK(finite(w));
  if (std::isfinite(e.roll) && std::isfinite(e.pitch) && std::isfinite(e.yaw)) {
    // The same call through the quaternion form, bit for bit.
    Kinematics<S> k;
    k.ground_velocity = vg;
    k.attitude = quat_from_euler(e);
    k.body_rates = rates;
    k.lever_arm = lever;
    Vector3<S> wq = sentinel;
    LEEWAY_FUZZ_CHECK(wind_from_air_data(k, a, wq) == st);
    LEEWAY_FUZZ_CHECK(same_bits(wq, w));
  } else {
    LEEWAY_FUZZ_CHECK(st == Status::rejected_non_finite);
  }
}

template <class S>
void pitot_form(Input& in) {
  const Vector2<S> vg = in.matrix<Vector2<S>>(S(30));
  const S heading = in.scalar<S>(S(4));
  const S tas = in.scalar<S>(S(40));
  const Vector2<S> sentinel(S(12345), S(-1));
  Vector2<S> w = sentinel;
  const Status st = wind_from_airspeed(vg, heading, tas, w);
  const bool inputs_finite = finite(vg) && std::isfinite(heading) && std::isfinite(tas);
  LEEWAY_FUZZ_CHECK((st == Status::rejected_non_finite) == !inputs_finite);
  if (st != Status::ok) {
    LEEWAY_FUZZ_CHECK(same_bits(w, sentinel));
    return;
  }
  LEEWAY_FUZZ_CHECK(finite(w));
  // Level, zero sideslip, no rates: the 3-D triangle gives the same horizontal wind.
  if (vg.norm() < S(1e4f) && tas < S(1e4f) && std::abs(heading) < S(100)) {
    Kinematics<S> k;
    k.ground_velocity = Vector3<S>(vg(0), vg(1), S(0));
    Euler<S> e;
    e.yaw = heading;
    k.attitude = quat_from_euler(e);
    AirData<S> a;
    a.true_airspeed = tas;
    Vector3<S> w3;
    LEEWAY_FUZZ_CHECK(wind_from_air_data(k, a, w3) == Status::ok);
    // (+ the smallest normal: subnormal inputs round with an absolute error of that order.)
    const S tol = S(16) * std::numeric_limits<S>::epsilon() * (vg.norm() + tas) * (S(1) + std::abs(heading)) +
                  std::numeric_limits<S>::min();
    LEEWAY_FUZZ_CHECK(std::abs(w3(0) - w(0)) <= tol && std::abs(w3(1) - w(1)) <= tol && std::abs(w3(2)) <= tol);
  }
}

template <class S>
void density(Input& in) {
  const S eps = std::numeric_limits<S>::epsilon();
  S rho = S(-1);
  const int which = in.range(0, 1);
  Status st;
  if (which == 0) {
    const S altitude = in.scalar<S>(S(6000));
    st = isa_density(altitude, rho);
    LEEWAY_FUZZ_CHECK((st == Status::rejected_non_finite) == !std::isfinite(altitude));
  } else {
    const S pressure = in.scalar<S>(S(1e5f));
    const S temperature = in.scalar<S>(S(300));
    st = air_density(pressure, temperature, rho);
    LEEWAY_FUZZ_CHECK((st == Status::rejected_non_finite) == !(std::isfinite(pressure) && std::isfinite(temperature)));
  }
  if (st != Status::ok) {
    LEEWAY_FUZZ_CHECK(rho == S(-1));
  } else if (which == 0) {
    // ISA: 0.3639 kg/m^3 at 11 km, 1.2849 at -500 m.
    LEEWAY_FUZZ_CHECK(rho >= S(0.36) && rho <= S(1.29));
  } else {
    // p / (R T) over p in [1, 120] kPa, T in [150, 350] K.
    LEEWAY_FUZZ_CHECK(rho >= S(0.0099) && rho <= S(2.79));
  }
  // EAS <-> TAS with this density (or a decoded one).
  const S r = st == Status::ok && in.boolean() ? rho : in.scalar<S>(S(1.2));
  const S eas = in.scalar<S>(S(40));
  S tas = S(-1);
  const Status ts = true_from_equivalent_airspeed(eas, r, tas);
  if (ts != Status::ok) {
    LEEWAY_FUZZ_CHECK(tas == S(-1));
    LEEWAY_FUZZ_CHECK((ts == Status::rejected_non_finite) == !(std::isfinite(eas) && std::isfinite(r)));
    return;
  }
  LEEWAY_FUZZ_CHECK(std::isfinite(tas) && tas >= S(0));
  // Thinner air than sea level: TAS >= EAS (and denser: TAS <= EAS), up to a few roundings.
  if (r <= Isa<S>::rho0) LEEWAY_FUZZ_CHECK(tas >= eas * (S(1) - S(4) * eps));
  if (r >= Isa<S>::rho0) LEEWAY_FUZZ_CHECK(tas <= eas * (S(1) + S(4) * eps));
  // Back to EAS (away from the overflow edge, where the inverse may round past the largest value).
  if (!(eas <= std::numeric_limits<S>::max() / S(4))) return;
  S back = S(-1);
  const Status es = equivalent_from_true_airspeed(tas, r, back);
  LEEWAY_FUZZ_CHECK(es == Status::ok);
  LEEWAY_FUZZ_CHECK(std::isfinite(back) && std::abs(back - eas) <= S(8) * eps * eas + std::numeric_limits<S>::min());
}

template <class S>
void run(Input& in) {
  while (!in.done()) {
    switch (in.range(0, 4)) {
      case 0: air_to_wind<S>(in); break;
      case 1: wind_to_air<S>(in); break;
      case 2: euler_form<S>(in); break;
      case 3: pitot_form<S>(in); break;
      default: density<S>(in); break;
    }
  }
}

}  // namespace

LEEWAY_FUZZ_FLOAT_AND_DOUBLE(run)
