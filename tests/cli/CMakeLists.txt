# Runs the built beliefbench executable on good and bad input in temporary folders.
bb_add_test(cli_test SOURCES cli_test.cc DEPS nlohmann_json::nlohmann_json)
add_dependencies(cli_test beliefbench)
target_compile_definitions(cli_test PRIVATE
  BB_CLI_PATH="$<TARGET_FILE:beliefbench>"
  BB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BB_VERSION="${PROJECT_VERSION}")
# GCC 12 reports a false -Wrestrict inside std::string for `"literal" + std::string` at -O3 (GCC
# bug 105329); the test builds command lines that way throughout.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(cli_test PRIVATE -Wno-restrict)
endif()

# fit-gain end to end (writes a gain file; estimate and run use it).
bb_add_test(cli_fit_gain_test SOURCES fit_gain_test.cc DEPS nlohmann_json::nlohmann_json)
add_dependencies(cli_fit_gain_test beliefbench)
target_compile_definitions(cli_fit_gain_test PRIVATE
  BB_CLI_PATH="$<TARGET_FILE:beliefbench>" BB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(cli_fit_gain_test PRIVATE -Wno-restrict)  # GCC bug 105329, as above
endif()

# Inconsistent data, the ground-truth check, falsify's starts and diverging scenarios end to end.
bb_add_test(cli_guarantees_test SOURCES guarantees_cli_test.cc)
add_dependencies(cli_guarantees_test beliefbench)
target_compile_definitions(cli_guarantees_test PRIVATE
  BB_CLI_PATH="$<TARGET_FILE:beliefbench>" BB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(cli_guarantees_test PRIVATE -Wno-restrict)  # GCC bug 105329, as above
# Outputs under faults: interrupts, concurrent runs, unwritable or protected paths, replays.
bb_add_test(cli_outputs_test SOURCES outputs_test.cc DEPS nlohmann_json::nlohmann_json)
add_dependencies(cli_outputs_test beliefbench)
target_compile_definitions(cli_outputs_test PRIVATE
  BB_CLI_PATH="$<TARGET_FILE:beliefbench>" BB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(cli_outputs_test PRIVATE -Wno-restrict)  # GCC bug 105329, as above
endif()
