/// @file table_columns.hpp
/// A table's columns declared once: each column's name with the field of the struct it
/// stores (or, for a column derived from several fields, how it is written and read). The
/// INSERT, UPDATE and SELECT column lists, the binding of every parameter (named after its
/// column, ":name") and the reading of every result column (by that name) are all made from
/// the one declaration, so a column is always read by the name it was written with. The
/// declarations of the project file's tables are in table_codecs.hpp. Private to storage.
///
/// Thread safety: a Columns object is immutable once built; use it from any thread.
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "column_codecs.hpp"
#include "sqlite.hpp"

namespace afford::storage::detail {

/// One column of a row of type T.
template <typename T>
struct Column {
  std::string name;
  /// Binds the parameter ":name" from the row.
  std::function<void(Statement&, const std::string& parameter, const T&)> write;
  /// Reads result column `name` into the row. Empty for a column that is only written (a
  /// count derived from the row, read back by the column that needs it to decode).
  std::function<void(const Statement&, const std::string& column, T&)> read;
};

/// The column `name` stores the field `field` reaches in a row: a pointer to a data member
/// (&CellPart::prefix) or a callable returning a reference to it for a row of either
/// constness (`[](auto& p) -> auto& { return p.source.urdf; }`). The field's type picks the
/// column encoding (column_codecs.hpp).
template <typename T, typename Field>
Column<T> column(std::string name, Field field) {
  return {std::move(name),
          [field](Statement& s, const std::string& parameter, const T& row) {
            bindValue(s, parameter, std::invoke(field, row));
          },
          [field](const Statement& s, const std::string& column, T& row) {
            readValue(s, column, std::invoke(field, row));
          }};
}

/// The same for a row that is itself the value (a list of names: `column<std::string>("link")`).
template <typename T>
Column<T> column(std::string name) {
  return column<T>(
      std::move(name), [](auto& row) -> auto& { return row; });
}

/// The ordered columns of a row of type T in one table (not necessarily all of its columns:
/// keys such as part_id and position are bound by the caller, by name).
template <typename T>
class Columns {
 public:
  Columns(std::initializer_list<Column<T>> columns) : columns_(columns) {
    for (const Column<T>& c : columns_) parameters_.emplace_back(":").append(c.name);
  }

  /// "a, b, c": the names, in order, for an INSERT or SELECT list.
  std::string names() const {
    return join(
        [](std::string& out, const std::string& name, const std::string&) { out.append(name); });
  }
  /// ":a, :b, :c": the parameters, in order, for VALUES (…).
  std::string parameters() const {
    return join([](std::string& out, const std::string&, const std::string& parameter) {
      out.append(parameter);
    });
  }
  /// "a = :a, b = :b": for an UPDATE.
  std::string assignments() const {
    return join([](std::string& out, const std::string& name, const std::string& parameter) {
      out.append(name).append(" = ").append(parameter);
    });
  }
  /// "INSERT INTO table (k, …, a, b) VALUES (:k, …, :a, :b)": a row after the `keys` that
  /// tie it to its parent and order it (bound by the caller, by name).
  std::string insertInto(std::string_view table,
                         std::initializer_list<std::string_view> keys = {}) const {
    std::string names, values;
    for (std::string_view k : keys) {
      names.append(k).append(", ");
      values.append(":").append(k).append(", ");
    }
    std::string out = "INSERT INTO ";
    out.append(table).append(" (").append(names).append(this->names());
    out.append(") VALUES (").append(values).append(parameters()).append(")");
    return out;
  }
  /// "SELECT e, …, a, b FROM table clause": the row's columns after the `extra` result
  /// columns the caller reads itself (ids of children, EXISTS (…) AS name).
  std::string selectFrom(std::string_view table, std::string_view clause = {},
                         std::initializer_list<std::string_view> extra = {}) const {
    std::string out = "SELECT ";
    for (std::string_view e : extra) out.append(e).append(", ");
    out.append(names()).append(" FROM ").append(table);
    if (!clause.empty()) out.append(" ").append(clause);
    return out;
  }

  /// Binds every column's parameter from `row`.
  void bind(Statement& s, const T& row) const {
    for (std::size_t k = 0; k < columns_.size(); ++k) columns_[k].write(s, parameters_[k], row);
  }
  /// Reads every column of the current result row of `s` into `row` (fields without a column
  /// keep their value). Throws std::invalid_argument for a value of the wrong type.
  void read(const Statement& s, T& row) const {
    for (const Column<T>& c : columns_)
      if (c.read) c.read(s, c.name, row);
  }
  T read(const Statement& s) const {
    T row{};
    read(s, row);
    return row;
  }

 private:
  template <typename Format>
  std::string join(Format format) const {
    std::string out;
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      if (k) out.append(", ");
      format(out, columns_[k].name, parameters_[k]);
    }
    return out;
  }

  std::vector<Column<T>> columns_;
  std::vector<std::string> parameters_;  ///< ":name" of each column
};

}  // namespace afford::storage::detail
