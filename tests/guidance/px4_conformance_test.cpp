// Npfg and L1Guidance against PX4's own outputs on recorded inputs: the px4 data set's
// npfg/cases.csv (PX4 v1.14 NPFG::guideToPath and the newer NPFG split, 20000 cases) and
// l1/cases.csv (v1.14 navigate_waypoints and PX4-ECL navigate_loiter, 20000 cases); columns and
// semantics in the data set's README, sections 2 and 3. Every expected value is read from the
// files; the tolerances are stated beside each check.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "leeway/guidance/l1_guidance.hpp"
#include "leeway/guidance/npfg.hpp"
#include "support/float_table.hpp"
#include "support/test_data.hpp"

using namespace leeway;

namespace {

using Table = test::FloatTable;

Table read_table(const std::string& path) { return test::read_float_table(path); }

double angle_diff(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * 3.14159265358979323846)); }
// Relative difference with 1 (m/s^2, m/s, s) as the smallest scale: near zero it is absolute.
double rel_diff(double a, double ref, double scale = 0.0) {
  return std::abs(a - ref) / std::fmax(std::fmax(std::abs(ref), std::abs(scale)), 1.0);
}

struct Worst {
  double value = 0.0;
  long row = -1;
  void add(double v, std::size_t r) {
    if (v > value) {
      value = v;
      row = static_cast<long>(r);
    }
  }
};

// NPFG with PX4's parameters (the README's list: leeway's defaults are these).
template <class S>
Npfg<S> px4_npfg(NpfgGainPeriod gain_period) {
  Npfg<S> n;
  typename Npfg<S>::Params p;
  p.gain_period = gain_period;
  REQUIRE(n.set_params(p) == Status::ok);
  return n;
}

// The path point of case r: the file's tangent / position on path / curvature as PX4 was given
// them (cross-track = tangent x (pos - path point), in the case's precision), or leeway's own
// LinePath / OrbitPath geometry from the line's A, B or the orbit's centre, radius, direction.
template <class S>
PathPoint<S> path_point(const Table& t, std::size_t r, bool own_geometry) {
  using V = Vector2<S>;
  const V pos(S(t.at(r, "pos_n")), S(t.at(r, "pos_e")));
  PathPoint<S> pp;
  if (!own_geometry) {
    pp.tangent = V(S(t.at(r, "tangent_n")), S(t.at(r, "tangent_e")));
    const V d = pos - V(S(t.at(r, "path_pt_n")), S(t.at(r, "path_pt_e")));
    pp.cross_track = pp.tangent(0) * d(1) - pp.tangent(1) * d(0);
    pp.curvature = S(t.at(r, "curvature"));
    return pp;
  }
  if (t.at(r, "path") == 0.0f) {
    LinePath<S> line;
    line.a = V(S(t.at(r, "line_a_n")), S(t.at(r, "line_a_e")));
    line.b = V(S(t.at(r, "line_b_n")), S(t.at(r, "line_b_e")));
    REQUIRE(line.evaluate(pos, pp) == Status::ok);
  } else {
    OrbitPath<S> orbit;
    orbit.center = V(S(t.at(r, "orbit_c_n")), S(t.at(r, "orbit_c_e")));
    orbit.radius = S(t.at(r, "orbit_radius"));
    orbit.direction = t.at(r, "orbit_dir") > 0.0f ? 1 : -1;
    REQUIRE(orbit.evaluate_local(pos, pp) == Status::ok);
  }
  return pp;
}

// One pass over npfg/cases.csv. Reference "split" (default gain period) or "v114" (adapted).
// Returns the worst differences; counts v1.14's wind-excess regulation cases separately.
struct NpfgPass {
  Worst lat_accel, course, heading, airspeed, period, ff, track_error, roll;
  int regulated = 0;          // v1.14 regulates excess wind (not in leeway): compared apart
  int regulated_matched = 0;  // ... where v1.14's airspeed reference is |w x b| or V_max
  int regulated_same_accel = 0;
  int compared = 0;
};

template <class S>
NpfgPass npfg_pass(const Table& t, bool v114, bool own_geometry) {
  using V = Vector2<S>;
  const Npfg<S> npfg = px4_npfg<S>(v114 ? NpfgGainPeriod::adapted : NpfgGainPeriod::nominal);
  NpfgPass w;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const PathPoint<S> pp = path_point<S>(t, r, own_geometry);
    const V vg(S(t.at(r, "vg_n")), S(t.at(r, "vg_e")));
    const V wind(S(t.at(r, "wind_n")), S(t.at(r, "wind_e")));
    NpfgOutput<S> o;
    REQUIRE(npfg.update(pp, vg, wind, o) == Status::ok);
    const double a = double(o.lateral_accel);
    // The lateral acceleration is feedback plus feed-forward, which can nearly cancel on an
    // orbit: its relative difference is taken to the larger of the total and the file's
    // feed-forward (the same in both references).
    const double ff_ref = double(t.at(r, "split_lat_accel_ff"));
    const double course = double(o.course.course_command());
    const double heading = double(o.heading.heading_command());
    const double va = double(o.heading.airspeed_reference);
    if (v114) {
      // v1.14's wind-excess regulation (refAirVelocity with NPFG_WIND_REG 1): with the bearing's
      // along-wind component at least the minimum ground speed (5 m/s) and the bearing
      // infeasible at the nominal airspeed (|w x b| >= 15 m/s), v1.14 flies perpendicular to
      // the bearing at |w x b| (feasible at V_max) or the infeasible law at V_max; leeway (and
      // the newer split) the infeasible law at the nominal airspeed. The bearing is the file's.
      const double b = double(t.at(r, "v114_bearing"));
      const double wn = double(wind(0)), we = double(wind(1));
      const double wd = wn * std::cos(b) + we * std::sin(b);
      const double wc = std::abs(wn * std::sin(b) - we * std::cos(b));
      if (wd >= 5.0 && wc >= 15.0) {
        ++w.regulated;
        const double expected = wc < 20.0 ? wc : 20.0;
        if (rel_diff(double(t.at(r, "v114_airspeed_ref")), expected) <= 1e-4 && rel_diff(va, 15.0) <= 1e-6) {
          ++w.regulated_matched;
        }
        if (rel_diff(a, double(t.at(r, "v114_lat_accel")), ff_ref) <= 1e-4) ++w.regulated_same_accel;
        // The course stage is common to both: it still matches.
        w.course.add(angle_diff(course, b), r);
        continue;
      }
      ++w.compared;
      w.lat_accel.add(rel_diff(a, double(t.at(r, "v114_lat_accel")), ff_ref), r);
      w.course.add(angle_diff(course, double(t.at(r, "v114_bearing"))), r);
      w.heading.add(angle_diff(heading, double(t.at(r, "v114_heading_ref"))), r);
      w.airspeed.add(rel_diff(va, double(t.at(r, "v114_airspeed_ref"))), r);
      w.period.add(rel_diff(double(o.course.adapted_period), double(t.at(r, "v114_adapted_period"))), r);
      w.track_error.add(std::abs(double(o.course.cross_track) - double(t.at(r, "v114_track_error"))), r);
      w.roll.add(std::abs(double(o.roll_setpoint) - double(t.at(r, "v114_roll_sp"))), r);
    } else {
      ++w.compared;
      w.lat_accel.add(rel_diff(a, double(t.at(r, "split_lat_accel")), ff_ref), r);
      w.course.add(angle_diff(course, double(t.at(r, "split_course_sp"))), r);
      w.heading.add(angle_diff(heading, double(t.at(r, "split_heading_sp"))), r);
      w.airspeed.add(rel_diff(va, double(t.at(r, "split_airspeed_sp"))), r);
      w.period.add(rel_diff(double(o.course.adapted_period), double(t.at(r, "split_adapted_period"))), r);
      w.ff.add(rel_diff(double(o.course.lateral_accel_ff), double(t.at(r, "split_lat_accel_ff"))), r);
    }
  }
  return w;
}

void report(const char* what, const NpfgPass& w) {
  std::printf(
      "%s: compared %d, worst lat_accel %.3g (row %ld), course %.3g rad, heading %.3g rad (row %ld), "
      "airspeed %.3g, period %.3g, ff %.3g, track error %.3g m, roll %.3g rad; regulated %d (%d as expected, %d "
      "with the same lat_accel)\n",
      what, w.compared, w.lat_accel.value, w.lat_accel.row, w.course.value, w.heading.value, w.heading.row,
      w.airspeed.value, w.period.value, w.ff.value, w.track_error.value, w.roll.value, w.regulated,
      w.regulated_matched, w.regulated_same_accel);
}

}  // namespace

TEMPLATE_TEST_CASE("NPFG reproduces PX4's NPFG on the px4 reference cases", "[guidance][npfg][px4]", float, double) {
  using S = TestType;
  LEEWAY_REQUIRE_DATA_SET(px4, "px4");
  const Table t = read_table(px4 + "/npfg/cases.csv");
  REQUIRE(t.rows.size() == 20000);

  {  // the file's path points
    // The newer split, default gain period (NPFG_PERIOD): every case within 1e-4 relative
    // (1 m/s^2, m/s or s as the smallest scale; the lateral acceleration relative to the larger
    // of itself and its feed-forward part) in lateral acceleration, feed-forward, airspeed
    // setpoint and adapted period, and within 1e-4 rad in course and heading setpoints.
    const NpfgPass split = npfg_pass<S>(t, false, false);
    report("split, file geometry", split);
    CHECK(split.compared == 20000);
    CHECK(split.lat_accel.value <= 1e-4);
    CHECK(split.ff.value <= 1e-4);
    CHECK(split.airspeed.value <= 1e-4);
    CHECK(split.period.value <= 1e-4);
    CHECK(split.course.value <= 1e-4);
    CHECK(split.heading.value <= 1e-4);
    // v1.14 with the adapted gain period: the same on every case outside the wind-excess
    // regulation class; inside it, v1.14's airspeed reference is |w x b| or V_max and leeway's
    // the nominal 15 m/s on every case (the class is the README's "known difference").
    const NpfgPass v114 = npfg_pass<S>(t, true, false);
    report("v1.14, file geometry", v114);
    CHECK(v114.compared + v114.regulated == 20000);
    CHECK(v114.lat_accel.value <= 1e-4);
    CHECK(v114.airspeed.value <= 1e-4);
    CHECK(v114.period.value <= 1e-4);
    CHECK(v114.course.value <= 1e-4);
    CHECK(v114.heading.value <= 1e-4);
    CHECK(v114.track_error.value <= 1e-3);  // float: 1e-4 relative of up to 2 km
    CHECK(v114.roll.value <= 1e-4);
    CHECK(v114.regulated_matched == v114.regulated);
    CHECK(v114.regulated > 0);
  }

  {  // leeway's own line and orbit geometry
    // From A, B (line) or centre, radius, direction (orbit), leeway's LinePath / OrbitPath
    // compute the path point themselves. In float the tangent and cross-track of a position
    // km from A carry rounding of a few ulp of 1 km (6e-5 m): the track error differs by up to
    // 1e-3 m and the commands by up to the bounds below; in double only PX4's float rounding
    // of its own path point remains. Bounds: 1e-3 relative, 1e-3 rad (float); 1e-4 (double).
    const double tol = sizeof(S) == sizeof(float) ? 1e-3 : 1e-4;
    const NpfgPass split = npfg_pass<S>(t, false, true);
    report("split, own geometry", split);
    CHECK(split.lat_accel.value <= tol);
    CHECK(split.ff.value <= tol);
    CHECK(split.airspeed.value <= tol);
    CHECK(split.course.value <= tol);
    CHECK(split.heading.value <= tol);
    const NpfgPass v114 = npfg_pass<S>(t, true, true);
    report("v1.14, own geometry", v114);
    CHECK(v114.lat_accel.value <= tol);
    CHECK(v114.course.value <= tol);
    CHECK(v114.track_error.value <= 1e-3);
    CHECK(v114.regulated_matched == v114.regulated);
  }
}

TEMPLATE_TEST_CASE("L1 with ECL's options reproduces ECL's L1 on the px4 reference cases", "[guidance][l1][px4]",
                   float, double) {
  using S = TestType;
  using V = Vector2<S>;
  LEEWAY_REQUIRE_DATA_SET(px4, "px4");
  const Table t = read_table(px4 + "/l1/cases.csv");
  REQUIRE(t.rows.size() == 20000);
  // The README's settings: period 20 s, damping 0.75, no integrator; ECL's options: back to B
  // past B, eta_1 up to 90 deg.
  L1Guidance<S> l1;
  typename L1Guidance<S>::Params p;
  p.period = S(20);
  p.damping = S(0.75);
  p.xtrack_i_gain = S(0);
  p.past_end = L1PastEnd::turn_back;
  p.max_capture_angle = half_pi<S>;
  REQUIRE(l1.set_params(p) == Status::ok);
  Worst accel, bearing, xtrack;  // xtrack: in float ulp of the largest coordinate
  int mode_mismatch = 0, lines = 0, clamp_cases = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const V pos(S(t.at(r, "pos_n")), S(t.at(r, "pos_e")));
    const V vg(S(t.at(r, "vg_n")), S(t.at(r, "vg_e")));
    L1Output<S> o;
    double file_xtrack;
    if (t.at(r, "path") == 0.0f) {
      ++lines;
      LinePath<S> line;
      line.a = V(S(t.at(r, "line_a_n")), S(t.at(r, "line_a_e")));
      line.b = V(S(t.at(r, "line_b_n")), S(t.at(r, "line_b_e")));
      REQUIRE(l1.update_line(pos, vg, line, S(0.1), o) == Status::ok);
      file_xtrack = double(o.cross_track);  // both: AB x AP, positive right of A -> B
    } else {
      OrbitPath<S> orbit;
      orbit.center = V(S(t.at(r, "orbit_c_n")), S(t.at(r, "orbit_c_e")));
      orbit.radius = S(t.at(r, "orbit_radius"));
      orbit.direction = t.at(r, "orbit_dir") > 0.0f ? 1 : -1;
      REQUIRE(l1.update_orbit(pos, vg, orbit, S(0.1), o) == Status::ok);
      file_xtrack = -double(orbit.direction) * double(o.cross_track);  // ECL: |P - C| - R
      if (o.orbit_captured != (t.at(r, "circle_mode") != 0.0f)) ++mode_mismatch;
      if (t.at(r, "branch") == 1.0f) ++clamp_cases;
    }
    accel.add(std::abs(double(o.lateral_accel) - double(t.at(r, "lat_accel"))), r);
    bearing.add(angle_diff(std::atan2(double(o.nav_direction(1)), double(o.nav_direction(0))),
                           double(t.at(r, "nav_bearing"))),
                r);
    // PX4 computes the cross-track error in float from coordinates of up to a few km (the unit
    // AB, differences, two products and a difference, each rounded): a few ulp of the largest
    // coordinate (one ulp is 1.2e-4 m between 1 and 2 km). Measured: 4 (float), 3.2 (double).
    double scale = std::fmax(std::abs(double(pos(0))), std::abs(double(pos(1))));
    for (const char* c : {"line_a_n", "line_a_e", "line_b_n", "line_b_e", "orbit_c_n", "orbit_c_e", "orbit_radius"}) {
      if (std::isfinite(t.at(r, c))) scale = std::fmax(scale, std::abs(double(t.at(r, c))));
    }
    const double ulp = std::ldexp(1.0, std::ilogb(std::fmax(scale, 1.0)) - 23);
    xtrack.add(std::abs(file_xtrack - double(t.at(r, "xtrack"))) / ulp, r);
  }
  std::printf("L1 (ECL options): worst lat_accel %.3g m/s^2 (row %ld), nav_bearing %.3g rad (row %ld), xtrack %.3g ulp; "
              "circle-mode mismatches %d; %d lines, %d orbits with the wrong-way clamp\n",
              accel.value, accel.row, bearing.value, bearing.row, xtrack.value, mode_mismatch, lines, clamp_cases);
  CHECK(lines == 9901);         // README section 3
  CHECK(clamp_cases == 1240);   // ... the wrong-way clamp active
  CHECK(accel.value <= 1e-4);   // m/s^2, every case
  CHECK(bearing.value <= 1e-4);  // rad
  CHECK(xtrack.value <= 8.0);  // float ulp of the largest coordinate
  CHECK(mode_mismatch == 0);
}
