#include "editor_test_support.hpp"

#include <fstream>
#include <random>

#include "afford/cell/examples.hpp"

namespace afford::editor::test {

TempFolder::TempFolder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  path_ = std::filesystem::temp_directory_path() /
          (std::string("afford_editor_") + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempFolder::~TempFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

ProjectState pickPlace() {
  ProjectState s;
  s.cell = exampleCell("pick-place");
  return s;
}

std::string differenceText(const ProjectState& a, const ProjectState& b) {
  std::string out;
  for (const std::string& d : differences(a, b)) out += d + "; ";
  return out;
}

}  // namespace afford::editor::test
