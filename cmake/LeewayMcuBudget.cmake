# Size budget of the embedded block set, checked on every build of the Cortex-M4F target: the
# code reachable from ROOT in ELF (the 10 Hz step of the embedded block set: triangle, WindEkf,
# tracker, NPFG, altitude and airspeed holds, libm included) must stay within BUDGET bytes (16 KB).
# Needs ELF, ROOT, BUDGET, SIZE, NM, OBJDUMP.
cmake_policy(SET CMP0057 NEW)
include(${CMAKE_CURRENT_LIST_DIR}/LeewayReachable.cmake)
leeway_reachable_text(${ELF} ${ROOT} text libc)
if(text GREATER BUDGET)
  message(FATAL_ERROR "size budget exceeded: ${ROOT} in ${ELF} reaches ${text} B of text, budget ${BUDGET} B")
endif()
message("size budget: ${ROOT} reaches ${text} B of text (${libc} B of it newlib), budget ${BUDGET} B")
