// Reading results.sqlite from a CLI test with the SQLite C API (read-only connections).
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <charconv>
#include <filesystem>
#include <string>
#include <vector>

namespace bb::testing {

// The rows of `sql`, read with a read-only connection: NULL as "NULL", every REAL in its shortest
// exact form (std::to_chars) when `exact_reals`, so that two databases compare equal only when
// their doubles are bit-identical, else as SQLite prints it (which may round).
inline std::vector<std::vector<std::string>> Rows(const std::filesystem::path& db_path,
                                                  const std::string& sql, bool exact_reals) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK)
      << sql << ": " << sqlite3_errmsg(db);
  std::vector<std::vector<std::string>> rows;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
      if (exact_reals && sqlite3_column_type(stmt, c) == SQLITE_FLOAT) {
        char buffer[64];
        const auto end =
            std::to_chars(buffer, buffer + sizeof buffer, sqlite3_column_double(stmt, c)).ptr;
        row.emplace_back(buffer, end);
      } else {
        const unsigned char* text = sqlite3_column_text(stmt, c);
        row.emplace_back(text ? reinterpret_cast<const char*>(text) : "NULL");
      }
    }
    rows.push_back(row);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return rows;
}

inline std::vector<std::vector<std::string>> Query(const std::filesystem::path& db_path,
                                                   const std::string& sql) {
  return Rows(db_path, sql, /*exact_reals=*/false);
}

inline std::vector<std::vector<std::string>> ExactRows(const std::filesystem::path& db_path,
                                                       const std::string& sql) {
  return Rows(db_path, sql, /*exact_reals=*/true);
}

// The doubles of the database, read back as doubles (a REAL's text form may round).
inline std::vector<double> Reals(const std::filesystem::path& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << sql;
  std::vector<double> values;
  while (sqlite3_step(stmt) == SQLITE_ROW) values.push_back(sqlite3_column_double(stmt, 0));
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return values;
}

// Runs `sql` (statements separated by semicolons) on a read-write connection.
inline void Exec(const std::filesystem::path& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sql << ": " << sqlite3_errmsg(db);
  sqlite3_close(db);
}

}  // namespace bb::testing
