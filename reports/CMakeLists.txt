# Reports from records: the console table, results.json, summary.csv and results.sqlite, and the atomic file
# writer they share. Depends on bb::core only: suites/ hands it a plain Report (report.h).
bb_add_library(reports
  SOURCES
    src/atomic_file.cc
    src/closed_loop_table.cc
    src/console_table.cc
    src/csv.cc
    src/csv_report.cc
    src/host_info.cc
    src/json_report.cc
    src/number_format.cc
    src/output_path.cc
    src/progress.cc
    src/result_folder.cc
    src/results_store.cc
    src/results_store_reader.cc
    src/shell_quote.cc
    src/text_table.cc
  DEPS bb::core fmt::fmt nlohmann_json::nlohmann_json SQLite::SQLite3)
# The experiment row of results.sqlite records the build type.
target_compile_definitions(bb_reports PRIVATE BB_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
