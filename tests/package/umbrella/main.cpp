// Links the umbrella checks (one translation unit per umbrella header) into one program.
#include <cstdio>

int umbrella_core();
int umbrella_optim();
int umbrella_filter();
int umbrella_wind();
int umbrella_guidance();
int umbrella_control();
int umbrella_autopilot();
int umbrella_sim();
int umbrella_leeway();

int main() {
  const int layers = umbrella_core() + umbrella_optim() + umbrella_filter() + umbrella_wind() + umbrella_guidance() +
                     umbrella_control() + umbrella_autopilot() + umbrella_sim() + umbrella_leeway();
  std::printf("umbrella headers: %d layer checks\n", layers);
  return layers == 16 ? 0 : 1;
}
