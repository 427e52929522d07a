// Fuzz harness: WindEkf and GnssWindEstimator (wind/wind_ekf.hpp, wind/gnss_wind_estimator.hpp).
// Bytes -> a flight in float or double: readings that change (ground velocity, attitude,
// airspeed) and, in any order, WindEkf init / predict / fuse_airspeed / fuse_sideslip /
// set_params and GnssWindEstimator predict / update / set_params / estimate. Every WindEkf
// call goes to the 3-state filter and to the one with the vertical wind state, which also
// fuses the sideslip case's angle as an angle of attack. After every call,
// accepted or rejected: once initialized the state is finite and the covariance finite,
// exactly symmetric with a non-negative diagonal; a call that does not return ok leaves state,
// covariance and initialization bit for bit as they were (filter_fuzz.hpp's FilterGuard);
// set_params is accepted exactly when valid(); estimate() writes its outputs only on ok.
#include <cmath>

#include "filter_fuzz.hpp"
#include "leeway/wind/gnss_wind_estimator.hpp"
#include "leeway/wind/wind_ekf.hpp"
#include "wind_fuzz.hpp"

namespace {

using namespace leeway;
using namespace leeway::fuzz;

// Mostly the 10 Hz step, else any decoded dt.
template <class S>
S decode_dt(Input& in) {
  return in.range(0, 3) != 0 ? S(0.1) : in.scalar<S>(S(1));
}

/// The fields both WindEkf variants have, into either's Params.
template <class S, class P>
void decode_wind_ekf_common(Input& in, P& p) {
  if (in.boolean()) p.wind_noise_density = in.scalar<S>(S(0.1));
  if (in.boolean()) p.scale_noise_density = in.scalar<S>(S(1e-4f));
  if (in.boolean()) p.airspeed_variance = in.scalar<S>(S(4));
  if (in.boolean()) p.sideslip_variance = in.scalar<S>(S(0.1));
  if (in.boolean()) p.airspeed_gate = in.scalar<S>(S(5));
  if (in.boolean()) p.sideslip_gate = in.scalar<S>(S(2));
  if (in.boolean()) p.wind_variance_max = in.scalar<S>(S(50));
  if (in.boolean()) p.scale_variance_max = in.scalar<S>(S(0.2));
  if (in.boolean()) p.scale_min = in.scalar<S>(S(1));
  if (in.boolean()) p.scale_max = in.scalar<S>(S(3));
  if (in.boolean()) p.initial_scale_variance = in.scalar<S>(S(0.02));
  if (in.boolean()) p.initial_velocity_variance = in.scalar<S>(S(1));
  if (in.boolean()) p.initial_heading_variance = in.scalar<S>(S(0.02));
  if (in.boolean()) p.airspeed_min = in.scalar<S>(S(10));
  if (in.boolean()) p.airspeed_max = in.scalar<S>(S(200));
  if (in.boolean()) p.dt_max = in.scalar<S>(S(2));
  if (in.boolean()) p.fault_after = in.scalar<S>(S(10));
  if (in.boolean()) p.frozen_after = in.scalar<S>(S(4));
  if (in.boolean()) p.recover_after = in.scalar<S>(S(10));
}

/// The vertical filter's own fields.
template <class S>
void decode_vertical_params(Input& in, typename WindEkf<S, true>::Params& p) {
  if (in.boolean()) p.vertical_noise_density = in.scalar<S>(S(0.1));
  if (in.boolean()) p.vertical_variance_max = in.scalar<S>(S(50));
  if (in.boolean()) p.initial_vertical_variance = in.scalar<S>(S(4));
  if (in.boolean()) p.aoa_variance = in.scalar<S>(S(0.01f));
  if (in.boolean()) p.aoa_gate = in.scalar<S>(S(5));
}

template <class S>
typename GnssWindEstimator<S>::Params decode_gnss_params(Input& in) {
  typename GnssWindEstimator<S>::Params p;
  if (in.boolean()) p.wind_noise_density = in.scalar<S>(S(0.1));
  if (in.boolean()) p.airspeed_noise_density = in.scalar<S>(S(0.1));
  if (in.boolean()) p.velocity_variance = in.scalar<S>(S(1));
  if (in.boolean()) p.initial_wind_variance = in.scalar<S>(S(200));
  if (in.boolean()) p.initial_airspeed_variance = in.scalar<S>(S(200));
  if (in.boolean()) p.observable_sd = in.scalar<S>(S(2));
  if (in.boolean()) p.dt_max = in.scalar<S>(S(2));
  if (in.boolean()) p.gate = in.scalar<S>(S(10));
  return p;
}

template <class S>
void run(Input& in) {
  WindEkf<S> ekf;
  WindEkf<S, true> ekv;
  GnssWindEstimator<S> gnss;
  // The readings of the flight, changed by some operations and used by the others.
  Vector3<S> vg(S(15), S(3), S(0));
  Quaternion<S> q = Quaternion<S>::Identity();
  S tas = S(15);
  while (!in.done()) {
    const FilterGuard<WindEkf<S>> ge(ekf);
    const FilterGuard<WindEkf<S, true>> gv(ekv);
    const FilterGuard<GnssWindEstimator<S>> gg(gnss);
    switch (in.range(0, 11)) {
      case 0: vg = in.matrix<Vector3<S>>(S(30)); break;
      case 1: q = decode_attitude<S>(in); break;
      case 2: tas = in.scalar<S>(S(40)); break;
      case 3:
        ge.check(ekf.init(vg, q, tas));
        gv.check(ekv.init(vg, q, tas));
        break;
      case 4: {
        const S dt = decode_dt<S>(in);
        ge.check(ekf.predict(dt));
        gv.check(ekv.predict(dt));
        break;
      }
      case 5:
        ge.check(ekf.fuse_airspeed(vg, q, tas));
        gv.check(ekv.fuse_airspeed(vg, q, tas));
        break;
      case 6: {
        const S angle = in.boolean() ? S(0) : in.scalar<S>(S(0.3));
        ge.check(ekf.fuse_sideslip(vg, q, angle));
        gv.check(ekv.fuse_sideslip(vg, q, angle));
        const FilterGuard<WindEkf<S, true>> gv2(ekv);
        gv2.check(ekv.fuse_angle_of_attack(vg, q, angle));
        break;
      }
      case 7: {
        // The same bytes decode the common fields of both, then the vertical filter's own.
        typename WindEkf<S>::Params p;
        typename WindEkf<S, true>::Params pv;
        Input same = in;
        decode_wind_ekf_common<S>(same, pv);
        decode_wind_ekf_common<S>(in, p);
        decode_vertical_params<S>(in, pv);
        ge.check(set_params_checked(ekf, p));
        gv.check(set_params_checked(ekv, pv));
        break;
      }
      case 8: gg.check(gnss.predict(decode_dt<S>(in))); break;
      case 9: {
        // The heading of the attitude (when it has one) or a decoded one.
        S heading = in.scalar<S>(S(4));
        Quaternion<S> qn;
        if (in.boolean() && normalized(q, qn) == Status::ok) heading = euler_from_quat(qn).yaw;
        gg.check(gnss.update(Vector2<S>(vg(0), vg(1)), heading));
        break;
      }
      case 10: gg.check(set_params_checked(gnss, decode_gnss_params<S>(in))); break;
      default: {
        Vector2<S> w(S(12345), S(-1));
        S airspeed = S(-7);
        const Status st = gnss.estimate(w, airspeed);
        if (st == Status::ok) {
          LEEWAY_FUZZ_CHECK(finite(w) && std::isfinite(airspeed));
          LEEWAY_FUZZ_CHECK(same_bits(w, Vector2<S>(gnss.state().template head<2>())) && same_bits(airspeed, gnss.state()(2)));
        } else {
          LEEWAY_FUZZ_CHECK(w(0) == S(12345) && w(1) == S(-1) && airspeed == S(-7));
          LEEWAY_FUZZ_CHECK(st == (gnss.initialized() ? Status::not_observable : Status::not_initialized));
        }
        gg.check(Status::ok);
        break;
      }
    }
  }
}

}  // namespace

LEEWAY_FUZZ_FLOAT_AND_DOUBLE(run)
