# libFuzzer targets, one per file reader (docs/fuzzing.md); configured only with BB_FUZZ=ON (clang),
# which builds nothing else. Each target is also a ctest test that runs it for a fixed number of
# inputs from a fixed seed over its corpus (fuzz/corpus/<target>/), so a run is reproducible.

# The suite-file schema and the gain-file reader belong to libraries that need far more than they
# do (suites links every other library, estimators SDPA and NLopt). Their sources need only core,
# yaml and headers, so they are compiled here on their own.
add_library(bb_fuzz_suite_schema STATIC ${PROJECT_SOURCE_DIR}/suites/src/suite_file.cc)
target_include_directories(bb_fuzz_suite_schema PUBLIC ${PROJECT_SOURCE_DIR}/suites/include
                                                       ${PROJECT_SOURCE_DIR}/estimators/include
                                                       ${PROJECT_SOURCE_DIR}/estimators/api/include)
target_link_libraries(bb_fuzz_suite_schema PUBLIC bb::core bb::yaml)
target_compile_options(bb_fuzz_suite_schema PRIVATE ${BB_WARNINGS})

add_library(bb_fuzz_sbm_gain_file STATIC
            ${PROJECT_SOURCE_DIR}/estimators/src/set_membership/sbm_gain_file.cc)
target_include_directories(bb_fuzz_sbm_gain_file PUBLIC ${PROJECT_SOURCE_DIR}/estimators/include
                                                        ${PROJECT_SOURCE_DIR}/estimators/api/include)
target_link_libraries(bb_fuzz_sbm_gain_file PUBLIC bb::core bb::yaml)
target_compile_options(bb_fuzz_sbm_gain_file PRIVATE ${BB_WARNINGS})

# Inputs per ctest run of each target (10 to 30 s each on a loaded 2-core machine). Raise it, or
# run a target by hand, to fuzz longer (docs/fuzzing.md).
set(BB_FUZZ_RUNS 40000 CACHE STRING "inputs each fuzz target runs under ctest")

# bb_add_fuzzer(NAME DEPS ...): NAME.cc linked with libFuzzer's main into fuzz/NAME, warnings as
# errors, and the ctest test NAME.
function(bb_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_compile_options(${name} PRIVATE ${BB_WARNINGS} -Werror)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}>
                   -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   -DDICT=${CMAKE_CURRENT_SOURCE_DIR}/numbers.dict
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name} -DRUNS=${BB_FUZZ_RUNS}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS fuzz)
endfunction()

bb_add_fuzzer(model_file_fuzz DEPS bb::envs)
bb_add_fuzzer(data_file_fuzz DEPS bb::envs)
bb_add_fuzzer(suite_file_fuzz DEPS bb_fuzz_suite_schema)
bb_add_fuzzer(gain_file_fuzz DEPS bb_fuzz_sbm_gain_file)
bb_add_fuzzer(policy_file_fuzz DEPS bb::policies)
