// A thin RAII layer over the SQLite C API for the project database: a connection that turns
// every SQLite error into a StorageError naming the file, prepared statements whose results
// are read by column name, and write transactions that roll back unless committed. The raw
// sqlite3 handles stay inside this layer. Private to afford::storage.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "afford/storage/storage_error.hpp"

namespace afford::storage::detail {

/// Raw bytes bound as a BLOB (a string is bound as TEXT).
struct BlobView {
  std::string_view bytes;
};

class Connection {
 public:
  /// Opens `path` with `flags` (SQLITE_OPEN_*), through `uri` when given (a "file:" URI of
  /// the same file with query parameters such as immutable=1; `path` names it in messages).
  /// Throws StorageError when it cannot be opened.
  Connection(std::string path, int flags, int busyTimeoutMs, std::string uri = {});
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  const std::string& path() const { return path_; }
  int busyTimeoutMs() const { return busyTimeoutMs_; }

  /// Runs one or more statements without results.
  void execute(std::string_view sql, std::string_view context);
  /// Runs `sql` as execute() does but returns SQLite's result code instead of throwing: for
  /// steps whose failure is an expected outcome (a lock another writer holds, a file that is
  /// no database).
  int tryExecute(std::string_view sql);
  /// Whether a transaction is open on this connection (SQLite's autocommit mode is off).
  bool inTransaction() const;
  /// Copies every page of `source` into this connection's main database (SQLite's online
  /// backup), waiting while either side is busy or locked. Returns the final result code:
  /// SQLITE_DONE when the copy is complete.
  int backupFrom(const Connection& source);
  /// Throws the StorageError matching `rc` unless it is SQLITE_OK, SQLITE_ROW or SQLITE_DONE.
  void check(int rc, std::string_view context) const;
  /// The StorageError for result code `rc`.
  StorageError error(int rc, std::string_view context) const;

 private:
  friend class Statement;
  std::string path_;
  sqlite3* db_ = nullptr;
  int busyTimeoutMs_;
};

class Statement {
 public:
  Statement(Connection& connection, std::string_view sql, std::string_view context);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// Binds parameter `index` (1-based).
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, std::int64_t(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, const std::string& text) {
    return bind(index, std::string_view(text));
  }
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  Statement& bind(int index, BlobView blob);
  Statement& bindNull(int index);
  template <typename T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bindNull(index);
  }
  /// Binds all parameters from 1 in order.
  template <typename... Args>
  Statement& bindAll(const Args&... args) {
    int index = 0;
    (bind(++index, args), ...);
    return *this;
  }
  /// Binds the named parameter `name` (":column"). Precondition: the SQL has it
  /// (std::logic_error naming it and the statement otherwise).
  template <typename T>
  Statement& bind(std::string_view name, const T& value) {
    return bind(parameterIndex(name), value);
  }
  Statement& bindNull(std::string_view name) { return bindNull(parameterIndex(name)); }

  /// Steps once: true when a row is available.
  bool step();
  /// Steps to completion (for statements without results) and resets.
  void run();
  void reset();
  /// The rowid of the row the last INSERT on this statement's connection added.
  std::int64_t lastInsertId() const;

  // Results are read by the name of the result column (the table's column name, or the alias
  // given with AS), never by position, so that a reader cannot drift from the column list it
  // selected. Precondition: the statement selects `column` (std::logic_error otherwise).
  bool isNull(std::string_view column) const;
  std::int64_t integer(std::string_view column) const;
  double real(std::string_view column) const;
  std::string text(std::string_view column) const;
  std::string blob(std::string_view column) const;
  // A literal 0 would otherwise convert to a null string_view.
  bool isNull(int) const = delete;
  std::int64_t integer(int) const = delete;
  double real(int) const = delete;
  std::string text(int) const = delete;
  std::string blob(int) const = delete;

 private:
  int parameterIndex(std::string_view name) const;
  int columnIndex(std::string_view name) const;

  Connection& connection_;
  sqlite3_stmt* statement_ = nullptr;
  std::string context_;
  std::vector<std::string> columnNames_;
};

/// BEGIN IMMEDIATE (the write lock is taken at once, waiting up to the busy timeout), rolled
/// back by the destructor unless commit() was called. Inside a transaction already open on
/// the connection it is a savepoint of it instead (the lock is held already).
class WriteTransaction {
 public:
  WriteTransaction(Connection& connection, std::string_view context);
  ~WriteTransaction();
  WriteTransaction(const WriteTransaction&) = delete;
  WriteTransaction& operator=(const WriteTransaction&) = delete;
  void commit();

 private:
  Connection& connection_;
  std::string context_;
  bool nested_;
  bool open_ = true;
};

/// BEGIN (deferred): a consistent snapshot for several reads; ended by the destructor. Nothing
/// inside a transaction already open (its snapshot is used).
class ReadTransaction {
 public:
  ReadTransaction(Connection& connection, std::string_view context);
  ~ReadTransaction();
  ReadTransaction(const ReadTransaction&) = delete;
  ReadTransaction& operator=(const ReadTransaction&) = delete;

 private:
  Connection& connection_;
  bool nested_;
};

}  // namespace afford::storage::detail
