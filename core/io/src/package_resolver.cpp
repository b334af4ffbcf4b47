#include "afford/io/package_resolver.hpp"

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <optional>
#include <system_error>

namespace afford {
namespace fs = std::filesystem;

namespace {

fs::path absoluteNormal(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  if (ec) a = p;
  return a.lexically_normal();
}

bool isDirectory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool pathExists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

}  // namespace

PackageResolver::PackageResolver(std::vector<fs::path> packageRoots, bool useRosPackagePath) {
  for (auto& r : packageRoots) roots_.push_back(absoluteNormal(r));
  if (useRosPackagePath) {
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::string s(env);
      std::size_t start = 0;
      while (start <= s.size()) {
        const std::size_t end = s.find(':', start);
        const std::string item = s.substr(start, end == std::string::npos ? end : end - start);
        if (!item.empty()) roots_.push_back(absoluteNormal(item));
        if (end == std::string::npos) break;
        start = end + 1;
      }
    }
  }
}

fs::path PackageResolver::resolve(const std::string& uri, const fs::path& baseDir,
                                  const SourceLocation& where) const {
  const std::string pkgScheme = "package://";
  const std::string fileScheme = "file://";
  if (uri.empty()) throw ImportError(where, "empty file name; give a mesh path or package:// URI");
  if (uri.rfind(pkgScheme, 0) == 0) {
    const std::string rest = uri.substr(pkgScheme.size());
    const std::size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? std::string() : rest.substr(slash + 1);
    if (name.empty())
      throw ImportError(where, "'" + uri + "' names no package; write package://NAME/path");
    if (name == "." || name == "..")
      throw ImportError(where, "'" + uri + "' names the package '" + name +
                                   "', which is a folder step, not a package name");
    std::optional<fs::path> firstCandidate;
    for (const fs::path& root : roots_) {
      std::optional<fs::path> packageDir;
      if (isDirectory(root / name))
        packageDir = root / name;
      else if (root.filename() == name && isDirectory(root))
        packageDir = root;
      if (!packageDir) continue;
      const fs::path candidate = (*packageDir / inside).lexically_normal();
      // lexically_normal folds "..": what is left must still start with the package folder.
      const fs::path package = packageDir->lexically_normal();
      const auto mismatch =
          std::mismatch(package.begin(), package.end(), candidate.begin(), candidate.end()).first;
      if (mismatch != package.end() &&
          !(std::next(mismatch) == package.end() && mismatch->empty()))
        throw ImportError(where, "'" + uri + "' leaves its package folder " + package.string() +
                                     " (it resolves to " + candidate.string() +
                                     "); a package:// path must stay inside its package");
      if (pathExists(candidate)) return candidate;
      if (!firstCandidate) firstCandidate = candidate;
    }
    if (firstCandidate) return *firstCandidate;
    std::string searched;
    for (const fs::path& root : roots_) searched += (searched.empty() ? "" : ", ") + root.string();
    if (searched.empty()) searched = "none: no package roots given and ROS_PACKAGE_PATH unset";
    throw ImportError(where, "cannot resolve '" + uri + "': package '" + name +
                                 "' is in none of the package roots searched (" + searched +
                                 "); add the folder holding '" + name +
                                 "' to the package roots or to ROS_PACKAGE_PATH");
  }
  std::string path = uri;
  if (uri.rfind(fileScheme, 0) == 0) {
    path = uri.substr(fileScheme.size());
    if (path.rfind("localhost/", 0) == 0) path = path.substr(9);
  } else if (const std::size_t colon = uri.find("://"); colon != std::string::npos) {
    throw ImportError(where, "unsupported URI scheme in '" + uri +
                                 "'; use package://, file:// or a path relative to the file");
  }
  fs::path p(path);
  if (p.is_relative()) p = baseDir / p;
  return absoluteNormal(p);
}

}  // namespace afford
