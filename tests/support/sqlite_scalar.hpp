// One value of an SQL query, for tests that read databases Afford writes (the first column of
// the first row; the test fails when the query does not prepare or returns no row).
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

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

}  // namespace afford::test
