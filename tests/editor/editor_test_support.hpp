// Helpers of the editor tests: a temp folder per test, a binary STL cube, the pick-place
// example as a project, and the deep comparison as a gtest assertion.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

#include "afford/editor/compare.hpp"
#include "afford/editor/project.hpp"
#include "test_support.hpp"

namespace afford::editor::test {

class TempFolder {
 public:
  TempFolder();
  ~TempFolder();
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

using afford::test::writeBoxStl;  // tests/support

/// The built-in pick-place example as a project state.
ProjectState pickPlace();

/// Every differing field, joined; empty when equal.
std::string differenceText(const ProjectState& a, const ProjectState& b);

}  // namespace afford::editor::test

#define EXPECT_SAME_STATE(a, b) EXPECT_EQ(::afford::editor::test::differenceText(a, b), "")
