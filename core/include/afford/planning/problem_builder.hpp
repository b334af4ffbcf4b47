/// @file problem_builder.hpp
/// From a cell description to a planning Problem: the model (buildCell), the collision scene
/// (SRDF pairs and the task's disabled pairs, the sampled self-collision matrix, the task's
/// margins), the constraint graph (the cell's rules, the task's preplacement distances), the
/// initial configuration and the goal constraints.
///
/// Thread safety: reentrant; the Problem it returns is immutable.
#pragma once

#include <cstdint>
#include <memory>

#include "afford/cell/cell.hpp"
#include "afford/collision/allowed_collision_sampling.hpp"
#include "afford/collision/collision.hpp"
#include "afford/graph/factory.hpp"
#include "afford/io/urdf.hpp"
#include "afford/planning/planner.hpp"
#include "afford/planning/time_parametrization.hpp"

namespace afford {

struct ProblemOptions {
  /// Self-collision matrix by sampling (robots only, see AcmScope); off: SRDF pairs only.
  bool computeAcm = true;
  AcmOptions acm;
  /// Graph options; the cell's graphRules are appended to `graph.rules`.
  GraphOptions graph;
  /// Also give the goal as a configuration: the initial configuration with the goal joint
  /// values applied (robots where they start). Off: goal constraints only.
  bool goalConfigurationFromInitial = false;
};

/// The joints a problem locks: the task's locked joints, then every gripper's finger joints
/// (GripperAnnotation::fingers) that the task does not lock, at their open value in every
/// state. The planner's path keeps the fingers open; the time parametrization closes them at
/// each grasp (time_parametrization.hpp).
std::vector<LockedJoint> planningLocks(const Model& model, const TaskModel& task);

/// The Newton setting of a problem's projections: the solver's defaults with the task's error
/// threshold and iteration cap where it gives them (Problem::projection, Graph::projection).
/// Throws std::invalid_argument naming the value for a threshold <= 0 or a cap < 1.
SolverOptions projectionOptions(const TaskModel& task);

/// The time parametrization of a task's solutions: the default options with the task's
/// velocity and acceleration scaling (Problem::velocityScaling). Throws std::invalid_argument
/// naming the value for a scaling outside (0, 1].
TimeParametrizationOptions timeParametrizationOptions(const TaskModel& task);

/// Throws what buildCell, buildGraph and the collision model throw for bad input.
std::shared_ptr<const Problem> buildProblem(const CellDescription& cell,
                                            const ImportOptions& importOptions = ImportOptions(),
                                            const ProblemOptions& options = ProblemOptions());

/// The same from an already built cell.
std::shared_ptr<const Problem> buildProblem(const Cell& cell, const CellDescription& description,
                                            const ProblemOptions& options = ProblemOptions());

/// The seed of the sampled self-collision matrix of `afford solve`, `bench`, campaigns and the
/// studio. The matrix is part of the problem, not of a solve: with one seed for every solve, a
/// run's planner seed alone reproduces it (a raced run replayed from its winner's seed builds
/// the same problem), and `afford bench`'s seed k is `afford solve --seed k`.
inline constexpr std::uint64_t kCollisionMatrixSeed = 1;

/// The Problem of a cell as `afford solve` and the studio build it: default import options,
/// the collision matrix sampled with `acmSamples` samples and `seed` (0 samples: no matrix,
/// enough for commands and panels that only need the graph; solves pass
/// kCollisionMatrixSeed). Throws what buildProblem throws for bad input.
std::shared_ptr<const Problem> buildSolveProblem(const CellDescription& cell, int acmSamples,
                                                 std::uint64_t seed);

}  // namespace afford
