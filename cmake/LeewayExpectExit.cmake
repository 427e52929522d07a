# Runs ELF in QEMU and fails unless its exit status equals EXPECT.
include(${CMAKE_CURRENT_LIST_DIR}/LeewayQemu.cmake)
leeway_run_qemu(ELF ${ELF} RESULT rc OUTPUT out)
message(STATUS "exit status ${rc}: ${out}")
if(NOT "${rc}" STREQUAL "${EXPECT}")
  message(FATAL_ERROR "expected exit status ${EXPECT}, got ${rc}")
endif()
