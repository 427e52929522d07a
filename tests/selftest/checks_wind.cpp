// Wind layer self-tests in float: the 3-D triangle's known answers (lever arm, downdraft),
// ISA sea-level density, one WindEkf cycle from its initialization, and the vertical wind
// state's known answer (angle of attack 0.05 rad at 20 m/s).
#include "checks.hpp"
#include "leeway/wind.hpp"

namespace leeway::selftest {

void checks_wind(Runner& r) {
  using S = float;
  r.section("wind/triangle");
  // Ground velocity (20, 0, 0), still air, yaw rate 0.5 rad/s, probe 1 m ahead: the probe
  // reads 20.00625 m/s and sideslip 0.02499 rad; the triangle gives zero wind.
  Kinematics<S> k;
  k.ground_velocity = Vector3<S>(20.0f, 0.0f, 0.0f);
  k.body_rates = Vector3<S>(0.0f, 0.0f, 0.5f);
  k.lever_arm = Vector3<S>(1.0f, 0.0f, 0.0f);
  AirData<S> a;
  r.check(air_data_from_wind(k, Vector3<S>(0.0f, 0.0f, 0.0f), a) == Status::ok, "probe reading");
  r.near(a.true_airspeed, 20.00625f, 1e-4f, "probe reads 20.006 m/s");
  r.near(a.beta, 0.0249922f, 1e-5f, "sideslip +0.025 rad");
  Vector3<S> w;
  r.check(wind_from_air_data(k, a, w) == Status::ok, "triangle");
  r.near(w.norm(), 0.0f, 1e-5f, "lever arm cancels the yaw rate");
  k = Kinematics<S>{};
  k.ground_velocity = Vector3<S>(15.0f, 0.0f, 0.0f);
  r.check(wind_from_air_data(k, AirData<S>{20.0f, 0.0f, 0.0f}, w) == Status::ok, "level flight");
  r.near(w(0), -5.0f, 1e-5f, "5 m/s blowing south");
  S rho = 0.0f;
  r.check(isa_density(0.0f, rho) == Status::ok, "ISA");
  r.near(rho, 1.225f, 1e-4f, "ISA sea-level density");

  r.section("wind/wind_ekf");
  // Heading 0 at 18 m/s in a (3, -4) wind: initialized to the wind exactly, then one cycle
  // with a consistent airspeed and zero sideslip keeps it there.
  WindEkf<S> f;
  const Vector3<S> vg(21.0f, -4.0f, 0.0f);
  const Quaternion<S> q = Quaternion<S>::Identity();
  r.check(f.fuse_airspeed(vg, q, 18.0f) == Status::ok, "initialized from airspeed");
  r.near(f.wind()(0), 3.0f, 1e-5f, "init wind north");
  r.near(f.wind()(1), -4.0f, 1e-5f, "init wind east");
  r.check(f.predict(0.1f) == Status::ok, "predict");
  r.check(f.fuse_airspeed(vg, q, 18.0f) == Status::ok, "airspeed fused");
  r.check(f.fuse_sideslip(vg, q) == Status::ok, "sideslip fused");
  r.near(f.wind()(0), 3.0f, 1e-4f, "wind north kept");
  r.near(f.scale(), 1.0f, 1e-5f, "scale kept");
  r.check(f.fuse_airspeed(vg, q, 40.0f) == Status::rejected_gated, "22 m/s airspeed jump gated");

  r.section("wind/wind_ekf vertical");
  // Level flight north at 20 m/s true airspeed, 15 m/s ground speed, angle of attack 0.05 rad,
  // scale held at 1: w = (15 - 20 cos 0.05, 0, -20 sin 0.05) = (-4.97501, 0, -0.999583).
  WindEkf<S, true> fv;
  WindEkf<S, true>::Params pv;
  pv.frozen_after = 1e6f;
  pv.initial_scale_variance = 1e-10f;
  pv.scale_noise_density = 0.0f;
  r.check(fv.set_params(pv) == Status::ok, "params");
  const Vector3<S> vn(15.0f, 0.0f, 0.0f);
  r.check(fv.fuse_airspeed(vn, q, 20.0f) == Status::ok, "initialized");
  int ok = 0;
  for (int i = 0; i < 300; ++i) {
    ok += fv.predict(0.1f) == Status::ok ? 1 : 0;
    ok += fv.fuse_airspeed(vn, q, 20.0f) == Status::ok ? 1 : 0;
    ok += fv.fuse_sideslip(vn, q) == Status::ok ? 1 : 0;
    ok += fv.fuse_angle_of_attack(vn, q, 0.05f) == Status::ok ? 1 : 0;
  }
  r.check(ok == 1200, "300 cycles accepted");
  r.near(fv.vertical_wind(), -0.999583f, 1e-4f, "vertical wind -1.0 m/s");
  r.near(fv.wind()(0), -4.97501f, 1e-3f, "wind north");
  r.check(fv.fuse_angle_of_attack(vn, q, 0.9f) == Status::rejected_out_of_range, "alpha beyond pi/4");
}

}  // namespace leeway::selftest
