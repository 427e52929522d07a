# leeway_run_qemu(ELF <file> RESULT <var> OUTPUT <var>): runs a bare-metal ELF on QEMU's
# mps2-an386 with semihosting, under a 120 s timeout (a bad stack pointer locks QEMU up).
# Needs TIMEOUT and QEMU (program paths) to be set.
function(leeway_run_qemu)
  cmake_parse_arguments(arg "" "ELF;RESULT;OUTPUT" "" ${ARGN})
  execute_process(
    COMMAND ${TIMEOUT} 120 ${QEMU} -M mps2-an386 -nographic -semihosting-config enable=on,target=native
            -kernel ${arg_ELF}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${arg_RESULT} "${rc}" PARENT_SCOPE)
  set(${arg_OUTPUT} "${out}${err}" PARENT_SCOPE)
endfunction()
