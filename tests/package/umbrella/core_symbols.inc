// One name from every header leeway/core.hpp promises (included after an umbrella, never on
// its own: a header dropped from the umbrella leaves its name undeclared).
namespace uses_core {
using angles = decltype(leeway::wrap_pi(1.0));                      // core/angles.hpp
using geometry = leeway::LineProjection<double>;                    // core/geometry.hpp
using random = leeway::Pcg32;                                       // core/random.hpp
using rotation = leeway::Euler<double>;                             // core/rotation.hpp
using scalar = decltype(leeway::clamp(1.0, 0.0, 2.0));              // core/scalar.hpp
constexpr bool status = leeway::is_ok(leeway::Status::ok);          // core/status.hpp
using velocity_triangle = leeway::CourseSolution<double>;           // core/velocity_triangle.hpp
static_assert(status, "Status::ok is ok");
}  // namespace uses_core
