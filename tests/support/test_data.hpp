// Third-party data for the tests (the ALFA flights, PX4's reference outputs, PX4 ULog samples):
// never part of the repository, found through one setting, LEEWAY_DATA_DIR (the environment
// variable, else the CMake cache variable of that name, default ../shared/data beside the
// checkout). docs/data.md says what each set is and where it comes from.
#pragma once

#include <string>

namespace leeway::test {

/// The folder of the data set `name` ("alfa", "px4" or "ulog") under LEEWAY_DATA_DIR. When the
/// folder is absent: under CI=true the calling test fails; otherwise a line starting with
/// "LEEWAY_SKIP:" that names the data set and where it comes from is printed (ctest reports the
/// test as skipped) and "" is returned.
std::string data_set(const char* name);

/// The LEEWAY_DATA_DIR in force: the environment variable if set and not empty, else the
/// configured default.
std::string data_root();

}  // namespace leeway::test

/// Declares `var`, the folder of data set `name`, or returns from the test case (skipped) when
/// it is absent. Use at the top of a TEST_CASE.
#define LEEWAY_REQUIRE_DATA_SET(var, name)                  \
  const std::string var = ::leeway::test::data_set(name);   \
  if (var.empty()) return
