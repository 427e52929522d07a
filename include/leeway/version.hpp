// The library version: the single source of it (the top-level CMakeLists.txt reads these three
// macros for project(VERSION), so the installed package's leewayConfigVersion.cmake and
// leeway.pc agree with the header by construction). Semantic versioning; breaking changes are
// listed in CHANGELOG.md.
#pragma once

#define LEEWAY_VERSION_MAJOR 0
#define LEEWAY_VERSION_MINOR 1
#define LEEWAY_VERSION_PATCH 0
#define LEEWAY_VERSION_STRING "0.1.0"

namespace leeway {

/// The major version (LEEWAY_VERSION_MAJOR).
constexpr int version_major() noexcept { return LEEWAY_VERSION_MAJOR; }
/// The minor version (LEEWAY_VERSION_MINOR).
constexpr int version_minor() noexcept { return LEEWAY_VERSION_MINOR; }
/// The patch version (LEEWAY_VERSION_PATCH).
constexpr int version_patch() noexcept { return LEEWAY_VERSION_PATCH; }
/// "major.minor.patch" (LEEWAY_VERSION_STRING).
constexpr const char* version_string() noexcept { return LEEWAY_VERSION_STRING; }
/// The version as one comparable number: major * 10000 + minor * 100 + patch.
constexpr long version_number() noexcept {
  return LEEWAY_VERSION_MAJOR * 10000L + LEEWAY_VERSION_MINOR * 100L + LEEWAY_VERSION_PATCH;
}

}  // namespace leeway
