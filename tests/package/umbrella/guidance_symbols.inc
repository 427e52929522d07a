// One name from every header leeway/guidance.hpp promises (see core_symbols.inc).
namespace uses_guidance {
using geodetic = leeway::LocalFrame<double>;                        // guidance/geodetic.hpp
using l1_guidance = leeway::L1Guidance<double>;                     // guidance/l1_guidance.hpp
using npfg = leeway::Npfg<double>;                                  // guidance/npfg.hpp
using path = leeway::LinePath<double>;                              // guidance/path.hpp
using route = leeway::Route<double, 8>;                             // guidance/route.hpp
using survey = leeway::SurveyParams<double>;                        // guidance/survey.hpp
using vector_field = leeway::VectorFieldGuidance<double>;           // guidance/vector_field.hpp
}  // namespace uses_guidance
