// Prepared statements and transactions on the results database, shared by its writer
// (results_store.cc) and its reader (results_store_reader.cc). Every failure is an InputError
// naming the database file.
#pragma once

#include <fmt/format.h>
#include <sqlite3.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "bb/core/error.h"

namespace bb::reports_internal {

[[noreturn]] inline void FailDatabase(const std::filesystem::path& path, sqlite3* db) {
  throw InputError(path.string(), fmt::format("results database: {}", sqlite3_errmsg(db)));
}

// A prepared statement, bound by position (1-based). Step() runs it to its end; Next() walks its
// rows one at a time, read with the column getters (0-based).
class Statement {
 public:
  Statement(sqlite3* db, const std::filesystem::path& path, const char* sql) : path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) FailDatabase(path_, db);
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(stmt_); }

  Statement& Null() {
    Check(sqlite3_bind_null(stmt_, ++index_));
    return *this;
  }
  Statement& Int(std::int64_t value) {
    Check(sqlite3_bind_int64(stmt_, ++index_, value));
    return *this;
  }
  // NaN is stored as NULL (SQLite has no NaN); infinities are stored as they are.
  Statement& Real(double value) {
    if (std::isnan(value)) return Null();
    Check(sqlite3_bind_double(stmt_, ++index_, value));
    return *this;
  }
  Statement& Text(std::string_view value) {
    Check(sqlite3_bind_text(stmt_, ++index_, value.data(), static_cast<int>(value.size()),
                            SQLITE_TRANSIENT));
    return *this;
  }
  Statement& OptionalText(const std::string& value) { return value.empty() ? Null() : Text(value); }

  // Runs the statement to its end (a statement left in progress would keep the transaction from
  // committing); returns the first column of its first row, if any.
  std::optional<std::int64_t> Step() {
    std::optional<std::int64_t> first;
    while (Next()) {
      if (!first) first = ColumnInt(0);
    }
    return first;
  }

  // Advances to the next row; false at the end.
  bool Next() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_DONE) return false;
    if (rc != SQLITE_ROW) FailDatabase(path_, sqlite3_db_handle(stmt_));
    return true;
  }
  // Resets the statement and its bindings for another use with new values.
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
    index_ = 0;
  }

  bool IsNull(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }
  std::int64_t ColumnInt(int column) const { return sqlite3_column_int64(stmt_, column); }
  // NULL reads as NaN, the inverse of Real().
  double ColumnReal(int column) const {
    return IsNull(column) ? std::numeric_limits<double>::quiet_NaN()
                          : sqlite3_column_double(stmt_, column);
  }
  std::string ColumnText(int column) const {
    const unsigned char* text = sqlite3_column_text(stmt_, column);
    if (text == nullptr) return "";
    return {reinterpret_cast<const char*>(text),
            static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))};
  }

 private:
  void Check(int rc) {
    if (rc != SQLITE_OK) FailDatabase(path_, sqlite3_db_handle(stmt_));
  }

  std::filesystem::path path_;
  sqlite3_stmt* stmt_ = nullptr;
  int index_ = 0;
};

// BEGIN IMMEDIATE ... COMMIT; rolled back when the writes in between throw.
class Transaction {
 public:
  Transaction(sqlite3* db, const std::filesystem::path& path) : db_(db), path_(path) {
    Run("BEGIN IMMEDIATE");
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction() {
    if (!committed_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void Commit() {
    Run("COMMIT");
    committed_ = true;
  }

 private:
  void Run(const char* sql) {
    if (sqlite3_exec(db_, sql, nullptr, nullptr, nullptr) != SQLITE_OK) FailDatabase(path_, db_);
  }
  sqlite3* db_;
  const std::filesystem::path& path_;
  bool committed_ = false;
};

}  // namespace bb::reports_internal
