// Shared helpers for Afford's test suites: locating ../shared/data, building small models in
// code, and finite differences on the configuration Lie group.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <random>
#include <string>

#include "afford/model/builder.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/planning/planner.hpp"

namespace afford::test {

/// What a shell command printed on stdout and its exit status (-1 when it did not exit
/// normally, e.g. killed by a signal).
struct CommandRun {
  int status = -1;
  std::string out;
};
/// Runs `command` with popen (through /bin/sh, so "2>&1" works) and waits for it.
CommandRun runCommand(const std::string& command);

/// ../shared/data next to the project root, or $AFFORD_SHARED_DATA; nullopt when absent.
std::optional<std::filesystem::path> sharedDataDir();

/// Skips the current test with a clear message when ../shared/data is absent.
#define AFFORD_REQUIRE_SHARED_DATA(var)                                                    \
  const auto var##_opt = ::afford::test::sharedDataDir();                                  \
  if (!var##_opt)                                                                          \
    GTEST_SKIP() << "third-party models not found: ../shared/data (beside the project "    \
                    "root) or $AFFORD_SHARED_DATA is absent, so this conformance test is " \
                    "skipped";                                                             \
  const std::filesystem::path var = *var##_opt

/// A link with one box collision geometry of the given size centred at `origin`.
LinkDescription boxLink(const std::string& name, const Vector3& size, const SE3& origin = SE3());

/// A serial chain: joints[k] connects link_k to link_{k+1}, with the given origins and axes.
RobotDescription serialChain(const std::string& name, const std::vector<JointType>& types,
                             const std::vector<SE3>& origins, const std::vector<Vector3>& axes);

/// A model exercising every joint type: a planar base, a revolute, a continuous and a
/// prismatic joint, and a free-flying object; plus a mimic joint. Every link has a mass.
std::shared_ptr<const Model> allJointTypesModel();

/// Romeo (example-robot-data under `data`, ../shared/data) as the part "romeo" on a floating
/// root bounded as in docs/examples/romeo-placard.yaml; `description` receives its URDF
/// description when not null. Throws ImportError when the files are unreadable.
std::shared_ptr<const Model> romeoModel(const std::filesystem::path& data,
                                        RobotDescription* description = nullptr);

/// Central finite differences of a frame's placement along each tangent direction, as the
/// twist log6(M(q)^-1 M(q ⊕ h e_k)) / h in the frame's local axes (Local reference).
Matrix6X finiteDifferenceLocalJacobian(const Model& model, FrameIndex frame, const Vector& q,
                                       double h = 1e-6);

/// Writes a binary STL of an axis-aligned box of `size` centred on the origin, 12 triangles
/// wound counter-clockwise seen from outside (faces +x, -x, +y, -y, +z, -z, two each).
void writeBoxStl(const std::filesystem::path& file, const Vector3& size);

/// The Problem of a built-in example (buildProblem with default import options and a
/// self-collision matrix of `acmSamples` samples), built once per name and sample count per
/// process. Not thread-safe (tests call it from their main thread).
std::shared_ptr<const Problem> cachedExampleProblem(const std::string& name, int acmSamples);

}  // namespace afford::test
