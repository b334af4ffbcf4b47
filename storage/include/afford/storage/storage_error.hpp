/// @file storage_error.hpp
/// The exception every project-database operation throws when the file cannot serve the
/// request: not a project, damaged, written by a newer Afford, locked by another writer, not
/// writable, or refused content (a cell whose meshes are not embedded).
///
/// Thread safety: plain value.
#pragma once

#include <stdexcept>
#include <string>

namespace afford::storage {

class StorageError : public std::runtime_error {
 public:
  /// what() is "project file '<file>' <detail>"; `detail` starts with a verb ("is damaged: …").
  StorageError(const std::string& file, const std::string& detail)
      : std::runtime_error("project file '" + file + "' " + detail), file_(file) {}

  /// The path of the project file the error is about.
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace afford::storage
