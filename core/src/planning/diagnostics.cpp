#include "afford/planning/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "diagnoser.hpp"

namespace afford {

const char* toString(Severity severity) {
  switch (severity) {
    case Severity::Error:
      return "error";
    case Severity::Warning:
      return "warning";
    case Severity::Info:
      return "info";
  }
  return "?";
}

std::string toString(const Diagnostic& d) {
  std::string out = std::string(toString(d.severity)) + " " + d.code + ": " + d.message;
  if (!d.subjects.empty()) {
    out += " [";
    for (std::size_t k = 0; k < d.subjects.size(); ++k) out += (k ? ", " : "") + d.subjects[k];
    out += "]";
  }
  if (!d.fix.empty()) out += " (fix: " + d.fix + ")";
  return out;
}

bool CellDiagnosis::hasErrors() const {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::Error; });
}

namespace diagnostics_detail {

std::vector<Diagnostic> Diagnoser::run() {
  const bool configurationsValid = checkJointValues();
  if (configurationsValid) {
    checkCollisions(Moment::Initial, initial_);
    if (!goalJoints_.empty()) checkCollisions(Moment::Goal, goal_);
    checkSupport(Moment::Initial, initial_);
    if (!goalJoints_.empty()) checkSupport(Moment::Goal, goal_);
  }
  checkRules();
  checkGripperFrames();
  if (configurationsValid) {
    checkGraph();
    if (o_.checkReachability) checkReachability();
  }
  return std::move(out_);
}

void Diagnoser::add(Severity severity, std::string code, std::string message,
                    std::vector<std::string> subjects, std::string fix) {
  out_.push_back(
      {severity, std::move(code), std::move(message), std::move(subjects), std::move(fix)});
}

}  // namespace diagnostics_detail

namespace {

void checkOptions(const DiagnosticOptions& o) {
  if (o.reachabilitySamples < 0 || o.reachabilityConfirmationSamples < 0 ||
      o.reachabilityIterations < 1)
    throw std::invalid_argument(
        "diagnose: reachabilitySamples and reachabilityConfirmationSamples must be >= 0 and "
        "reachabilityIterations >= 1, got " +
        std::to_string(o.reachabilitySamples) + " and " + std::to_string(o.reachabilityIterations));
  for (double t : {o.placementTolerance, o.restingDepth, o.boundTolerance})
    if (!(t >= 0.0) || !std::isfinite(t))
      throw std::invalid_argument("diagnose: tolerances must be finite and >= 0, got " +
                                  std::to_string(t));
}

}  // namespace

std::vector<Diagnostic> diagnose(const CellDescription& cell, const Problem& problem,
                                 const DiagnosticOptions& options) {
  if (!problem.model || !problem.collision || !problem.graph)
    throw std::invalid_argument("diagnose: the problem has no model, collision model or graph");
  if (&problem.collision->model() != problem.model.get() ||
      &problem.graph->model() != problem.model.get())
    throw std::invalid_argument(
        "diagnose: the problem's collision model and graph are not built on its model");
  checkOptions(options);
  return diagnostics_detail::Diagnoser(cell, problem, options).run();
}

CellDiagnosis diagnoseCell(const CellDescription& cell, const ProblemFactory& factory,
                           const DiagnosticOptions& options) {
  if (!factory) throw std::invalid_argument("diagnoseCell: no problem factory");
  checkOptions(options);
  CellDescription buildable = cell;
  for (auto* values : {&buildable.initialJointValues, &buildable.goalJointValues})
    std::erase_if(*values, [](const auto& entry) {
      return std::any_of(entry.second.begin(), entry.second.end(),
                         [](double x) { return !std::isfinite(x); });
    });
  CellDiagnosis out;
  try {
    out.problem = factory(buildable);
  } catch (const std::exception& e) {
    out.diagnostics.push_back({Severity::Error,
                               "cell-does-not-build",
                               std::string("the cell does not build: ") + e.what(),
                               {},
                               "correct the model, joint value or rule the message names"});
    return out;
  }
  if (!out.problem) throw std::invalid_argument("diagnoseCell: the factory returned no problem");
  out.diagnostics = diagnose(cell, *out.problem, options);
  return out;
}

}  // namespace afford
