// The guidance layer: paths (lines, orbits, arcs), the route with waypoint switching, survey
// patterns, geodetic conversion, and the guidance laws (L1, vector field, NPFG). Includes core only;
// the wind comes in as a plain vector argument.
#pragma once

#include "leeway/guidance/geodetic.hpp"
#include "leeway/guidance/l1_guidance.hpp"
#include "leeway/guidance/npfg.hpp"
#include "leeway/guidance/path.hpp"
#include "leeway/guidance/route.hpp"
#include "leeway/guidance/survey.hpp"
#include "leeway/guidance/vector_field.hpp"
