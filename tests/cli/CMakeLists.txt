# End-to-end tests that run the built beliefbench executable on good and bad input in temporary
# folders.
function(bb_add_cli_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELLED" ${ARGN})
  bb_add_test(${name} SOURCES ${ARG_SOURCES} DEPS nlohmann_json::nlohmann_json SQLite::SQLite3
              LABELLED ${ARG_LABELLED})
  add_dependencies(${name} beliefbench)
  target_compile_definitions(${name} PRIVATE
    BB_CLI_PATH="$<TARGET_FILE:beliefbench>"
    BB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BB_VERSION="${PROJECT_VERSION}"
    BB_INSTRUCTION_SET="${BB_INSTRUCTION_SET}")
  # GCC 12 reports a false -Wrestrict inside std::string for `"literal" + std::string` at -O3 (GCC
  # bug 105329); the tests build command lines that way throughout.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${name} PRIVATE -Wno-restrict)
  endif()
endfunction()

# Every command on good and bad input; fit-gain end to end (writes a gain file that estimate and
# run use); inconsistent data, the ground-truth check, falsify's starts and diverging scenarios;
# outputs under faults (interrupts, concurrent runs, unwritable or protected paths, replays);
# train and eval on tiny PPO runs; --plugin with the test plugins of plugins/ (built below);
# report on good and bad input, and its page in headless Chromium
# (ReportBrowserTest.*, label `browser`: `ctest -L browser`; skipped where Chromium is missing).
bb_add_cli_test(cli_test
  SOURCES cli_test.cc closed_loop_run_test.cc fit_gain_test.cc guarantees_cli_test.cc outputs_test.cc
          falsify_results_test.cc mpi_ranks_test.cc plugin_test.cc policies_suite_test.cc
          report_browser_test.cc report_cli_test.cc results_store_run_test.cc resume_test.cc
          simulate_test.cc sparse_command_test.cc store_tables_test.cc
          train_eval_test.cc
  LABELLED "ReportBrowserTest.*" browser)

# The tiny plugins the loader tests load (plugin_test.cc): one that reuses built-ins by name, one
# that registers a taken name, one built "for another version", one "by another toolchain", and a
# library without the entry points. Shared libraries over the position-independent API libraries
# (cmake/BbInstall.cmake).
set(bb_test_plugins alias duplicate other_version other_toolchain no_entry_point)
foreach(plugin IN LISTS bb_test_plugins)
  add_library(bb_test_${plugin}_plugin MODULE plugins/${plugin}_plugin.cc)
  target_link_libraries(bb_test_${plugin}_plugin PRIVATE bb::estimator_api bb::policies)
  target_compile_options(bb_test_${plugin}_plugin PRIVATE ${BB_WARNINGS} -Werror)
  set_target_properties(bb_test_${plugin}_plugin PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/plugins)
  add_dependencies(cli_test bb_test_${plugin}_plugin)
  string(TOUPPER ${plugin} upper)
  target_compile_definitions(cli_test PRIVATE
    BB_TEST_${upper}_PLUGIN="$<TARGET_FILE:bb_test_${plugin}_plugin>")
endforeach()
if(BB_MPI)
  # The launcher of the MPI that the build found, for the tests that start several ranks.
  target_compile_definitions(cli_test PRIVATE BB_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
