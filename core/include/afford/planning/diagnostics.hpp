/// @file diagnostics.hpp
/// Task diagnostics: checks run before Solve (and by `afford check`) that say what is wrong
/// with a cell, each finding with a severity, the objects concerned and a suggested fix. They
/// are a pure function of a cell description and its Problem, so the CLI, the editor and the
/// studio report the same findings. docs/diagnostics.md lists every code.
///
/// The checks, in the order they are reported:
///  1. joint values: non-finite values and values outside the joint limits, in the initial
///     configuration and in the goal (`joint-value-not-finite`, `joint-value-invalid`,
///     `initial-out-of-limits`, `goal-out-of-limits`);
///  2. collisions of the initial configuration, and of the goal configuration (the goal joint
///     values written into the initial configuration, pairs of robots left free by the goal
///     ignored), tolerating an object resting on its support and a held object against its
///     gripper's fingers (`initial-collision`, `goal-collision`);
///  3. support: every object with a free root is held by a gripper or rests on a support
///     polygon (`initial-floating`, `goal-floating`: in the air; `initial-unstable`,
///     `goal-unstable`: touching but tilted, sunk or overhanging);
///  4. annotations the rules make useless (`handle-not-graspable`, `gripper-grasps-nothing`,
///     `rule-matches-nothing`);
///  5. the constraint graph: the state of the initial configuration, a path of transitions to
///     a state compatible with the goal, and a grasp on that path of every object that must
///     move (`initial-state-unknown`, `goal-state-unreachable`, `object-cannot-move`);
///  6. reachability: per handle of an object, whether a gripper the rules allow reaches it
///     collision-free at the object's initial pose (and at its goal pose when it moves), by
///     Newton projection of the grasp from seeded random starts (`handle-unreachable`,
///     `goal-handle-unreachable`; Info when another handle of the object is reachable, Error
///     when none is and the object must move there, Warning when none is and it need not).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/planning/planner.hpp"

namespace afford {

enum class Severity {
  Error,    ///< Solve cannot succeed (or is refused): fix it first
  Warning,  ///< probably a mistake, Solve may still succeed
  Info,     ///< worth knowing (an unreachable handle among reachable ones)
};
/// "error", "warning", "info".
const char* toString(Severity severity);

struct Diagnostic {
  Severity severity = Severity::Error;
  /// Stable identifier of the check, e.g. "initial-collision" (docs/diagnostics.md).
  std::string code;
  /// One sentence naming the objects and values concerned.
  std::string message;
  /// Prefixed names of the parts, links, joints, handles, grippers or rules concerned (a rule
  /// is named "rule N", N from 0).
  std::vector<std::string> subjects;
  /// What to change in the cell.
  std::string fix;
};

/// "error initial-collision: <message> [subjects] (fix: <fix>)".
std::string toString(const Diagnostic& diagnostic);

struct DiagnosticOptions {
  /// Random starts per (handle, gripper) pair of the reachability check, beyond the start at
  /// the initial configuration; 0 tries the initial configuration only. The check stops at
  /// the first start that reaches the handle collision-free, so reachable handles cost few.
  int reachabilitySamples = 12;
  /// Random starts of a second look at an object none of whose handles was reached with
  /// reachabilitySamples, before it is reported unreachable (Error or Warning): only cells
  /// with such an object pay for it. Not above reachabilitySamples: no second look.
  int reachabilityConfirmationSamples = 200;
  /// Seed of the reachability starts; the same seed gives the same diagnostics.
  std::uint64_t seed = 1;
  /// Newton iterations per reachability start.
  int reachabilityIterations = 40;
  /// Run the reachability check at all (it is the only costly one).
  bool checkReachability = true;
  /// Distance to a support plane (m) and sine of the angle between opposed normals below
  /// which a contact polygon rests; also the tolerance of "held" (gripper on handle) and of
  /// graph state membership.
  double placementTolerance = 1e-6;
  /// Penetration (m) accepted between an object and the support it rests on.
  double restingDepth = 1e-5;
  /// Joint values may exceed their limits by this much.
  double boundTolerance = 1e-9;
};

/// Runs every check on `cell` and its Problem (as built by buildProblem(cell)). Joint values
/// are read from the description (so a non-finite one is reported by name), configurations
/// from the problem: Problem::initial, and the goal as Problem::initial with the finite,
/// well-formed entries of cell.goalJointValues applied.
/// Preconditions: problem has a model, a collision model and a graph built from `cell`;
/// throws std::invalid_argument otherwise, or for negative sample or iteration counts or
/// tolerances. Deterministic: the same inputs and seed give the same list.
/// Thread safety: reentrant (own scratch per call; the Problem is only read).
/// Complexity: a few collision queries and graph searches (O(states + transitions)), plus at
/// most (handles × allowed grippers × 2 × (reachabilitySamples + 1)) Newton projections of
/// reachabilityIterations steps each, plus (reachabilityConfirmationSamples + 1) per pair of
/// an object found unreachable, with one collision query per converged projection.
std::vector<Diagnostic> diagnose(const CellDescription& cell, const Problem& problem,
                                 const DiagnosticOptions& options = DiagnosticOptions());

/// Builds the Problem of a cell, e.g. `[](const CellDescription& c) { return buildProblem(c); }`.
using ProblemFactory = std::function<std::shared_ptr<const Problem>(const CellDescription&)>;

struct CellDiagnosis {
  std::vector<Diagnostic> diagnostics;
  /// The problem the diagnostics were computed on; null when the cell does not build. When
  /// a joint value was not finite it is built without that value (the joint at its neutral
  /// value, or left out of the goal): solve it only when hasErrors() is false.
  std::shared_ptr<const Problem> problem;
  bool hasErrors() const;
};

/// diagnose() for a cell that may not build: builds its problem with `factory` from a copy of
/// the cell without non-finite joint values (which buildCell refuses), then runs diagnose on
/// the original cell. A factory exception (bad model, unknown joint, invalid rule) becomes one
/// Error "cell-does-not-build" carrying its message, with a null problem.
/// Thread safety and determinism: as diagnose, given a reentrant, deterministic factory.
CellDiagnosis diagnoseCell(const CellDescription& cell, const ProblemFactory& factory,
                           const DiagnosticOptions& options = DiagnosticOptions());

}  // namespace afford
