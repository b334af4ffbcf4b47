// Trajectory export (afford/planning/trajectory_export.hpp): a real pick-place solution (mrrt
// plugin, seeded) time-parametrized, written as JSON and read back equal, checked against the
// required fields and types of docs/trajectory.schema.json, and written as CSV.
#include "afford/planning/trajectory_export.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/io/import_error.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

using nlohmann::json;

/// pick-place solved once for the suite (seed 7, as Mrrt.SameSeedSamePath) and parametrized.
class TrajectoryExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ProblemOptions o;
    o.acm.samples = 500;
    problem_ = buildProblem(exampleCell("pick-place"), ImportOptions(), o);
    registry_ = new PluginRegistry();
    registry_->loadModule(std::filesystem::path(AFFORD_MRRT_PLUGIN_DIR) / "afford-mrrt.so");
    auto planner = registry_->createPlanner("mrrt");
    planner->setup(problem_, 7);
    StopCondition stop;
    stop.maxIterations = 3000;
    stop.timeLimit = 60.0;  // a cap only: the iteration count decides
    status_ = planner->solve(stop);
    if (status_ == PlannerStatus::Solved) {
      path_ = planner->solution();
      trajectory_ = new Trajectory(timeParametrize(*path_, problem_->graph.get()));
    }
  }
  static void TearDownTestSuite() {
    delete trajectory_;
    path_.reset();
    delete registry_;
    problem_.reset();
  }
  void SetUp() override {
    ASSERT_EQ(status_, PlannerStatus::Solved) << "pick-place, seed 7, 3000 iterations";
  }

  TrajectoryExport exported() const {
    TrajectoryMetadata meta;
    meta.cell = "pick-place";
    meta.planner = "mrrt";
    meta.optimizer = "none";
    meta.seed = 7;
    return makeTrajectoryExport(*trajectory_, *problem_->model, *problem_->graph, meta);
  }

  static inline std::shared_ptr<const Problem> problem_;
  static inline PluginRegistry* registry_ = nullptr;
  static inline PlannerStatus status_ = PlannerStatus::Cancelled;
  static inline Trajectory* trajectory_ = nullptr;
  static inline std::shared_ptr<const PathVector> path_;
};

/// Checks `value` against the subset of JSON Schema the trajectory schema uses: type, const,
/// enum, required, properties, additionalProperties: false, items, minimum.
void expectConforms(const json& value, const json& schema, const std::string& path) {
  if (schema.contains("const")) {
    EXPECT_EQ(value, schema["const"]) << path;
  }
  if (schema.contains("enum")) {
    bool listed = false;
    for (const json& e : schema["enum"]) listed = listed || e == value;
    EXPECT_TRUE(listed) << path << ": " << value.dump();
  }
  if (schema.contains("type")) {
    const std::string type = schema["type"];
    const bool ok = type == "object"    ? value.is_object()
                    : type == "array"   ? value.is_array()
                    : type == "string"  ? value.is_string()
                    : type == "integer" ? value.is_number_integer()
                    : type == "number"  ? value.is_number()
                                        : false;
    ASSERT_TRUE(ok) << path << " should be " << type << ", is " << value.type_name();
  }
  if (schema.contains("minimum") && value.is_number()) {
    EXPECT_GE(value.get<double>(), schema["minimum"].get<double>()) << path;
  }
  if (value.is_object()) {
    for (const json& key : schema.value("required", json::array()))
      EXPECT_TRUE(value.contains(key.get<std::string>())) << path << " lacks " << key;
    const json properties = schema.value("properties", json::object());
    for (const auto& [key, item] : value.items()) {
      if (properties.contains(key))
        expectConforms(item, properties[key], path + "." + key);
      else
        EXPECT_TRUE(schema.value("additionalProperties", true)) << path << " has extra " << key;
    }
  }
  if (value.is_array() && schema.contains("items"))
    for (std::size_t i = 0; i < value.size(); ++i)
      expectConforms(value[i], schema["items"], path + "[" + std::to_string(i) + "]");
}

TEST(TrajectoryExportNames, CoordinateNamesFollowTheConfigurationLayout) {
  const Cell cell = buildCell(exampleCell("pick-place"), ImportOptions());
  const std::vector<std::string> names = configurationCoordinateNames(*cell.model);
  ASSERT_EQ(static_cast<int>(names.size()), cell.model->nq);
  EXPECT_EQ(names.front(), "arm/shoulder_pan_joint");
  const Joint& box = cell.model->joints[cell.model->jointIndex("box/root_joint")];
  const char* suffixes[] = {".x", ".y", ".z", ".qx", ".qy", ".qz", ".qw"};
  for (int k = 0; k < 7; ++k)
    EXPECT_EQ(names[box.idxQ + k], std::string("box/root_joint") + suffixes[k]);
  for (const std::string& n : names) EXPECT_FALSE(n.empty());
}

TEST_F(TrajectoryExportTest, NamesEverySampleAndEvent) {
  const TrajectoryExport d = exported();
  const Model& model = *problem_->model;
  ASSERT_EQ(d.size(), trajectory_->size());
  EXPECT_EQ(d.coordinateNames, configurationCoordinateNames(model));
  EXPECT_EQ(d.duration, trajectory_->duration);
  EXPECT_EQ(d.metadata.affordVersion, AFFORD_VERSION_STRING);
  for (std::size_t k = 0; k < d.size(); ++k) {
    EXPECT_EQ(d.transitions[k], problem_->graph->transition(trajectory_->transitions[k]).name);
    ASSERT_EQ(static_cast<int>(d.configurations[k].size()), model.nq);
  }
  ASSERT_FALSE(d.events.empty()) << "pick-place grasps and releases the box";
  EXPECT_EQ(d.events.front().kind, GripperEvent::Kind::Close);
  EXPECT_EQ(d.events.front().gripper, "arm/gripper");
  EXPECT_EQ(d.events.front().handle.rfind("box/", 0), 0u) << d.events.front().handle;
  EXPECT_EQ(d.events.back().kind, GripperEvent::Kind::Open);
}

TEST_F(TrajectoryExportTest, JsonReadsBackEqual) {
  const TrajectoryExport d = exported();
  std::stringstream text;
  writeTrajectoryJson(text, d);
  const TrajectoryExport back = readTrajectoryJson(text, "pick-place.json");
  EXPECT_EQ(back.metadata, d.metadata);
  EXPECT_EQ(back.coordinateNames, d.coordinateNames);
  EXPECT_EQ(back.duration, d.duration);
  EXPECT_EQ(back.times, d.times) << "shortest round-trip digits: exact";
  EXPECT_EQ(back.segments, d.segments);
  EXPECT_EQ(back.transitions, d.transitions);
  EXPECT_EQ(back.configurations, d.configurations);
  EXPECT_EQ(back.events, d.events);
}

TEST_F(TrajectoryExportTest, JsonConformsToTheSchema) {
  std::ifstream schemaFile(std::filesystem::path(AFFORD_SOURCE_DIR) /
                           "docs/trajectory.schema.json");
  ASSERT_TRUE(schemaFile) << "docs/trajectory.schema.json";
  const json schema = json::parse(schemaFile);
  EXPECT_EQ(schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
  std::stringstream text;
  writeTrajectoryJson(text, exported());
  const json doc = json::parse(text.str());
  expectConforms(doc, schema, "$");
  for (const json& sample : doc["samples"])
    ASSERT_EQ(sample["q"].size(), doc["coordinates"].size());
}

TEST_F(TrajectoryExportTest, CsvHasOneColumnPerCoordinateAndMonotoneTimes) {
  const TrajectoryExport d = exported();
  std::stringstream csv;
  writeTrajectoryCsv(csv, d);
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const auto split = [](const std::string& row) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (char c : row) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        fields.push_back(field), field.clear();
      else
        field += c;
    }
    fields.push_back(field);
    return fields;
  };
  const auto header = split(line);
  const std::size_t columns = static_cast<std::size_t>(problem_->model->nq) + 3;
  ASSERT_EQ(header.size(), columns);
  EXPECT_EQ(header[0], "time");
  EXPECT_EQ(header[1], "segment");
  EXPECT_EQ(header[2], "transition");
  EXPECT_EQ(header[3], "arm/shoulder_pan_joint");
  std::size_t rows = 0;
  double previous = -1.0;
  while (std::getline(csv, line)) {
    const auto fields = split(line);
    ASSERT_EQ(fields.size(), columns) << "row " << rows;
    const double t = std::stod(fields[0]);
    EXPECT_GE(t, previous) << "row " << rows;
    EXPECT_EQ(fields[2], d.transitions[rows]) << "row " << rows;
    EXPECT_EQ(std::stod(fields[3]), d.configurations[rows][0]) << "row " << rows;
    previous = t;
    ++rows;
  }
  EXPECT_EQ(rows, d.size());

  std::stringstream events;
  writeGripperEventsCsv(events, d);
  ASSERT_TRUE(std::getline(events, line));
  EXPECT_EQ(line, "time,duration,kind,gripper,handle");
  std::size_t eventRows = 0;
  while (std::getline(events, line)) {
    EXPECT_EQ(split(line).size(), 5u) << line;
    ++eventRows;
  }
  EXPECT_EQ(eventRows, d.events.size());
}

TEST(TrajectoryExportErrors, ReadNamesTheField) {
  const auto message = [](const std::string& text) -> std::string {
    std::istringstream in(text);
    try {
      readTrajectoryJson(in, "run.json");
    } catch (const ImportError& e) {
      return e.what();
    }
    return "nothing thrown";
  };
  EXPECT_NE(message("{\"format\": \"other\"}").find("not an Afford trajectory"), std::string::npos);
  EXPECT_NE(message("[1,").find("run.json: malformed JSON"), std::string::npos);
  const std::string head =
      R"({"format": "afford-trajectory", "version": 1, "metadata": {"cell": "c", "planner": "p",
          "optimizer": "none", "seed": 1, "afford_version": "0"}, "coordinates": ["a", "b"],
          "duration": 1, )";
  EXPECT_NE(
      message(
          head +
          R"("samples": [{"time": 0, "segment": 0, "transition": "t", "q": [1]}], "events": []})")
          .find("samples[0].q: 1 values for 2 coordinates"),
      std::string::npos);
  EXPECT_NE(
      message(
          head +
          R"("samples": [], "events": [{"time": 0, "duration": 1, "kind": "squeeze", "gripper": "g", "handle": "h"}]})")
          .find("events[0].kind"),
      std::string::npos);
  EXPECT_NE(message(head + R"("samples": []})").find("missing field 'events'"), std::string::npos);

  TrajectoryExport bad;
  bad.coordinateNames = {"a"};
  bad.times = {0.0};
  bad.configurations = {{1.0, 2.0}};
  bad.segments = {0};
  bad.transitions = {""};
  std::ostringstream sink;
  EXPECT_THROW(writeTrajectoryJson(sink, bad), std::invalid_argument);
  EXPECT_THROW(writeTrajectoryCsv(sink, bad), std::invalid_argument);
}

// The arm's SRDF states its fingers (end_effector "hand", group_states "open" 0.04 and
// "closed" 0.025): planning keeps them open, the exported trajectory closes them during each
// grasp's dwell and opens them during each release's, on a monotone motion, and keeps them
// still otherwise.
TEST_F(TrajectoryExportTest, FingersAreOpenUntilAGraspClosedWhileHoldingAndMoveInTheDwells) {
  const Model& model = *problem_->model;
  ASSERT_EQ(model.grippers.size(), 1u);
  ASSERT_EQ(model.grippers[0].fingers,
            (std::vector<FingerJoint>{{"arm/left_finger_joint", 0.04, 0.025}}));
  const TrajectoryExport data = exported();
  const auto column =
      std::find(data.coordinateNames.begin(), data.coordinateNames.end(), "arm/left_finger_joint") -
      data.coordinateNames.begin();
  ASSERT_LT(column, static_cast<long>(data.coordinateNames.size()));
  ASSERT_GE(data.events.size(), 2u);
  ASSERT_EQ(data.events.front().kind, GripperEvent::Kind::Close);
  // The finger's value at every sample, and the value the events say it must have.
  double expected = 0.04;  // open: nothing is held at the start
  std::size_t e = 0, inside = 0;
  for (std::size_t k = 0; k < data.size(); ++k) {
    const double t = data.times[k], value = data.configurations[k][column];
    while (e < data.events.size() && t >= data.events[e].time + data.events[e].duration - 1e-9) {
      expected = data.events[e].kind == GripperEvent::Kind::Close ? 0.025 : 0.04;
      ++e;
    }
    const bool inDwell = e < data.events.size() && t > data.events[e].time + 1e-9;
    if (inDwell) {
      ++inside;
      const double from = data.events[e].kind == GripperEvent::Kind::Close ? 0.04 : 0.025;
      const double to = 0.065 - from;
      EXPECT_GE((value - from) * (to - from), -1e-12) << "sample " << k << " at " << t;
      EXPECT_LE(std::abs(value - from), std::abs(to - from) + 1e-12) << "sample " << k;
      EXPECT_GE((value - data.configurations[k - 1][column]) * (to - from), -1e-12)
          << "the finger turns back in the dwell at sample " << k;
    } else {
      EXPECT_NEAR(value, expected, 1e-12) << "sample " << k << " at t = " << t << " s";
    }
  }
  EXPECT_GE(inside, data.events.size() * 5) << "each dwell has samples of the finger's motion";
  // Only the finger moves inside a dwell: every other coordinate keeps its value.
  for (std::size_t k = 1; k < data.size(); ++k) {
    bool dwell = false;
    for (const TrajectoryEventExport& ev : data.events)
      dwell = dwell || (data.times[k - 1] >= ev.time - 1e-9 &&
                        data.times[k] <= ev.time + ev.duration + 1e-9);
    if (!dwell) continue;
    for (std::size_t c = 0; c < data.coordinateNames.size(); ++c)
      if (static_cast<long>(c) != column) {
        EXPECT_NEAR(data.configurations[k][c], data.configurations[k - 1][c], 1e-9)
            << data.coordinateNames[c] << " moves in a dwell at sample " << k;
      }
  }
  // The finger velocities respect the finger joint's limit (0.1 m/s in arm.urdf).
  const Joint& finger = model.joints[model.jointIndex("arm/left_finger_joint")];
  for (const Vector& v : trajectory_->velocities) EXPECT_LE(std::abs(v[finger.idxV]), 0.1 + 1e-9);
}

}  // namespace
}  // namespace afford

namespace afford {
namespace {

// The task's speed scaling on the solved pick-place (timeParametrizationOptions, as the solve
// pipeline times a problem built from the task): every sampled velocity within s times its
// limit, and the motion between the gripper dwells, timed with the acceleration scaled by s²,
// 1/s times as long as at full speed (the dwells keep their lengths).
TEST_F(TrajectoryExportTest, TheTasksSpeedScalingSlowsTheMotionWithinScaledLimits) {
  const Model& model = *problem_->model;
  const auto movingTime = [](const Trajectory& t) {
    double dwells = 0.0;
    for (const GripperEvent& e : t.events) dwells += e.duration;
    return t.duration - dwells;
  };
  const double s = 0.5;
  TaskModel task;
  task.velocityScaling = s;
  task.accelerationScaling = s * s;
  const Trajectory slow =
      timeParametrize(*path_, problem_->graph.get(), timeParametrizationOptions(task));
  ASSERT_EQ(slow.events.size(), trajectory_->events.size());
  for (std::size_t k = 0; k < slow.size(); ++k)
    for (int j = 0; j < model.nv; ++j)
      if (std::isfinite(model.velocityLimit[j]) && model.velocityLimit[j] > 0) {
        ASSERT_LE(std::abs(slow.velocities[k][j]), s * model.velocityLimit[j] * (1 + 1e-9))
            << "sample " << k << ", velocity coordinate " << j;
      }
  EXPECT_GT(slow.duration, trajectory_->duration);
  EXPECT_NEAR(movingTime(slow), movingTime(*trajectory_) / s, 0.02 * movingTime(*trajectory_) / s)
      << "full speed " << trajectory_->duration << " s, scaled " << slow.duration << " s";
}

}  // namespace
}  // namespace afford
