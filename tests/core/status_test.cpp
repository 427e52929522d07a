#include <cstring>
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "leeway/core/status.hpp"

using leeway::Status;

TEST_CASE("every Status has its own name", "[status]") {
  std::set<std::string> names;
  const auto n = static_cast<int>(Status::count_);
  for (int i = 0; i < n; ++i) {
    const char* s = leeway::to_string(static_cast<Status>(i));
    REQUIRE(s != nullptr);
    INFO("code " << i);
    CHECK(std::strcmp(s, "unknown") != 0);
    CHECK(std::strlen(s) > 1u);
    names.insert(s);
  }
  CHECK(names.size() == static_cast<std::size_t>(n));
  CHECK(std::string(leeway::to_string(Status::ok)) == "ok");
  CHECK(std::string(leeway::to_string(Status::count_)) == "unknown");
}

TEST_CASE("is_ok is true for ok only", "[status]") {
  CHECK(leeway::is_ok(Status::ok));
  for (int i = 1; i < static_cast<int>(Status::count_); ++i) {
    CHECK_FALSE(leeway::is_ok(static_cast<Status>(i)));
  }
}
