/// @file examples.hpp
/// Afford's built-in example cells. Their models are the project's own (core/examples/),
/// embedded in the library so that a fresh build can run without any file.
#pragma once

#include <string>
#include <vector>

#include "afford/cell/cell.hpp"

namespace afford {

struct ExampleInfo {
  std::string name;
  std::string summary;
};

std::vector<ExampleInfo> listExamples();
/// Throws std::invalid_argument listing the known names when `name` is not one.
CellDescription exampleCell(const std::string& name);

}  // namespace afford
