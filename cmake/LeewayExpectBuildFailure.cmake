# Builds TARGET in BUILD_DIR and passes only if the build FAILS with output matching EXPECT
# (so a probe that fails for an unrelated reason, a typo say, does not count as caught).
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${TARGET}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "${TARGET} built, but the link guard should have rejected it")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT}")
  message(FATAL_ERROR "${TARGET} failed, but not with '${EXPECT}':\n${out}${err}")
endif()
message(STATUS "${TARGET} rejected as expected ('${EXPECT}')")
