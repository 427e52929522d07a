// Stub of PX4's ScheduledWorkItem: a work-queue item run at an interval (Run() each period).
#pragma once
#include <cstdint>

namespace px4 {

struct wq_config_t {
  const char* name;
  std::uint16_t stacksize;
  std::int8_t relative_priority;
};

namespace wq_configurations {
extern const wq_config_t nav_and_controllers;
extern const wq_config_t hp_default;
extern const wq_config_t lp_default;
}  // namespace wq_configurations

class ScheduledWorkItem {
 public:
  ScheduledWorkItem(const char* name, const wq_config_t& config);
  virtual ~ScheduledWorkItem();
  void ScheduleOnInterval(std::uint32_t interval_us, std::uint32_t delay_us = 0);
  void ScheduleNow();
  void ScheduleClear();

 protected:
  virtual void Run() = 0;
};

}  // namespace px4
