#include "afford/io/import_error.hpp"

#include <string_view>

namespace afford {

std::string ImportError::format(const SourceLocation& where, const std::string& message) {
  std::string out;
  out.append(where.file.empty() ? std::string_view("<input>") : std::string_view(where.file));
  if (where.line > 0) out.append(":").append(std::to_string(where.line));
  out.append(": ");
  if (!where.element.empty()) out.append(where.element).append(": ");
  out.append(message);
  return out;
}

ImportError::ImportError(const SourceLocation& where, const std::string& message)
    : std::runtime_error(format(where, message)), where_(where), message_(message) {}

}  // namespace afford
