// Consumer of the leeway package: includes the umbrella header and checks one known answer.
#include <cmath>
#include <cstdio>

#include <leeway/leeway.hpp>

int main() {
  leeway::CourseSolution<double> sol;
  const leeway::Status st = leeway::heading_for_course(0.0, 20.0, leeway::Vector2<double>(0.0, 10.0), sol);
  const bool ok = st == leeway::Status::ok && std::abs(leeway::rad_to_deg(sol.heading) + 30.0) < 1e-9 &&
                  std::abs(sol.ground_speed - 17.320508075688775) < 1e-9;
  std::printf("leeway consumer: heading %.3f deg, ground speed %.3f m/s: %s\n", leeway::rad_to_deg(sol.heading),
              sol.ground_speed, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
