# Google Benchmark micro-benchmarks: one executable per bench/*.cpp (bench_<name>). Built by the
# test preset, never run by it. Benchmarks are compiled without assertions whatever the build
# type, so their figures do not depend on the tree they come from.
find_package(benchmark REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src IN LISTS bench_sources)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(bench_${name} "${src}")
  target_include_directories(bench_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(bench_${name} PRIVATE leeway::dev benchmark::benchmark)
  target_compile_definitions(bench_${name} PRIVATE NDEBUG EIGEN_NO_DEBUG)
  target_compile_options(bench_${name} PRIVATE -O2)
  if(TARGET leeway_loop)
    target_link_libraries(bench_${name} PRIVATE leeway_loop CLI11::CLI11)
  endif()
endforeach()

# The closed-loop benchmark's CI mode: determinism and finite values over every cell.
if(LEEWAY_BUILD_TESTS AND TARGET bench_closed_loop)
  add_test(NAME "loop: closed-loop benchmark, quick mode" COMMAND bench_closed_loop --quick)
  set_tests_properties("loop: closed-loop benchmark, quick mode" PROPERTIES LABELS loop TIMEOUT 900)
endif()
