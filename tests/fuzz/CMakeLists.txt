# libFuzzer harnesses (clang, -fsanitize=fuzzer,address,undefined: the `fuzz` preset). Every
# tests/fuzz/fuzz_<name>.cpp defining LLVMFuzzerTestOneInput becomes the executable fuzz_<name>
# and the ctest "fuzz: <name>", which runs it for LEEWAY_FUZZ_SECONDS (default 20, the CI mode)
# on a working corpus in the build tree seeded from tests/fuzz/corpus/fuzz_<name>/ (committed).
# A new harness is one new file (plus, optionally, its seed directory and host sources). Written to work both
# when included (project_include.cmake) and as a subdirectory: paths from CMAKE_CURRENT_LIST_DIR.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer); use the fuzz preset")
endif()
if(NOT TARGET leeway::dev)
  include(${PROJECT_SOURCE_DIR}/cmake/LeewayDevelopment.cmake)
endif()

# A harness of host-library code (examples/loop) names the sources it compiles in here, since
# the harnesses link only leeway::dev.
set(leeway_fuzz_host_sources_fuzz_ulog ${PROJECT_SOURCE_DIR}/examples/loop/ulog.cpp)

file(GLOB leeway_fuzz_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/fuzz_*.cpp")
foreach(source IN LISTS leeway_fuzz_sources)
  get_filename_component(harness ${source} NAME_WE)
  add_executable(${harness} ${source})
  target_link_libraries(${harness} PRIVATE leeway::dev)
  target_include_directories(${harness} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
  if(DEFINED leeway_fuzz_host_sources_${harness})
    target_sources(${harness} PRIVATE ${leeway_fuzz_host_sources_${harness}})
    target_include_directories(${harness} PRIVATE ${PROJECT_SOURCE_DIR}/examples/loop)
  endif()
  # The preset compiles with -fsanitize=fuzzer-no-link,address,undefined (so that CMake's own
  # test programs, which have a main(), still link); the harnesses link libFuzzer here.
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
  string(REGEX REPLACE "^fuzz_" "" short ${harness})
  add_test(NAME "fuzz: ${short}"
    COMMAND ${CMAKE_COMMAND}
      -DHARNESS=$<TARGET_FILE:${harness}>
      -DSEEDS=${CMAKE_CURRENT_LIST_DIR}/corpus/${harness}
      -DWORK=${CMAKE_BINARY_DIR}/tests/fuzz/corpus/${harness}
      -DARTIFACTS=${CMAKE_BINARY_DIR}/tests/fuzz/artifacts/${harness}
      -P ${CMAKE_CURRENT_LIST_DIR}/run_fuzz.cmake)
  set_tests_properties("fuzz: ${short}" PROPERTIES LABELS fuzz)
endforeach()
