# leeway_loop: the host-only library shared by the examples, the benchmarks and the tests:
# CSV and SVG output, real-flight logs and the wind replay score, the closed-loop runner,
# scenarios and metrics, and the command-line vocabulary of the tools (CLI11). May allocate.
file(GLOB loop_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(leeway_loop STATIC ${loop_sources})
target_include_directories(leeway_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(leeway_loop PUBLIC leeway::dev)
find_package(Threads REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
target_link_libraries(leeway_loop PUBLIC Threads::Threads CLI11::CLI11)
