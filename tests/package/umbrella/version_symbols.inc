// The names leeway/version.hpp promises (see core_symbols.inc).
namespace uses_version {
static_assert(leeway::version_major() == LEEWAY_VERSION_MAJOR && leeway::version_minor() == LEEWAY_VERSION_MINOR &&
                  leeway::version_patch() == LEEWAY_VERSION_PATCH,
              "version accessors");
[[maybe_unused]] constexpr const char* version = leeway::version_string();            // version.hpp
}  // namespace uses_version
