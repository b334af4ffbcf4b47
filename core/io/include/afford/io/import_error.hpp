/// @file import_error.hpp
/// The one exception type of the importers (URDF, SRDF, meshes, package:// resolution).
///
/// Every message names the file, the line where known, the element, the offending value and
/// what to do, e.g.
///   robot.urdf:42: <joint name="j1">: unknown joint type 'spinny' (expected revolute, ...)
/// Thread safety: plain value; safe to copy and read from many threads.
#pragma once

#include <stdexcept>
#include <string>

namespace afford {

/// Where in a source file something was found. `line` is 1-based, 0 when unknown; `element`
/// is a short XML-like description such as `<joint name="j1">`, empty when not applicable.
struct SourceLocation {
  std::string file;
  int line = 0;
  std::string element;
};

class ImportError : public std::runtime_error {
 public:
  ImportError(const SourceLocation& where, const std::string& message);
  ImportError(const std::string& file, int line, const std::string& element,
              const std::string& message)
      : ImportError(SourceLocation{file, line, element}, message) {}

  const std::string& file() const { return where_.file; }
  /// 1-based line, 0 when unknown.
  int line() const { return where_.line; }
  const std::string& element() const { return where_.element; }
  /// The message without the file/line/element prefix.
  const std::string& message() const { return message_; }
  const SourceLocation& location() const { return where_; }

  /// "file:line: element: message" (parts omitted when empty/unknown).
  static std::string format(const SourceLocation& where, const std::string& message);

 private:
  SourceLocation where_;
  std::string message_;
};

}  // namespace afford
