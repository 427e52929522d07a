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

# The demo run by `cmake --workflow --preset demo`: the gentle survey flown with every wind
# source and guidance law over 10 seeds; table on the terminal, plots and logs in the build tree.
set(LEEWAY_DEMO_OUT "${PROJECT_BINARY_DIR}/demo" CACHE PATH "where the demo writes its outputs")
add_custom_target(run_demo
  COMMAND fixed_wing_loop --scenario gentle --runs 10 --out "${LEEWAY_DEMO_OUT}"
  DEPENDS fixed_wing_loop
  USES_TERMINAL
  VERBATIM)
