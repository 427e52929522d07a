# Runs a self-test ELF in QEMU: passes only when the exit status is 0 AND the output closes
# with "N passed, 0 failed" AND no line reports FAIL or FAULT.
include(${CMAKE_CURRENT_LIST_DIR}/LeewayQemu.cmake)
leeway_run_qemu(ELF ${ELF} RESULT rc OUTPUT out)
message("${out}")
if(NOT "${rc}" STREQUAL "0")
  message(FATAL_ERROR "exit status ${rc}")
endif()
if(NOT out MATCHES "(^|\n)[0-9]+ passed, 0 failed\n?$" OR out MATCHES "FAIL|FAULT")
  message(FATAL_ERROR "the closing line is not 'N passed, 0 failed', or a check failed")
endif()
