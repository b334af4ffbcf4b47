// Programs read back (program_readers.hpp) and compared with the run they were written from:
// pick-place and handover solved with the mrrt plugin (fixed seed, stored in a real project
// file), every robot exported by every built-in post-processor through session::exportProgram,
// the joint path within the controller's rounding of the run's (within the waypoint tolerance
// for waypoint programs), the I/O sequence equal to the one the gripper events and sync points
// ask for, the timing of timed programs equal to the run's, and the export recorded.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "afford/cell/examples.hpp"
#include "afford/io/import.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/scene/scene_file.hpp"
#include "afford/session/program_export.hpp"
#include "afford/session/solve_and_store.hpp"
#include "afford/storage/project_writer.hpp"
#include "program_readers.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

using test::IoAction;
using test::ReadProgram;

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// What the program of `robot` must do with I/O, from the run's events (independent of the
// post-processors' own bookkeeping): per event in time order, who acts and who holds the object.
struct AbstractAction {
  enum class Kind { Close, Open, Signal, Wait } kind;
  int sync = -1;
  double dwell = 0.0;  ///< for the wait of the robot holding the object: the other's dwell
};

std::string prefixOf(const std::string& name) {
  return name.substr(0, name.find('/'));
}

// Events at one stop (dwells one after the other) form a group: a sync point is an event whose
// object another robot holds before or after its group.
std::vector<AbstractAction> expectedActions(const storage::RunTrajectory& t,
                                            const std::string& robot, int& syncCount) {
  std::map<std::string, std::set<std::string>> holders;
  std::vector<AbstractAction> out;
  syncCount = 0;
  const auto& events = t.events;
  for (std::size_t first = 0; first < events.size();) {
    std::size_t end = first + 1;
    while (end < events.size() &&
           std::abs(events[end].time - events[end - 1].time - events[end - 1].duration) < 1e-9)
      ++end;
    auto after = holders;
    for (std::size_t k = first; k < end; ++k) {
      auto& set = after[prefixOf(events[k].handle)];
      if (events[k].kind == GripperEvent::Kind::Close)
        set.insert(prefixOf(events[k].gripper));
      else
        set.erase(prefixOf(events[k].gripper));
    }
    for (std::size_t k = first; k < end; ++k) {
      const auto& e = events[k];
      const std::string actor = prefixOf(e.gripper), object = prefixOf(e.handle);
      std::set<std::string> others = holders[object];
      others.insert(after[object].begin(), after[object].end());
      others.erase(actor);
      const bool sync = !others.empty();
      const int index = sync ? syncCount++ : -1;
      const bool close = e.kind == GripperEvent::Kind::Close;
      if (actor == robot) {
        if (sync) out.push_back({AbstractAction::Kind::Wait, index});
        out.push_back({close ? AbstractAction::Kind::Close : AbstractAction::Kind::Open, -1});
        if (sync) out.push_back({AbstractAction::Kind::Signal, index});
      } else if (others.count(robot)) {
        out.push_back({AbstractAction::Kind::Signal, index});
        out.push_back({AbstractAction::Kind::Wait, index, e.duration});
      }
    }
    holders = std::move(after);
    first = end;
  }
  return out;
}

// The concrete I/O of a format with its default parameters.
std::vector<IoAction> concreteIo(const std::string& format, const std::vector<AbstractAction>& a,
                                 int syncs) {
  std::vector<IoAction> out;
  auto syncOut = [&](int k) -> std::string {
    if (format == "urscript") return "standard " + std::to_string(4 + k);
    if (format == "rapid") return "do_sync" + std::to_string(k + 1);
    if (format == "krl") return "$OUT[" + std::to_string(10 + k) + "]";
    return "sync" + std::to_string(k + 1);
  };
  auto syncIn = [&](int k) -> std::string {
    if (format == "urscript") return "in " + std::to_string(4 + k);
    if (format == "rapid") return "di_sync" + std::to_string(k + 1);
    if (format == "krl") return "$IN[" + std::to_string(10 + k) + "]";
    return "sync" + std::to_string(k + 1);
  };
  const std::string gripper = format == "urscript" ? "standard 0"
                              : format == "rapid"  ? "doGripper"
                              : format == "krl"    ? "$OUT[1]"
                                                   : "gripper";
  if (format != "joint-trajectory")
    for (int k = 0; k < syncs; ++k) out.push_back({IoAction::Kind::Output, syncOut(k), 0.0});
  for (const AbstractAction& x : a) switch (x.kind) {
      case AbstractAction::Kind::Close:
        out.push_back({IoAction::Kind::Output, gripper, 1.0});
        break;
      case AbstractAction::Kind::Open:
        out.push_back({IoAction::Kind::Output, gripper, 0.0});
        break;
      case AbstractAction::Kind::Signal:
        out.push_back({IoAction::Kind::Output, syncOut(x.sync), 1.0});
        break;
      case AbstractAction::Kind::Wait:
        out.push_back({IoAction::Kind::Wait, syncIn(x.sync), 1.0});
        break;
    }
  return out;
}

// Controller rounding: one unit of the last digit written (half of it for plain rounding, a
// whole one where a value is rounded toward the inside of a joint limit): 1e-9 rad (ROS),
// 1e-8 rad (URScript), 1e-4 deg = 1.7e-6 rad (RAPID, KRL: 32-bit reals).
constexpr double kRosRounding = 1e-9 + 1e-12;
constexpr double kRadRounding = 1e-8 + 1e-12;
constexpr double kDegRounding = 1e-4 * 3.14159265358979 / 180.0 + 1e-12;

struct SolvedExample {
  std::filesystem::path project;
  std::shared_ptr<const Model> model;
  storage::RunRecord run;
};

class ProgramRoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    registry_ = new PluginRegistry();
    std::vector<std::string> errors;
    registry_->loadFolders({AFFORD_BUILD_PLUGIN_DIR}, &errors);
    for (const auto& e : errors) ADD_FAILURE() << e;
    folder_ = std::filesystem::temp_directory_path() /
              ("afford-round-trip-" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder_);
    examples_ = new std::map<std::string, SolvedExample>();
    measured_ = new std::vector<Measured>();
  }
  static void TearDownTestSuite() {
    // The measured round-trip errors (docs/benchmarks.md#post-processors).
    std::printf("\n%-11s %-10s %-17s %-40s %12s %12s %6s\n", "example", "robot", "format",
                "parameters", "program->run", "run->program", "I/O");
    for (const Measured& m : *measured_)
      std::printf("%-11s %-10s %-17s %-40s %12.3g %12.3g %6s\n", m.example.c_str(), m.robot.c_str(),
                  m.format.c_str(), m.parameters.c_str(), m.error, m.coverage,
                  m.ioEqual ? "equal" : "DIFF");
    delete measured_;
    std::error_code ec;
    std::filesystem::remove_all(folder_, ec);
    delete examples_;
    delete registry_;
  }

  // The example solved once per process, when a test first needs it (ctest runs every test in
  // a process of its own).
  const SolvedExample& solved(const std::string& name) {
    if (!examples_->count(name)) {
      CellDescription cell;
      if (name == "ur5-box") {
        SceneOptions options;
        options.packageRoots = {*test::sharedDataDir()};
        cell = loadSceneFile(
                   std::filesystem::path(AFFORD_SOURCE_DIR) / "docs/examples/ur5-box.yaml", options)
                   .cell;
      } else {
        cell = exampleCell(name);
      }
      SolveSettings settings;
      settings.seed = 3;
      settings.timeLimit = 600.0;  // a cap only (loaded machines): the iteration count decides
      settings.maxIterations = 20000;
      SolvedExample ex;
      ex.project = folder_ / (name + ".afford");
      storage::writeProject(cell, settings, ex.project.string(), true);
      auto db = storage::ProjectDatabase::open(ex.project);
      const auto stored = session::solveAndStore(
          db, *registry_, cell, buildSolveProblem(cell, 500, settings.seed), settings);
      ex.run = db.loadRun(stored.run);
      ex.model = buildCell(db.loadCell(), ImportOptions()).model;
      (*examples_)[name] = ex;
    }
    const SolvedExample& ex = examples_->at(name);
    EXPECT_EQ(ex.run.status, storage::RunStatus::Solved) << name << ", seed 3";
    return ex;
  }

  // Exports, reads back and compares; returns the largest joint error of the path.
  double roundTrip(const std::string& example, const std::string& robot, const std::string& format,
                   const std::vector<std::string>& parameters, double tolerance,
                   bool compareTiming) {
    const SolvedExample& ex = solved(example);
    if (ex.run.status != storage::RunStatus::Solved) return 0.0;
    const auto out =
        folder_ / (example + "-" + robot + "-" + format + "-" + std::to_string(counter_++));
    auto db = storage::ProjectDatabase::open(ex.project);
    session::ProgramExportRequest request;
    request.postProcessor = format;
    request.robot = robot;
    request.parameters = parameters;
    request.outputDirectory = out;
    const auto result = session::exportProgram(db, *registry_, request);
    const RobotTrajectory reference =
        session::robotTrajectoryOfRun(*ex.model, ex.run, robot, "", "");
    std::vector<bool> prismatic;
    for (const ProgramJoint& j : reference.joints)
      prismatic.push_back(j.type == JointType::Prismatic);
    std::vector<ProgramFile> files;
    for (const auto& f : result.files) files.push_back({f.filename().string(), slurp(f)});
    EXPECT_EQ(session::programHash(files), result.outputHash);
    ReadProgram read;
    if (format == "urscript") read = test::readUrScript(files[0].content);
    if (format == "rapid") read = test::readRapid(files[0].content, prismatic);
    if (format == "krl") read = test::readKrl(files[0].content, files[1].content, prismatic);
    if (format == "joint-trajectory")
      read = test::readJointTrajectory(files[0].content, files[1].content);
    EXPECT_NE(read.header.find("run " + std::to_string(ex.run.id)), std::string::npos);
    EXPECT_NE(read.header.find("seed 3"), std::string::npos);
    EXPECT_NE(read.header.find("cell " + example), std::string::npos);

    // Program points on the run's path within `tolerance`; the run's samples on the program's
    // path within it too, or within the servo interpolation for servoj set-points.
    const bool servo = format == "urscript" && std::find(parameters.begin(), parameters.end(),
                                                         "motion=movej") == parameters.end();
    const double error = test::pathDeviation(read.positions, reference.positions, tolerance);
    // servoj: the controller interpolates linearly between set-points one period apart; in one
    // period a joint moves at most vmax * period, so the run's path lies within half of that
    // of the chord.
    double servoInterpolation = 0.0;
    for (const ProgramJoint& j : reference.joints)
      servoInterpolation = std::max(servoInterpolation, 0.5 * j.velocityLimit * 0.008);
    const double coverage = test::pathDeviation(reference.positions, read.positions,
                                                servo ? servoInterpolation : tolerance);
    EXPECT_LE(error, tolerance) << example << " " << robot << " " << format;
    EXPECT_LE(coverage, servo ? servoInterpolation : tolerance)
        << example << " " << robot << " " << format << ": run samples off the program's path";
    for (std::size_t j = 0; j < reference.joints.size(); ++j) {
      EXPECT_NEAR(read.positions.front()[j], reference.positions.front()[j], 1e-6);
      EXPECT_NEAR(read.positions.back()[j], reference.positions.back()[j], 1e-6);
    }
    if (servo) {
      // servoj set-points: the velocity between consecutive ones stays within the run's limits.
      double worst = 0.0;
      for (std::size_t i = 2; i < read.positions.size(); ++i)
        if (read.times[i] > read.times[i - 1])
          for (std::size_t j = 0; j < reference.joints.size(); ++j)
            worst = std::max(worst, std::abs(read.positions[i][j] - read.positions[i - 1][j]) /
                                        (read.times[i] - read.times[i - 1]) /
                                        reference.joints[j].velocityLimit);
      EXPECT_LE(worst, 1.0 + 1e-6) << "share of the velocity limit";
    }
    int syncs = 0;
    const auto actions = expectedActions(*ex.run.trajectory, robot, syncs);
    const auto expected = concreteIo(format, actions, syncs);
    EXPECT_EQ(read.io, expected) << example << " " << robot << " " << format;
    std::string given;
    for (const std::string& p : parameters) given += (given.empty() ? "" : " ") + p;
    measured_->push_back({example, robot, format, given.empty() ? "(defaults)" : given, error,
                          coverage, read.io == expected});
    if (compareTiming) {
      // servoj's last set-point of a motion lands on its end within one period; RAPID writes
      // \T in ms (half a ms of rounding per move); ROS keeps nanoseconds.
      const double slack = format == "urscript"           ? 0.2
                           : format == "rapid"            ? 0.0005 * double(read.positions.size())
                           : format == "joint-trajectory" ? 1e-6
                                                          : 0.0;
      // A sequential program waiting for the other robot (a passive sync point) does not count
      // the other's dwell: the reader cannot know how long a wait lasts (ROS times are
      // absolute).
      double waited = 0.0;
      if (format != "joint-trajectory")
        for (const AbstractAction& a : actions)
          if (a.kind == AbstractAction::Kind::Wait) waited += a.dwell;
      EXPECT_NEAR(read.times.back() + waited, reference.times.back(), slack) << format;
    }
    // The export is recorded with the run, the parameters and the hash of what was written.
    const auto exports = db.listExports();
    EXPECT_FALSE(exports.empty());
    if (!exports.empty()) {
      EXPECT_EQ(exports.back().id, result.exportId);
      EXPECT_EQ(exports.back().run, ex.run.id);
      EXPECT_EQ(exports.back().postProcessor, format);
      EXPECT_EQ(exports.back().robot, robot);
      EXPECT_EQ(exports.back().parameters, parameters);
      EXPECT_EQ(exports.back().outputHash, result.outputHash);
    }
    return error;
  }

  std::vector<std::string> robots(const std::string& example) {
    return robotNames(*solved(example).model);
  }

  static inline PluginRegistry* registry_ = nullptr;
  static inline std::filesystem::path folder_;
  static inline std::map<std::string, SolvedExample>* examples_ = nullptr;
  static inline int counter_ = 0;
  struct Measured {
    std::string example, robot, format, parameters;
    double error = 0.0, coverage = 0.0;
    bool ioEqual = false;
  };
  static inline std::vector<Measured>* measured_ = nullptr;
};

TEST_F(ProgramRoundTrip, JointTrajectoryKeepsEverySampleAndTheTiming) {
  for (const char* example : {"pick-place", "handover"})
    for (const std::string& robot : robots(example))
      roundTrip(example, robot, "joint-trajectory", {}, kRosRounding, true);
}

TEST_F(ProgramRoundTrip, UrScriptServojFollowsTheRunAtTheControllerPeriod) {
  for (const char* example : {"pick-place", "handover"})
    for (const std::string& robot : robots(example))
      if (programJointsOf(*solved(example).model, robot).size() == 6)
        roundTrip(example, robot, "urscript", {}, kRadRounding, true);
}

TEST_F(ProgramRoundTrip, UrScriptMovejStaysWithinTheWaypointTolerance) {
  for (const std::string& robot : robots("pick-place")) {
    roundTrip("pick-place", robot, "urscript",
              {"motion=movej", "waypoint_tolerance=0.02", "blend_radius=0.005"},
              0.02 + kRadRounding, true);
    roundTrip("pick-place", robot, "urscript", {"motion=movej", "waypoint_tolerance=0"},
              kRadRounding, true);
  }
}

TEST_F(ProgramRoundTrip, RapidMoveAbsJStaysWithinTheWaypointToleranceAndKeepsTheTiming) {
  for (const char* example : {"pick-place", "handover"})
    for (const std::string& robot : robots(example)) {
      roundTrip(example, robot, "rapid", {}, 0.01 + kDegRounding, true);
      roundTrip(example, robot, "rapid", {"waypoint_tolerance=0"}, kDegRounding, true);
    }
}

TEST_F(ProgramRoundTrip, KrlSplineAndPtpStayWithinTheWaypointTolerance) {
  for (const char* example : {"pick-place", "handover"})
    for (const std::string& robot : robots(example)) {
      roundTrip(example, robot, "krl", {}, 0.01 + kDegRounding, false);
      roundTrip(example, robot, "krl", {"motion=ptp", "waypoint_tolerance=0"}, kDegRounding, false);
    }
}

TEST_F(ProgramRoundTrip, Ur5BoxOnThirdPartyModelsRoundTripsInEveryFormat) {
  AFFORD_REQUIRE_SHARED_DATA(shared);
  for (const std::string& robot : robots("ur5-box")) {
    roundTrip("ur5-box", robot, "joint-trajectory", {}, kRosRounding, true);
    roundTrip("ur5-box", robot, "urscript", {}, kRadRounding, true);
    roundTrip("ur5-box", robot, "urscript", {"motion=movej", "blend_radius=0.01"},
              0.01 + kRadRounding, true);
    roundTrip("ur5-box", robot, "rapid", {}, 0.01 + kDegRounding, true);
    roundTrip("ur5-box", robot, "krl", {}, 0.01 + kDegRounding, false);
    roundTrip("ur5-box", robot, "krl", {"waypoint_tolerance=0"}, kDegRounding, false);
  }
}

TEST_F(ProgramRoundTrip, HandoverSynchronizesBothRobotsAtTheSharedEvents) {
  const SolvedExample& ex = solved("handover");
  if (ex.run.status != storage::RunStatus::Solved) return;
  const auto names = robots("handover");
  ASSERT_EQ(names.size(), 2u);
  int syncs = 0;
  const auto first = expectedActions(*ex.run.trajectory, names[0], syncs);
  EXPECT_GE(syncs, 1) << "the bar passes from one gripper to the other";
  // Each sync point appears in both programs: one robot waits where the other signals.
  const auto second = expectedActions(*ex.run.trajectory, names[1], syncs);
  std::map<int, int> seen;
  for (const auto* list : {&first, &second})
    for (const AbstractAction& a : *list)
      if (a.sync >= 0) ++seen[a.sync];
  for (int k = 0; k < syncs; ++k) EXPECT_EQ(seen[k], 4) << "sync " << k;
  // The names the user gives replace the defaults in both programs.
  std::string given;
  for (int k = 0; k < syncs; ++k) given += (k ? "," : "") + std::string("pass") + std::to_string(k);
  auto db = storage::ProjectDatabase::open(ex.project);
  for (const std::string& robot : names) {
    session::ProgramExportRequest request{
        std::nullopt, "rapid", robot, {"sync_names=" + given}, folder_ / ("named-" + robot)};
    const auto result = session::exportProgram(db, *registry_, request);
    const std::string text = slurp(result.files.front());
    EXPECT_NE(text.find("WaitDI di_pass0, 1;"), std::string::npos) << text.substr(0, 2000);
    EXPECT_NE(text.find("SetDO do_pass0, 1;"), std::string::npos);
  }
}

TEST_F(ProgramRoundTrip, ExtractionKeepsTheRobotsOwnChainJointsWithTheirValues) {
  const SolvedExample& ex = solved("pick-place");
  if (ex.run.status != storage::RunStatus::Solved) return;
  const Model& model = *ex.model;
  const RobotTrajectory t = session::robotTrajectoryOfRun(model, ex.run, "arm", "p", "c");
  // The six arm joints, base to tool; the finger joints are the gripper's, not axes.
  ASSERT_EQ(t.joints.size(), 6u);
  EXPECT_EQ(t.joints.front().name, "arm/shoulder_pan_joint");
  EXPECT_EQ(t.joints.back().name, "arm/wrist_3_joint");
  for (std::size_t k = 0; k < t.size(); k += 7)
    for (std::size_t j = 0; j < 6; ++j) {
      const Joint& joint = model.joints[model.jointIndex(t.joints[j].name)];
      EXPECT_EQ(t.positions[k][j], ex.run.trajectory->configurations[k][joint.idxQ]);
      EXPECT_EQ(t.velocities[k][j], ex.run.trajectory->velocities[k][joint.idxV]);
    }
  EXPECT_EQ(t.joints[2].velocityLimit, 2.5);  // elbow_joint in common/arm.urdf
  try {
    session::robotTrajectoryOfRun(model, ex.run, "box", "p", "c");
    FAIL() << "exported an object as a robot";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robots: arm"), std::string::npos) << e.what();
  }
}

TEST_F(ProgramRoundTrip, RefusedExportsWriteNothingAndRecordNothing) {
  const SolvedExample& ex = solved("pick-place");
  auto db = storage::ProjectDatabase::open(ex.project);
  const std::size_t before = db.listExports().size();
  const auto out = folder_ / "refused";
  const std::vector<session::ProgramExportRequest> bad = {
      {std::nullopt, "urscript", "nobody", {}, out},
      {std::nullopt, "urscript", "arm", {"period=5"}, out},
      {std::nullopt, "urscript", "arm", {"no_such=1"}, out},
      {std::nullopt, "fanuc", "arm", {}, out},
      {std::nullopt, "joint-trajectory", "arm", {"program_name=two words"}, out},
  };
  for (const auto& request : bad)
    EXPECT_THROW(session::exportProgram(db, *registry_, request), std::invalid_argument)
        << request.postProcessor << " " << request.robot;
  EXPECT_FALSE(std::filesystem::exists(out) && !std::filesystem::is_empty(out));
  EXPECT_EQ(db.listExports().size(), before);
}

}  // namespace
}  // namespace afford
