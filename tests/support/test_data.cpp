// LEEWAY_DATA_DIR and the skip-or-fail rule for absent third-party data (test_data.hpp).
#include "support/test_data.hpp"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include <catch2/catch.hpp>

#ifndef LEEWAY_DATA_DIR_DEFAULT
#error "LEEWAY_DATA_DIR_DEFAULT must be defined by the build (tests/CMakeLists.txt)"
#endif

namespace leeway::test {
namespace {

const char* describe(const char* name) {
  if (std::strcmp(name, "alfa") == 0)
    return "the ALFA fixed-wing flights (CMU AirLab ALFA dataset, Keipour, Mousaei and Scherer, IJRR 2021)";
  if (std::strcmp(name, "px4") == 0)
    return "PX4 v1.14's own outputs (WindEstimator, NPFG, L1) on recorded inputs";
  if (std::strcmp(name, "ulog") == 0) return "real PX4 ULog files with what PX4's parser pyulog reads from them";
  return "an unknown data set";
}

bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::strcmp(ci, "true") == 0;
}

}  // namespace

std::string data_root() {
  const char* env = std::getenv("LEEWAY_DATA_DIR");
  if (env != nullptr && *env != '\0') return env;
  return LEEWAY_DATA_DIR_DEFAULT;
}

std::string data_set(const char* name) {
  const std::filesystem::path dir = std::filesystem::path(data_root()) / name;
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) return dir.string();
  const std::string what = std::string("data set '") + name + "' (" + describe(name) + ") not found at " +
                           dir.string() + "; set LEEWAY_DATA_DIR to the folder that holds alfa/, px4/ and ulog/ (docs/data.md)";
  if (under_ci()) FAIL("CI=true requires every data set: " << what);
  std::cout << "LEEWAY_SKIP: " << what << std::endl;
  return {};
}

}  // namespace leeway::test
