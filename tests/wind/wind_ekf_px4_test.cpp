// WindEkf against PX4 v1.14's WindEstimator on PX4's own outputs (the px4 data set,
// wind_estimator/seq_1..6.csv, 2000 rows at 10 Hz each). The files are read in float (they are
// %.9g of floats) and the filter runs in float, driven as AirspeedValidator drives PX4's: per
// row predict (PX4's update(): the filter's own clock adds the noise once per second), the
// airspeed, then the synthetic zero sideslip; row 0 initializes. Expected values all come from
// the files; the tolerances are the conformance targets (wind 1e-3 m/s, scale 1e-5, variances
// 1e-4 relative or 1e-9 absolute; every gate decision identical), checked at every row, the
// first 10 s included (the target asks them after 10 s; they hold from row 0).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "leeway/wind/wind_ekf.hpp"
#include "support/float_table.hpp"
#include "support/test_data.hpp"

using namespace leeway;

namespace {

using Table = test::FloatTable;

Table read_table(const std::string& path) { return test::read_float_table(path); }

/// PX4's status code of a leeway fusion status (0 fused, 1 gated, 2 re-initialized).
int px4_code(Status st) {
  if (st == Status::ok) return 0;
  if (st == Status::rejected_gated) return 1;
  return 2;
}

struct RowInput {
  Vector3<float> vel;
  Quaternion<float> q;
  float tas;
};

RowInput input(const Table& t, std::size_t r) {
  RowInput in;
  in.vel = Vector3<float>(t.at(r, "vel_n"), t.at(r, "vel_e"), t.at(r, "vel_d"));
  in.q = Quaternion<float>(t.at(r, "q_w"), t.at(r, "q_x"), t.at(r, "q_y"), t.at(r, "q_z"));
  in.tas = t.at(r, "tas_meas");
  return in;
}

/// One row as AirspeedValidator makes it: update (predict 0.1 s), airspeed, sideslip.
void row(WindEkf<float>& f, const RowInput& in, bool& predicted, Status& tas, Status& beta) {
  const float p00 = f.covariance()(0, 0);
  predicted = false;
  if (f.initialized()) {
    REQUIRE(f.predict(0.1f) == Status::ok);
    predicted = f.covariance()(0, 0) != p00;
  }
  tas = f.fuse_airspeed(in.vel, in.q, in.tas);
  beta = f.fuse_sideslip(in.vel, in.q);
}

}  // namespace

TEST_CASE("WindEkf px4_v114(): every PX4 v1.14 WindEstimator sequence reproduced", "[wind][wind_ekf][px4]") {
  LEEWAY_REQUIRE_DATA_SET(dir, "px4");
  for (int n = 1; n <= 6; ++n) {
    const Table t = read_table(dir + "/wind_estimator/seq_" + std::to_string(n) + ".csv");
    REQUIRE(t.rows.size() == 2000);
    WindEkf<float> f;
    REQUIRE(f.set_params(WindEkf<float>::Params::px4_v114()) == Status::ok);
    const float t0 = t.at(0, "t");
    double early_w = 0, early_p = 0, late_w = 0, late_k = 0, late_p = 0, late_innov = 0;
    int gate_tas = 0, gate_beta = 0, predicted_rows = 0;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      INFO("seq_" << n << " row " << r);
      bool predicted = false;
      Status tas = Status::ok, beta = Status::ok;
      row(f, input(t, r), predicted, tas, beta);
      // The call pattern: PX4 adds its noise in exactly the same rows.
      REQUIRE(predicted == (t.at(r, "predicted") == 1.0f));
      predicted_rows += predicted ? 1 : 0;
      // Every gate decision, from row 0 (row 0's airspeed initializes: PX4's -1).
      if (r == 0) {
        REQUIRE(t.at(r, "tas_status") == -1.0f);
        REQUIRE(tas == Status::ok);
      } else {
        REQUIRE(px4_code(tas) == static_cast<int>(t.at(r, "tas_status")));
      }
      REQUIRE(px4_code(beta) == static_cast<int>(t.at(r, "beta_status")));
      gate_tas += tas == Status::rejected_gated ? 1 : 0;
      gate_beta += beta == Status::rejected_gated ? 1 : 0;
      const double dw = std::hypot(static_cast<double>(f.wind()(0) - t.at(r, "wind_n")),
                                   static_cast<double>(f.wind()(1) - t.at(r, "wind_e")));
      const double dk = std::abs(static_cast<double>(f.scale() - t.at(r, "tas_scale")));
      double dp = 0;  // largest variance difference, relative to max(1e-4 |ref|, 1e-9)
      const char* pn[3] = {"P00", "P11", "P22"};
      for (int i = 0; i < 3; ++i) {
        const double ref = static_cast<double>(t.at(r, pn[i]));
        const double d = std::abs(static_cast<double>(f.covariance()(i, i)) - ref);
        dp = std::max(dp, d / std::max(1e-4 * std::abs(ref), 1e-9));
      }
      // The targets hold from row 0: the first 10 s included (PX4's diagonal clip after a
      // fusion and no clip at initialization, as px4_v114() does, seq_2 starting above 25).
      REQUIRE(dw <= 1e-3);
      REQUIRE(dk <= 1e-5);
      REQUIRE(dp <= 1.0);
      if (t.at(r, "t") - t0 < 10.0f) {
        early_w = std::max(early_w, dw);
        early_p = std::max(early_p, dp);
        continue;
      }
      late_w = std::max(late_w, dw);
      late_k = std::max(late_k, dk);
      late_p = std::max(late_p, dp);
      late_innov = std::max(late_innov, std::abs(static_cast<double>(f.last_innovation().residual(0)) -
                                                 static_cast<double>(t.at(r, "beta_innov"))));
    }
    CHECK(predicted_rows == 199);
    CHECK(f.reinit_count() == 0);
    WARN("seq_" << n << ": first 10 s: wind within " << early_w << " m/s, variances within " << early_p
                << " x tolerance; after: wind " << late_w << " m/s, scale " << late_k << ", variances " << late_p
                << " x tolerance, sideslip innovation " << late_innov << " rad; gated " << gate_tas
                << " airspeed, " << gate_beta << " sideslip");
  }
}

TEST_CASE("WindEkf defaults on PX4's Pitot 40% low for 20 s (seq_6): the low readings are rejected, never re-initialized from",
          "[wind][wind_ekf][px4]") {
  LEEWAY_REQUIRE_DATA_SET(dir, "px4");
  const Table t = read_table(dir + "/wind_estimator/seq_6.csv");
  REQUIRE(t.rows.size() == 2000);
  // The sequence's true wind: 6 m/s toward 250 deg (the data set's README).
  const double wn = 6.0 * std::cos(deg_to_rad(250.0)), we = 6.0 * std::sin(deg_to_rad(250.0));
  WindEkf<float> f;  // leeway's defaults
  double se_leeway = 0, se_px4 = 0, max_leeway = 0;
  int fused_bad = 0;
  bool faulty_at_end_of_bad = false;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    bool predicted = false;
    Status tas = Status::ok, beta = Status::ok;
    row(f, input(t, r), predicted, tas, beta);
    const bool bad = r >= 900 && r <= 1099;  // the reading is 0.6 x in rows 900-1099
    if (bad && tas == Status::ok) ++fused_bad;
    if (r == 1099) faulty_at_end_of_bad = f.airspeed_fault();
    const double el = std::hypot(static_cast<double>(f.wind()(0)) - wn, static_cast<double>(f.wind()(1)) - we);
    const double ep =
        std::hypot(static_cast<double>(t.at(r, "wind_n")) - wn, static_cast<double>(t.at(r, "wind_e")) - we);
    se_leeway += el * el;
    se_px4 += ep * ep;
    max_leeway = std::max(max_leeway, el);
  }
  const double n = static_cast<double>(t.rows.size());
  const double rms_leeway = std::sqrt(se_leeway / n), rms_px4 = std::sqrt(se_px4 / n);
  WARN("seq_6, leeway defaults: wind error RMS " << rms_leeway << " m/s (max " << max_leeway << "), PX4 "
                                                  << rms_px4 << " m/s; faulty readings fused " << fused_bad
                                                  << ", re-initializations " << f.reinit_count());
  // Every low reading rejected (the Pitot declared faulty after fault_after), none fused, no
  // re-initialization, the fault cleared once the readings are good again.
  CHECK(f.reinit_count() == 0);
  CHECK(fused_bad == 0);
  CHECK(faulty_at_end_of_bad);
  CHECK_FALSE(f.airspeed_fault());
}
