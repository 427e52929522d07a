#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "leeway/guidance/survey.hpp"
#include "support/no_alloc.hpp"

using namespace leeway;

namespace {

// Checks that consecutive segments join in position and tangent, that every arc's radius is
// at least r_min, that the imaging lines are parallel at the spacing, and that every sample
// point of the polygon lies within spacing / 2 (+ tol) of an imaging line.
template <class S, int M>
void check_plan(const SurveyPlan<S, M>& plan, const Vector2<S>* poly, int n, const SurveyParams<S>& params,
                double r_min, double tol) {
  using V = Vector2<S>;
  REQUIRE(plan.count > 0);
  auto tangent_at_start = [](const SurveySegment<S>& s) -> V {
    return s.kind == SurveySegment<S>::Kind::line ? V((s.line.b - s.line.a).normalized())
                                                   : s.arc.tangent_at(s.arc.start_angle);
  };
  auto tangent_at_end = [](const SurveySegment<S>& s) -> V {
    return s.kind == SurveySegment<S>::Kind::line
               ? V((s.line.b - s.line.a).normalized())
               : s.arc.tangent_at(s.arc.start_angle + S(s.arc.orbit.direction) * s.arc.sweep);
  };
  const V ux(std::cos(params.line_heading), std::sin(params.line_heading));
  const V uy(-ux(1), ux(0));
  int lines = 0;
  double prev_offset = 0.0;
  for (int i = 0; i < plan.count; ++i) {
    const SurveySegment<S>& s = plan.segments[i];
    CHECK(double(s.length()) > 0.0);
    if (s.kind == SurveySegment<S>::Kind::arc) {
      CHECK(double(s.arc.orbit.radius) >= r_min * (1.0 - 2e-6));  // float rounding of R only
      CHECK(s.arc.sweep > S(0));
    }
    if (s.imaging) {
      const V dir = (s.line.b - s.line.a).normalized();
      CHECK(std::abs(double(dir.dot(ux))) == Approx(1.0).epsilon(1e-5));  // along the line heading
      const double offset = double((s.line.a - poly[0]).dot(uy));
      if (lines > 0) CHECK(offset - prev_offset == Approx(double(params.line_spacing)).epsilon(1e-4));
      prev_offset = offset;
      ++lines;
    }
    if (i + 1 < plan.count) {
      const SurveySegment<S>& t = plan.segments[i + 1];
      CHECK(double((s.end() - t.start()).norm()) < tol);
      CHECK(double(tangent_at_end(s).dot(tangent_at_start(t))) == Approx(1.0).epsilon(1e-4));
    }
  }
  CHECK(lines == plan.line_count);
  // Coverage: sample the polygon's bounding box on a 7 m grid, keep the inside points.
  double nmin = 1e300, nmax = -1e300, emin = 1e300, emax = -1e300;
  for (int i = 0; i < n; ++i) {
    nmin = std::fmin(nmin, double(poly[i](0)));
    nmax = std::fmax(nmax, double(poly[i](0)));
    emin = std::fmin(emin, double(poly[i](1)));
    emax = std::fmax(emax, double(poly[i](1)));
  }
  int inside = 0;
  double worst = 0.0;
  for (double pn = nmin; pn <= nmax; pn += 7.0) {
    for (double pe = emin; pe <= emax; pe += 7.0) {
      int pos = 0, neg = 0;  // a point is inside a convex polygon when no edge sees it on the other side
      for (int i = 0; i < n; ++i) {
        const Vector2<double> a = poly[i].template cast<double>(), b = poly[(i + 1) % n].template cast<double>();
        const double cr = (b(0) - a(0)) * (pe - a(1)) - (b(1) - a(1)) * (pn - a(0));
        pos += cr > 1e-9 ? 1 : 0;
        neg += cr < -1e-9 ? 1 : 0;
      }
      if (pos > 0 && neg > 0) continue;
      ++inside;
      double best = 1e300;
      for (int i = 0; i < plan.count; ++i) {
        const SurveySegment<S>& s = plan.segments[i];
        if (!s.imaging) continue;
        const Vector2<double> a = s.line.a.template cast<double>(), b = s.line.b.template cast<double>();
        const Vector2<double> ab = b - a, ap = Vector2<double>(pn, pe) - a;
        const double u = std::fmin(1.0, std::fmax(0.0, ap.dot(ab) / ab.squaredNorm()));
        best = std::fmin(best, (ap - u * ab).norm());
      }
      worst = std::fmax(worst, best);
    }
  }
  CHECK(inside > 50);
  CHECK(worst <= 0.5 * double(params.line_spacing) + tol);
}

}  // namespace

TEMPLATE_TEST_CASE("survey of a rectangle, wide spacing: U-turns of radius R_min", "[guidance][survey]", float,
                   double) {
  using S = TestType;
  SurveyParams<S> params;
  params.line_spacing = S(80);
  params.line_heading = deg_to_rad(S(30));
  params.ground_speed = S(18);
  params.bank_limit = deg_to_rad(S(30));  // R_min = 324 / (9.80665 tan 30 deg) = 57.2249 m
  params.line_spacing = S(120);           // d = 120 >= 2 R_min = 114.4: quarter, straight, quarter
  SurveyPlan<S, 64> plan;
  REQUIRE_NO_ALLOCATION({
    REQUIRE(plan_survey_rectangle(Vector2<S>(S(0), S(0)), S(800), S(590), params, plan) == Status::ok);
  });
  CHECK(double(plan.turn_radius) == Approx(57.2249).epsilon(1e-4));
  // Width 590 m at 120 m: ceil(4.92) = 5 lines, the outer ones 55 m inside the edges.
  CHECK(plan.line_count == 5);
  CHECK(plan.count == 5 + 4 * 3);
  const Vector2<S> ux(std::cos(params.line_heading), std::sin(params.line_heading));
  const Vector2<S> uy(-ux(1), ux(0));
  const Vector2<S> poly[4] = {Vector2<S>(S(0), S(0)), S(800) * ux, S(800) * ux + S(590) * uy, S(590) * uy};
  check_plan(plan, poly, 4, params, 324.0 / (9.80665 * std::tan(30.0 * 3.14159265358979 / 180.0)), 0.02);
  CHECK(double(plan.segments[0].line.a.dot(uy)) == Approx(55.0).epsilon(1e-4));
}

TEMPLATE_TEST_CASE("survey of a polygon, tight spacing: bulb turns never below R_min", "[guidance][survey]", float,
                   double) {
  using S = TestType;
  using V = Vector2<S>;
  SurveyParams<S> params;
  params.line_spacing = S(40);  // d = 40 < 2 R_min
  params.line_heading = deg_to_rad(S(-20));
  params.ground_speed = S(20);
  params.bank_limit = deg_to_rad(S(35));  // R_min = 400 / (9.80665 tan 35 deg) = 58.2522 m
  params.overshoot = S(10);
  // A convex pentagon, clockwise in (north, east) axes.
  const V poly[5] = {V(S(0), S(0)), V(S(300), S(50)), V(S(400), S(350)), V(S(150), S(500)), V(S(-50), S(250))};
  SurveyPlan<S, 128> plan;
  REQUIRE_NO_ALLOCATION({ REQUIRE(plan_survey(poly, 5, params, plan) == Status::ok); });
  CHECK(double(plan.turn_radius) == Approx(58.2522).epsilon(1e-4));
  CHECK(plan.count == plan.line_count + 2 * (plan.line_count - 1));  // two arcs per bulb turn
  check_plan(plan, poly, 5, params, 400.0 / (9.80665 * std::tan(35.0 * 3.14159265358979 / 180.0)), 0.05);
}

TEMPLATE_TEST_CASE("survey rejects bad input and keeps the plan", "[guidance][survey]", float, double) {
  using S = TestType;
  using V = Vector2<S>;
  SurveyParams<S> params;
  SurveyPlan<S, 8> plan;
  plan.count = 3;
  const V concave[4] = {V(S(0), S(0)), V(S(100), S(50)), V(S(0), S(100)), V(S(50), S(50))};
  CHECK(plan_survey(concave, 4, params, plan) == Status::degenerate_geometry);
  const V line[3] = {V(S(0), S(0)), V(S(100), S(0)), V(S(200), S(0))};
  CHECK(plan_survey(line, 3, params, plan) == Status::degenerate_geometry);
  CHECK(plan_survey(line, 2, params, plan) == Status::rejected_out_of_range);
  const V bad[3] = {V(S(0), S(0)), V(std::numeric_limits<S>::quiet_NaN(), S(0)), V(S(0), S(100))};
  CHECK(plan_survey(bad, 3, params, plan) == Status::rejected_non_finite);
  params.line_spacing = S(0);
  CHECK(plan_survey_rectangle(V(S(0), S(0)), S(100), S(100), params, plan) == Status::invalid_params);
  params.line_spacing = S(10);  // 100 m wide: 10 lines, 37 segments > 8
  CHECK(plan_survey_rectangle(V(S(0), S(0)), S(100), S(100), params, plan) == Status::capacity_exceeded);
  CHECK(plan.count == 3);
}
