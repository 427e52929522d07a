# A tiny consumer of leeway, built three ways by run_package_test.cmake:
#   LEEWAY_CONSUME=installed     find_package(leeway CONFIG REQUIRED) from an install prefix
#   LEEWAY_CONSUME=subdirectory  add_subdirectory(<leeway source>)
#   LEEWAY_CONSUME=fetchcontent  FetchContent with SOURCE_DIR pointing at the leeway source
cmake_minimum_required(VERSION 3.21)
project(leeway_consumer LANGUAGES CXX)

set(LEEWAY_CONSUME "installed" CACHE STRING "how to bring leeway in")
if(LEEWAY_CONSUME STREQUAL "installed")
  find_package(leeway CONFIG REQUIRED)
  if(NOT leeway_VERSION VERSION_GREATER_EQUAL 0.1)
    message(FATAL_ERROR "unexpected leeway version ${leeway_VERSION}")
  endif()
elseif(LEEWAY_CONSUME STREQUAL "subdirectory")
  add_subdirectory(${LEEWAY_SOURCE_DIR} leeway)
elseif(LEEWAY_CONSUME STREQUAL "fetchcontent")
  include(FetchContent)
  FetchContent_Declare(leeway SOURCE_DIR ${LEEWAY_SOURCE_DIR})
  FetchContent_MakeAvailable(leeway)
else()
  message(FATAL_ERROR "unknown LEEWAY_CONSUME=${LEEWAY_CONSUME}")
endif()

# A consumer pays for nothing but the headers: none of leeway's own targets exist here.
foreach(t leeway_dev leeway_test_support leeway_test_core leeway_selftest_host)
  if(TARGET ${t})
    message(FATAL_ERROR "consumer build defines leeway's internal target ${t}")
  endif()
endforeach()

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE leeway::leeway)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(consumer PRIVATE -Wall -Wextra -Wconversion -Werror)
endif()
