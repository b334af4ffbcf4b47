// Helpers for the project-database tests: a temporary folder per test, raw SQL on a file
// (to build old or broken files and to dump contents), and field-by-field comparisons.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <functional>
#include <string>

#include "afford/cell/cell.hpp"
#include "afford/storage/project_database.hpp"

namespace afford::storage::test {

/// A fresh folder under the system temp folder, removed with the object.
class TempFolder {
 public:
  TempFolder();
  ~TempFolder();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// The StorageError message `action` throws, "" when it throws none.
std::string storageErrorOf(const std::function<void()>& action);

/// Runs `sql` on `file` through a raw SQLite connection; fails the test on error.
void rawSql(const std::filesystem::path& file, const std::string& sql);

/// Every row of every table, as text (blobs in hex), tables by name, rows by rowid: equal dumps
/// mean equal contents.
std::string dumpContents(const std::filesystem::path& file);

/// Field-by-field comparison; annotations compared as annotationsOf each part.
void expectSameCell(const CellDescription& expected, const CellDescription& actual);
void expectSameTrajectory(const RunTrajectory& expected, const RunTrajectory& actual);
void expectSameStatistics(const PlannerStatistics& expected, const PlannerStatistics& actual);

/// A synthetic trajectory of `samples` samples over nq = 3, nv = 2.
RunTrajectory syntheticTrajectory(std::size_t samples, double offset);

/// Writes a binary STL of a unit cube to `file`.
void writeCubeStl(const std::filesystem::path& file, double side);

/// A one-link URDF whose collision and visual are `meshUri`.
std::string meshUrdf(const std::string& robotName, const std::string& meshUri);

}  // namespace afford::storage::test
