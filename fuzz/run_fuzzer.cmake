# One bounded, reproducible fuzz run (the ctest test of a fuzz target, fuzz/CMakeLists.txt):
#   cmake -DFUZZER=exe -DCORPUS=dir -DDICT=file -DWORK=dir -DRUNS=n -P run_fuzzer.cmake
# libFuzzer adds the inputs it finds to its first corpus folder, so that is WORK, emptied first:
# every run starts from the committed corpus alone (same seed, same inputs) and never writes into
# the source tree. A crashing input is saved under WORK/ as crash-<sha1> (artifact_prefix).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus)
# -malloc_limit_mb: an allocation above 256 MB from an input of a few kB is a finding too.
execute_process(
  COMMAND ${FUZZER} -seed=1 -runs=${RUNS} -timeout=10 -malloc_limit_mb=256 -dict=${DICT}
          -print_final_stats=1 -artifact_prefix=${WORK}/ ${WORK}/corpus ${CORPUS}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB artifacts ${WORK}/crash-* ${WORK}/timeout-* ${WORK}/oom-* ${WORK}/leak-*)
  message(FATAL_ERROR "${FUZZER} failed (${rc}); the input: ${artifacts}")
endif()
