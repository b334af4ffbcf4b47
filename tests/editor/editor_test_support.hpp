// Helpers of the editor tests: a temp folder per test, a binary STL cube, the pick-place
// example as a project, and the deep comparison as a gtest assertion.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

#include "afford/editor/compare.hpp"
#include "afford/editor/project.hpp"

namespace afford::editor::test {

class TempFolder {
 public:
  TempFolder();
  ~TempFolder();
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// A binary STL of an axis-aligned box of `size` centred on the origin, triangles wound
/// counter-clockwise seen from outside.
void writeBoxStl(const std::filesystem::path& file, const Vector3& size);

/// The built-in pick-place example as a project state.
ProjectState pickPlace();

/// Every differing field, joined; empty when equal.
std::string differenceText(const ProjectState& a, const ProjectState& b);

}  // namespace afford::editor::test

#define EXPECT_SAME_STATE(a, b) EXPECT_EQ(::afford::editor::test::differenceText(a, b), "")
