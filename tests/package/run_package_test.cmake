# Installs leeway from LEEWAY_BINARY_DIR into a prefix under WORK_DIR, then configures, builds
# and runs the consumer in tests/package three ways, and checks leeway.pc with pkg-config.
# Everything is written under WORK_DIR (inside the build tree).
cmake_minimum_required(VERSION 3.21)

foreach(v LEEWAY_SOURCE_DIR LEEWAY_BINARY_DIR WORK_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_package_test.cmake needs -D${v}=...")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run(${CMAKE_COMMAND} --install "${LEEWAY_BINARY_DIR}" --prefix "${prefix}")
foreach(f include/leeway/leeway.hpp include/leeway/core/status.hpp
          share/leeway/cmake/leewayConfig.cmake share/leeway/cmake/leewayConfigVersion.cmake
          share/leeway/cmake/leewayTargets.cmake share/pkgconfig/leeway.pc)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "install is missing ${f}")
  endif()
endforeach()
# ARCH_INDEPENDENT: the version file must accept a 32-bit (Cortex-M) consumer.
set(CMAKE_SIZEOF_VOID_P 4)
set(PACKAGE_FIND_VERSION 0.1)
set(PACKAGE_FIND_VERSION_MAJOR 0)
include("${prefix}/share/leeway/cmake/leewayConfigVersion.cmake")
if(PACKAGE_VERSION_UNSUITABLE OR NOT PACKAGE_VERSION_COMPATIBLE)
  message(FATAL_ERROR "the installed version file rejects a 32-bit consumer")
endif()
unset(CMAKE_SIZEOF_VOID_P)

foreach(mode installed subdirectory fetchcontent)
  set(bin "${WORK_DIR}/consumer-${mode}")
  run(${CMAKE_COMMAND} -S "${LEEWAY_SOURCE_DIR}/tests/package" -B "${bin}" -G "${GENERATOR}"
      -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release
      -DLEEWAY_CONSUME=${mode} -DLEEWAY_SOURCE_DIR=${LEEWAY_SOURCE_DIR}
      -DCMAKE_PREFIX_PATH=${prefix} -DFETCHCONTENT_FULLY_DISCONNECTED=ON)
  run(${CMAKE_COMMAND} --build "${bin}")
  run("${bin}/consumer")
  message(STATUS "${mode}: ${last_output}")
endforeach()

find_program(PKG_CONFIG_EXECUTABLE pkg-config)
if(PKG_CONFIG_EXECUTABLE)
  set(ENV{PKG_CONFIG_PATH} "${prefix}/share/pkgconfig")
  run(${PKG_CONFIG_EXECUTABLE} --cflags leeway)
  string(STRIP "${last_output}" cflags)
  separate_arguments(cflag_list UNIX_COMMAND "${cflags}")
  list(GET cflag_list 0 first_include)
  string(REGEX REPLACE "^-I" "" first_include "${first_include}")
  file(REAL_PATH "${first_include}" got)
  file(REAL_PATH "${prefix}/include" want)
  if(NOT got STREQUAL want)
    message(FATAL_ERROR "pkg-config --cflags leeway gave '${cflags}', expected -I${want} first")
  endif()
  run(${CXX_COMPILER} ${cflag_list} "${LEEWAY_SOURCE_DIR}/tests/package/consumer.cpp" -o "${WORK_DIR}/consumer-pc")
  run("${WORK_DIR}/consumer-pc")
  message(STATUS "pkg-config: ${last_output}")
else()
  message(STATUS "pkg-config not found: leeway.pc not exercised")
endif()
