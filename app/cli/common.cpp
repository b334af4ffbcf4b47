#include "common.hpp"

#include "afford/planning/problem_builder.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "afford/cell/examples.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/trajectory_export.hpp"

namespace afford::cli {

PluginRegistry& plugins() {
  static PluginRegistry registry;
  static const bool loaded = [] {
    std::vector<std::string> errors;
    registry.loadDefault(&errors);
    for (const auto& e : errors) std::cerr << "afford: warning: " << e << "\n";
    return true;
  }();
  (void)loaded;
  return registry;
}

void addCellInput(CLI::App* command, CellInput& input, const std::string& what) {
  auto* file = command->add_option("file", input.file, "Project file (.afford) " + what);
  auto* example = command->add_option(
      "--example", input.example, "A built-in example instead of a file (afford example --list)");
  file->excludes(example);
}

LoadedCell loadCellInput(const CellInput& input) {
  if (input.file.empty() == input.example.empty())
    throw std::invalid_argument("give a project FILE or --example NAME (not both)");
  LoadedCell out;
  if (!input.example.empty()) {
    out.cell = exampleCell(input.example);
    out.source = "example '" + input.example + "'";
    return out;
  }
  storage::OpenOptions o;
  o.readOnly = true;
  const auto db = storage::ProjectDatabase::open(input.file, o);
  out.cell = db.loadCell();
  out.settings = db.loadSettings();
  out.source = "project '" + input.file + "'";
  return out;
}

std::shared_ptr<const Problem> problemOf(const CellDescription& cell, int acmSamples,
                                         std::uint64_t seed) {
  return buildSolveProblem(cell, acmSamples, seed);
}

ProgressLine::ProgressLine() : terminal_(::isatty(::fileno(stderr)) == 1) {}

ProgressLine::~ProgressLine() {
  clear();
}

void ProgressLine::update(const std::string& text, bool force) {
  if (!terminal_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && shown_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  std::cerr << "\r\033[K" << text << std::flush;
  shown_ = true;
}

void ProgressLine::clear() {
  if (terminal_ && shown_) std::cerr << "\r\033[K" << std::flush;
  shown_ = false;
}

namespace {
void raiseCancel(int) {
  CancelOnInterrupt::flag() = true;
}
}  // namespace

std::atomic<bool>& CancelOnInterrupt::flag() {
  static std::atomic<bool> cancelled{false};
  return cancelled;
}

CancelOnInterrupt::CancelOnInterrupt() {
  flag() = false;
  previous_ = std::signal(SIGINT, raiseCancel);
  previousTerm_ = std::signal(SIGTERM, raiseCancel);
}

CancelOnInterrupt::~CancelOnInterrupt() {
  std::signal(SIGINT, previous_ == SIG_ERR ? SIG_DFL : previous_);
  std::signal(SIGTERM, previousTerm_ == SIG_ERR ? SIG_DFL : previousTerm_);
}

std::string formatSeconds(double seconds) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(seconds < 10 ? 3 : 1) << seconds << " s";
  return os.str();
}

nlohmann::json parametersJson(const ParameterSet& params) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : params.specs()) {
    nlohmann::json p = {{"name", s.name},
                        {"type", toString(s.type)},
                        {"default", formatParameterValue(s.defaultValue)},
                        {"help", s.help}};
    if (s.type == ParameterType::Int || s.type == ParameterType::Double)
      p["range"] = {s.minimum, s.maximum};
    if (s.type == ParameterType::Choice) p["choices"] = s.choices;
    list.push_back(p);
  }
  return list;
}

void printParameters(std::ostream& out, const ParameterSet& params) {
  for (const auto& s : params.specs()) {
    out << "    " << std::left << std::setw(24) << s.name << std::setw(8) << toString(s.type)
        << " default " << formatParameterValue(s.defaultValue);
    if (s.type == ParameterType::Int || s.type == ParameterType::Double)
      out << " in [" << s.minimum << ", " << s.maximum << "]";
    if (s.type == ParameterType::Choice) {
      out << " (one of:";
      for (std::size_t k = 0; k < s.choices.size(); ++k) out << (k ? ", " : " ") << s.choices[k];
      out << ")";
    }
    out << "\n      " << s.help << "\n";
  }
}

}  // namespace afford::cli
