/// @file package_resolver.hpp
/// Turns the file references found in URDF files into absolute paths.
///
/// Resolution order for `package://NAME/rest`:
///  1. each configured package root R, in order: R/NAME/rest, or R/rest when R itself is named
///     NAME;
///  2. when enabled, each entry of the colon-separated ROS_PACKAGE_PATH, the same way.
/// Among roots holding the package, the first where the file exists wins; when none holds the
/// file, the first root holding the package gives the (nonexistent) path, so that the caller
/// can report a missing file rather than a missing package.
/// `file:///abs/path` gives the path; `file://rel` and plain relative paths are taken relative
/// to the referring file's folder; absolute paths are kept.
///
/// Thread safety: const member functions are safe from many threads (ROS_PACKAGE_PATH is read
/// once, at construction).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "afford/io/import_error.hpp"

namespace afford {

class PackageResolver {
 public:
  explicit PackageResolver(std::vector<std::filesystem::path> packageRoots = {},
                           bool useRosPackagePath = true);

  /// The absolute, lexically normalized path `uri` refers to (the file may not exist).
  /// Throws ImportError at `where` when a package:// URI names a package found in no root
  /// (the message lists every root searched) or the URI scheme is not supported.
  std::filesystem::path resolve(const std::string& uri, const std::filesystem::path& baseDir,
                                const SourceLocation& where = {}) const;

  /// Every root searched for packages, configured roots first.
  const std::vector<std::filesystem::path>& searchRoots() const { return roots_; }

 private:
  std::vector<std::filesystem::path> roots_;
};

}  // namespace afford
