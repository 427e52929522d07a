// The installed package's version (leewayConfigVersion.cmake, passed in as LEEWAY_PACKAGE_VERSION
// and its parts) agrees with include/leeway/version.hpp: a mismatch fails the build.
#include <cstdio>

#include <leeway/version.hpp>

namespace {
constexpr bool same(const char* a, const char* b) { return *a == *b && (*a == '\0' || same(a + 1, b + 1)); }
}  // namespace

static_assert(same(LEEWAY_VERSION_STRING, LEEWAY_PACKAGE_VERSION),
              "leeway/version.hpp and the package's leewayConfigVersion.cmake disagree");
static_assert(LEEWAY_VERSION_MAJOR == LEEWAY_PACKAGE_VERSION_MAJOR && LEEWAY_VERSION_MINOR == LEEWAY_PACKAGE_VERSION_MINOR &&
                  LEEWAY_VERSION_PATCH == LEEWAY_PACKAGE_VERSION_PATCH,
              "the version numbers of leeway/version.hpp and of the package disagree");
static_assert(same(leeway::version_string(), LEEWAY_PACKAGE_VERSION), "version_string()");
static_assert(leeway::version_number() == LEEWAY_PACKAGE_VERSION_MAJOR * 10000L + LEEWAY_PACKAGE_VERSION_MINOR * 100L +
                                              LEEWAY_PACKAGE_VERSION_PATCH,
              "version_number()");

int main() {
  std::printf("leeway version %s: header and package agree\n", leeway::version_string());
  return 0;
}
