# Reports from records: the console table, results.json, summary.csv and results.sqlite, the atomic
# file writer they share, and `beliefbench report`'s reader of results.sqlite with its page and
# Markdown. Depends on bb::core only: suites/ hands it a plain Report (report.h).
bb_add_library(reports
  SOURCES
    src/atomic_file.cc
    src/cell_comparison.cc
    src/closed_loop_table.cc
    src/console_table.cc
    src/csv.cc
    src/csv_report.cc
    src/host_info.cc
    src/json_report.cc
    src/learning_curves.cc
    src/listing.cc
    src/number_format.cc
    src/output_path.cc
    src/progress.cc
    src/report_data.cc
    src/report_markdown.cc
    src/report_page.cc
    src/result_folder.cc
    src/results_reader.cc
    src/results_store.cc
    src/results_store_reader.cc
    src/shell_quote.cc
    src/text_table.cc
    src/trace_series.cc
  DEPS bb::core fmt::fmt nlohmann_json::nlohmann_json SQLite::SQLite3)
# The experiment row of results.sqlite records the build type.
target_compile_definitions(bb_reports PRIVATE BB_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

# The report page's script and style are compiled into the library (bb_report_assets.h), so the
# beliefbench binary writes a complete page from any folder, without the source tree.
set(BB_REPORT_ASSETS ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css)
set(BB_REPORT_ASSETS_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/bb_report_assets.h)
add_custom_command(
  OUTPUT ${BB_REPORT_ASSETS_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${BB_REPORT_ASSETS_HEADER} -DNAMES=kBbReportJs,kBbReportCss
          -DFILES=${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js,${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${BB_REPORT_ASSETS} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the report page's script and style"
  VERBATIM)
target_sources(bb_reports PRIVATE ${BB_REPORT_ASSETS_HEADER})
target_include_directories(bb_reports PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
