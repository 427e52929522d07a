# Settings for leeway's own targets (tests, examples, benchmarks); never exported.

# Warnings are errors for our own code. Eigen, Catch2, Google Benchmark and CLI11 come in as
# system includes, so their headers do not trip these.
add_library(leeway_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(leeway_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion
    -Wold-style-cast -Wnon-virtual-dtor -Wcast-align -Wnull-dereference -Wformat=2
    -Wimplicit-fallthrough -Werror)
endif()

# leeway::dev: the library plus our warnings, for every target of ours.
add_library(leeway_dev INTERFACE)
target_link_libraries(leeway_dev INTERFACE leeway::leeway leeway_warnings)
add_library(leeway::dev ALIAS leeway_dev)
