# The C++ snippets of README.md and docs/**/*.md compiled against the installed package, and the
# checker's own test on a fixture that holds a good, a broken and a reason-less block
# (run_snippet_test.cmake). Included by tests/CMakeLists.txt.
foreach(mode docs selftest)
  if(mode STREQUAL "docs")
    set(name "package: doc snippets")
  else()
    set(name "package: snippet checker")
  endif()
  add_test(NAME "${name}"
    COMMAND ${CMAKE_COMMAND}
      -DLEEWAY_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DLEEWAY_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/snippets-${mode}
      -DGENERATOR=${CMAKE_GENERATOR}
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DMODE=${mode}
      -P ${CMAKE_CURRENT_LIST_DIR}/run_snippet_test.cmake)
  set_tests_properties("${name}" PROPERTIES LABELS package TIMEOUT 600)
endforeach()
