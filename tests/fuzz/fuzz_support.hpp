// Shared by the libFuzzer targets of tests/fuzz: a scratch folder per process and the one
// rule of every target — only the exceptions the command line turns into "exit 2, bad input"
// may leave a loader; anything else (another exception, a crash, a sanitizer report, a hang
// past -timeout) is a finding.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "afford/io/import_error.hpp"

namespace afford::fuzz {

/// A folder for this process's files, created once and reused by every input.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const auto d =
        std::filesystem::temp_directory_path() / ("afford_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path writeScratch(const std::string& name, const std::string& bytes) {
  const auto p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  return p;
}

/// Runs `body`, absorbing the exceptions that mean "bad input" at the CLI boundary.
template <class Body>
void expectOnlyBadInput(Body&& body) {
  try {
    body();
  } catch (const ImportError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::out_of_range&) {
  }
}

}  // namespace afford::fuzz
