// Numbers in messages of the solution checker and the diagnostics: three significant digits,
// enough to tell values apart without flooding a line.
#pragma once

#include <sstream>
#include <string>

namespace afford {

inline std::string shortNumber(double x) {
  std::ostringstream os;
  os.precision(3);
  os << x;
  return os.str();
}

}  // namespace afford
