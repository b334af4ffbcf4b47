// One value of an SQL query, for tests that read databases Afford writes (the first column of
// the first row; the test fails when the query does not prepare or returns no row).
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <string>

namespace afford::test {

inline double sqliteScalar(sqlite3* db, const std::string& sql) {
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK)
      << sql << ": " << sqlite3_errmsg(db);
  EXPECT_EQ(sqlite3_step(s), SQLITE_ROW) << sql;
  const double v = sqlite3_column_double(s, 0);
  sqlite3_finalize(s);
  return v;
}

/// The same on the file `file`, opened read-only for the query.
inline double sqliteFileScalar(const std::filesystem::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK) << file;
  const double v = sqliteScalar(db, sql);
  sqlite3_close(db);
  return v;
}

/// Runs `sql` on `file` (a test tampering with a file behind Afford's back).
inline void sqliteFileExec(const std::filesystem::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK) << file;
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK)
      << sql << ": " << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
}

}  // namespace afford::test
