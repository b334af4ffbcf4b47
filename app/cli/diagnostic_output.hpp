// How afford check and afford solve show task diagnostics (planning/diagnostics.hpp): one line
// per diagnostic for people, an array of objects for --json. Header-only: both commands include
// it and the CLI's target list stays as it is.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <vector>

#include "afford/planning/diagnostics.hpp"

namespace afford::cli {

/// [{"severity", "code", "message", "subjects", "fix"}, ...] in the diagnostics' order.
inline nlohmann::json diagnosticsJson(const std::vector<Diagnostic>& diagnostics) {
  nlohmann::json list = nlohmann::json::array();
  for (const Diagnostic& d : diagnostics)
    list.push_back({{"severity", toString(d.severity)},
                    {"code", d.code},
                    {"message", d.message},
                    {"subjects", d.subjects},
                    {"fix", d.fix}});
  return list;
}

/// "N diagnostic(s): E error(s), W warning(s), I info" then one indented line each; nothing
/// when there is none.
inline void printDiagnostics(const std::vector<Diagnostic>& diagnostics, std::ostream& os) {
  if (diagnostics.empty()) return;
  std::size_t count[3] = {0, 0, 0};
  for (const Diagnostic& d : diagnostics) ++count[static_cast<int>(d.severity)];
  os << diagnostics.size() << " diagnostic(s): " << count[0] << " error(s), " << count[1]
     << " warning(s), " << count[2] << " info\n";
  for (const Diagnostic& d : diagnostics) os << "  " << toString(d) << "\n";
}

}  // namespace afford::cli
