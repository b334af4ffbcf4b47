// Helpers for the importer tests: a per-test temporary folder and small files written into it.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "afford/io/import_error.hpp"

namespace afford::test {

/// A fresh folder under the system temp directory, removed at destruction.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("afford_io_") + (info ? info->test_suite_name() : "x") + "_" +
                       (info ? info->name() : "y");
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// Runs f, expecting an ImportError; returns it (fails the test otherwise).
template <class F>
ImportError expectImportError(F&& f) {
  try {
    f();
  } catch (const ImportError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ImportError, got another exception: " << e.what();
    return ImportError("", 0, "", "wrong exception");
  }
  ADD_FAILURE() << "expected ImportError, nothing thrown";
  return ImportError("", 0, "", "nothing thrown");
}

}  // namespace afford::test
