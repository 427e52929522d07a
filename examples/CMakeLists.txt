# leeway's examples (host only). Each examples/*.cpp becomes an executable of the same name,
# linked with the loop library (examples/loop) and CLI11.
find_package(CLI11 CONFIG REQUIRED)
add_subdirectory(loop)
file(GLOB example_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src IN LISTS example_sources)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE leeway::dev leeway_loop CLI11::CLI11)
endforeach()

# The demo run by `cmake --workflow --preset demo`. Until the simulated aircraft and the
# fixed-wing loop exist, it prints the crab table of a survey aircraft in wind.
set(LEEWAY_DEMO_OUT "${PROJECT_BINARY_DIR}/demo" CACHE PATH "where the demo writes its outputs")
add_custom_target(run_demo
  COMMAND ${CMAKE_COMMAND} -E make_directory "${LEEWAY_DEMO_OUT}"
  COMMAND crab_table --airspeed 16 --wind-speed 5 --wind-from 240 --out "${LEEWAY_DEMO_OUT}/crab_table.csv"
  DEPENDS crab_table
  USES_TERMINAL
  VERBATIM)
