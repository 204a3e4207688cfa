bb_add_test(reports_test
  SOURCES
    atomic_file_test.cc
    console_table_test.cc
    csv_report_test.cc
    csv_test.cc
    json_report_test.cc
    listing_test.cc
    number_format_test.cc
    output_path_test.cc
    progress_test.cc
    report_page_test.cc
    result_folder_test.cc
    results_reader_test.cc
    results_store_test.cc
    sample_report.cc
    shell_quote_test.cc
  DEPS bb::reports SQLite::SQLite3)
