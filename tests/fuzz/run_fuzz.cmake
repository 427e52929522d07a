# Runs one libFuzzer harness for LEEWAY_FUZZ_SECONDS (environment, default 20 s: the CI mode)
# on the working corpus WORK (new inputs go there), seeded from the committed SEEDS, then
# replays nothing else: any crash, sanitizer report or failed check fails the test and leaves
# the input in ARTIFACTS (crash-<sha1>), to be turned into a regression test.
# LEEWAY_FUZZ_RUNS=N instead runs exactly N inputs from libFuzzer seed 1: a deterministic
# exploration (the CI mode), so that CI cannot flip on a finding that a timed run happens to
# reach; timed runs are the exploratory mode.
set(seconds 20)
if(DEFINED ENV{LEEWAY_FUZZ_SECONDS})
  set(seconds $ENV{LEEWAY_FUZZ_SECONDS})
endif()
set(budget -max_total_time=${seconds})
if(DEFINED ENV{LEEWAY_FUZZ_RUNS})
  set(budget -seed=1 -runs=$ENV{LEEWAY_FUZZ_RUNS})
endif()
file(MAKE_DIRECTORY ${WORK} ${ARTIFACTS})
set(ENV{ASAN_OPTIONS} "detect_leaks=1:abort_on_error=1:allocator_may_return_null=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
execute_process(
  COMMAND ${HARNESS} ${budget} -timeout=10 -rss_limit_mb=2048 -max_len=4096
          -print_final_stats=1 -artifact_prefix=${ARTIFACTS}/ ${WORK} ${SEEDS}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
# libFuzzer logs to stderr; keep the summary lines and the end of the log.
string(REGEX MATCHALL "#[0-9]+[ \t]+DONE[^\n]*|stat::[a-z_]+:[ \t]*[0-9]+" summary "${err}")
string(REPLACE ";" "\n" summary "${summary}")
message("${summary}")
if(NOT rc EQUAL 0)
  string(LENGTH "${err}" n)
  if(n GREATER 12000)
    math(EXPR from "${n} - 12000")
    string(SUBSTRING "${err}" ${from} -1 err)
  endif()
  message(FATAL_ERROR "${HARNESS} failed (exit ${rc}); inputs in ${ARTIFACTS}:\n${out}${err}")
endif()
