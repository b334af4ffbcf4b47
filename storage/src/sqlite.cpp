#include "sqlite.hpp"

#include <cassert>
#include <stdexcept>

namespace afford::storage::detail {

Connection::Connection(std::string path, int flags, int busyTimeoutMs, std::string uri)
    : path_(std::move(path)), busyTimeoutMs_(busyTimeoutMs) {
  if (uri.empty()) uri = path_;
  const int rc = sqlite3_open_v2(uri.c_str(), &db_, flags | SQLITE_OPEN_URI, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw StorageError(path_, "cannot be opened: " + message);
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, busyTimeoutMs_);
}

Connection::~Connection() {
  // Every Statement is finalized before its connection goes (they are scoped inside the
  // ProjectDatabase methods), so close cannot fail with SQLITE_BUSY.
  [[maybe_unused]] const int rc = sqlite3_close(db_);
  assert(rc == SQLITE_OK);
}

StorageError Connection::error(int rc, std::string_view context) const {
  const std::string what = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
  const std::string where = context.empty() ? "" : " (" + std::string(context) + ")";
  switch (rc & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return StorageError(path_, "is locked by another writer for more than " +
                                     std::to_string(busyTimeoutMs_) +
                                     " ms; close the other program or try again" + where);
    case SQLITE_NOTADB:
      return StorageError(path_, "is not an Afford project: it is not an SQLite database" + where);
    case SQLITE_CORRUPT:
      return StorageError(
          path_, "is damaged (SQLite: " + what + ")" + where + "; restore it from a backup");
    case SQLITE_READONLY:
      return StorageError(path_, "cannot be written (" + what + ")" + where);
    case SQLITE_FULL:
      return StorageError(path_, "cannot be written: the disk is full" + where);
    case SQLITE_CONSTRAINT:
      return StorageError(path_, "refused the data (" + what + ")" + where);
    default:
      return StorageError(path_, "cannot be accessed (SQLite: " + what + ")" + where);
  }
}

void Connection::check(int rc, std::string_view context) const {
  if (rc == SQLITE_OK || rc == SQLITE_ROW || rc == SQLITE_DONE) return;
  throw error(rc, context);
}

void Connection::execute(std::string_view sql, std::string_view context) {
  check(tryExecute(sql), context);
}

int Connection::tryExecute(std::string_view sql) {
  const std::string text(sql);
  return sqlite3_exec(db_, text.c_str(), nullptr, nullptr, nullptr);
}

bool Connection::inTransaction() const {
  return sqlite3_get_autocommit(db_) == 0;
}

int Connection::backupFrom(const Connection& source) {
  sqlite3_backup* backup = sqlite3_backup_init(db_, "main", source.db_, "main");
  if (!backup) return sqlite3_extended_errcode(db_);
  int rc = SQLITE_OK;
  do {
    rc = sqlite3_backup_step(backup, -1);
    if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) sqlite3_sleep(20);
  } while (rc == SQLITE_BUSY || rc == SQLITE_LOCKED);
  sqlite3_backup_finish(backup);
  return rc;
}

Statement::Statement(Connection& connection, std::string_view sql, std::string_view context)
    : connection_(connection), context_(context) {
  const int rc =
      sqlite3_prepare_v2(connection_.db_, sql.data(), int(sql.size()), &statement_, nullptr);
  connection_.check(rc, context_);
  const int count = sqlite3_column_count(statement_);
  columnNames_.reserve(std::size_t(count));
  for (int k = 0; k < count; ++k) columnNames_.emplace_back(sqlite3_column_name(statement_, k));
}

int Statement::parameterIndex(std::string_view name) const {
  const int index = sqlite3_bind_parameter_index(statement_, std::string(name).c_str());
  if (index == 0)
    throw std::logic_error("no parameter '" + std::string(name) + "' in \"" +
                           sqlite3_sql(statement_) + "\"");
  return index;
}

int Statement::columnIndex(std::string_view name) const {
  for (std::size_t k = 0; k < columnNames_.size(); ++k)
    if (columnNames_[k] == name) return int(k);
  throw std::logic_error("no result column '" + std::string(name) + "' in \"" +
                         sqlite3_sql(statement_) + "\"");
}

Statement::~Statement() {
  sqlite3_finalize(statement_);
}

Statement& Statement::bind(int index, std::int64_t value) {
  connection_.check(sqlite3_bind_int64(statement_, index, value), context_);
  return *this;
}
Statement& Statement::bind(int index, double value) {
  connection_.check(sqlite3_bind_double(statement_, index, value), context_);
  return *this;
}
Statement& Statement::bind(int index, std::string_view text) {
  connection_.check(sqlite3_bind_text64(statement_, index, text.data(), text.size(),
                                        SQLITE_TRANSIENT, SQLITE_UTF8),
                    context_);
  return *this;
}
Statement& Statement::bind(int index, BlobView blob) {
  // A zero-length blob is bound as an empty BLOB, not NULL (data may be null for empty views).
  static const char empty = 0;
  const char* data = blob.bytes.empty() ? &empty : blob.bytes.data();
  connection_.check(
      sqlite3_bind_blob64(statement_, index, data, blob.bytes.size(), SQLITE_TRANSIENT), context_);
  return *this;
}
Statement& Statement::bindNull(int index) {
  connection_.check(sqlite3_bind_null(statement_, index), context_);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  sqlite3_reset(statement_);
  throw connection_.error(rc, context_);
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

std::int64_t Statement::lastInsertId() const {
  return sqlite3_last_insert_rowid(connection_.db_);
}

void Statement::reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

bool Statement::isNull(std::string_view name) const {
  return sqlite3_column_type(statement_, columnIndex(name)) == SQLITE_NULL;
}
std::int64_t Statement::integer(std::string_view name) const {
  return sqlite3_column_int64(statement_, columnIndex(name));
}
double Statement::real(std::string_view name) const {
  return sqlite3_column_double(statement_, columnIndex(name));
}
std::string Statement::text(std::string_view name) const {
  const int column = columnIndex(name);
  const auto* p = sqlite3_column_text(statement_, column);
  const int n = sqlite3_column_bytes(statement_, column);
  return p ? std::string(reinterpret_cast<const char*>(p), std::size_t(n)) : std::string();
}
std::string Statement::blob(std::string_view name) const {
  const int column = columnIndex(name);
  const void* p = sqlite3_column_blob(statement_, column);
  const int n = sqlite3_column_bytes(statement_, column);
  return p ? std::string(static_cast<const char*>(p), std::size_t(n)) : std::string();
}

WriteTransaction::WriteTransaction(Connection& connection, std::string_view context)
    : connection_(connection), context_(context), nested_(connection.inTransaction()) {
  // Inside an outer transaction (ProjectDatabase::writeLocked) the lock is already held: a
  // savepoint lets this part fail alone while the outer one decides.
  connection_.execute(nested_ ? "SAVEPOINT afford_write" : "BEGIN IMMEDIATE", context_);
}

WriteTransaction::~WriteTransaction() {
  if (!open_) return;
  connection_.tryExecute(nested_ ? "ROLLBACK TO afford_write; RELEASE afford_write" : "ROLLBACK");
}

void WriteTransaction::commit() {
  assert(open_);
  connection_.execute(nested_ ? "RELEASE afford_write" : "COMMIT", context_);
  open_ = false;
}

ReadTransaction::ReadTransaction(Connection& connection, std::string_view context)
    : connection_(connection), nested_(connection.inTransaction()) {
  if (!nested_) connection_.execute("BEGIN", context);
}

ReadTransaction::~ReadTransaction() {
  if (!nested_) connection_.tryExecute("COMMIT");
}

}  // namespace afford::storage::detail
