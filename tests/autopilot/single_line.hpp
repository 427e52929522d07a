// A mission of one imaging line from the origin toward north, for the autopilot tests.
#pragma once

#include "leeway/guidance/survey.hpp"

namespace leeway::test {

template <class S>
SurveyPlan<S, 8> single_line(S length) {
  SurveyPlan<S, 8> plan;
  plan.count = 1;
  plan.line_count = 1;
  plan.segments[0].kind = SurveySegment<S>::Kind::line;
  plan.segments[0].imaging = true;
  plan.segments[0].line.a = Vector2<S>(S(0), S(0));
  plan.segments[0].line.b = Vector2<S>(length, S(0));
  return plan;
}

}  // namespace leeway::test
