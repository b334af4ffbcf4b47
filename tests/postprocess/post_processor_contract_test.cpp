// The post-processor contract (DESIGN §8.6): every post-processor module in the build's plugin
// folder, and the guide's example plugin, must pass these tests on a synthetic trajectory with
// analytic joint motion, an own gripper event, a sync point and another robot's event. A new
// post-processor is covered by being built.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "afford/planning/plugin.hpp"
#include "afford/planning/program_steps.hpp"

namespace afford {
namespace {

PluginRegistry& registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry();  // lives as long as the process: objects outlive tests
    reg->loadModule(std::filesystem::path(AFFORD_EXAMPLE_PLUGIN_DIR) / "afford-example-csv.so");
    std::vector<std::string> errors;
    reg->loadFolders({AFFORD_BUILD_PLUGIN_DIR}, &errors);
    for (const auto& e : errors) ADD_FAILURE() << e;
    return reg;
  }();
  return *r;
}

std::vector<std::string> postProcessorNames() {
  std::vector<std::string> names;
  for (const auto& p : registry().postProcessors()) names.push_back(p.name);
  return names;
}

// q_j(s) = 0.5 sin(s + j) for motion time s; the trajectory holds still for 0.5 s dwells at
// motion times 1 (this robot closes), 2 (a sync point: another robot acts on what this one
// holds) and 3 (an unrelated robot's event). Velocities are the analytic derivatives.
RobotTrajectory makeTrajectory(std::size_t joints) {
  RobotTrajectory t;
  t.robot = "arm";
  t.header = {"cell.afford", "contract", 12, 7, "mrrt", "shortcut", AFFORD_VERSION_STRING};
  for (std::size_t j = 0; j < joints; ++j)
    t.joints.push_back(
        {"arm/joint_" + std::to_string(j + 1), JointType::Revolute, -3.0, 3.0, 2.0, 5.0});
  const double dwell = 0.5;
  double offset = 0.0;
  auto sample = [&](double s) {
    std::vector<double> q, v;
    for (std::size_t j = 0; j < joints; ++j) {
      q.push_back(0.5 * std::sin(s + double(j)));
      v.push_back(0.5 * std::cos(s + double(j)));
    }
    t.times.push_back(s + offset);
    t.positions.push_back(q);
    t.velocities.push_back(v);
    t.toolSpeeds.push_back(0.3);
  };
  const ProgramEvent::Role roles[] = {ProgramEvent::Role::Own, ProgramEvent::Role::Passive,
                                      ProgramEvent::Role::Other};
  for (int k = 0; k <= 200; ++k) {
    const double s = 0.02 * k;
    sample(s);
    if (k == 50 || k == 100 || k == 150) {
      const int which = k / 50 - 1;
      ProgramEvent e;
      e.time = t.times.back();
      e.duration = dwell;
      e.kind = which == 0 ? GripperEvent::Kind::Close : GripperEvent::Kind::Open;
      e.gripper = which == 0 ? "arm/gripper" : "other/gripper";
      e.handle = "box/top";
      e.role = roles[which];
      e.sync = which == 1 ? 0 : -1;
      e.startSample = t.size() - 1;
      offset += dwell;
      sample(s);
      // The dwell's end repeats the configuration with zero velocity, as the parametrization.
      std::fill(t.velocities.back().begin(), t.velocities.back().end(), 0.0);
      e.endSample = t.size() - 1;
      t.events.push_back(e);
    }
  }
  t.syncNames = {"sync1"};
  return t;
}

class PostProcessorContract : public ::testing::TestWithParam<std::string> {
 protected:
  std::shared_ptr<PostProcessor> make() { return registry().createPostProcessor(GetParam()); }
  std::size_t jointCount() {
    // The post-processor must outlive the reference to its specs (ASan: heap-use-after-free
    // when the temporary from make() held them).
    const auto p = make();
    const auto& s = p->specs();
    return std::clamp<std::size_t>(6, s.minJoints, s.maxJoints);
  }
};

TEST_P(PostProcessorContract, SpecsAndDeclaredParametersAreConsistent) {
  const auto p = make();
  EXPECT_EQ(p->specs().name, GetParam());
  EXPECT_FALSE(p->specs().controller.empty());
  EXPECT_LE(p->specs().minJoints, p->specs().maxJoints);
  EXPECT_TRUE(p->parameters().has("program_name"));
  EXPECT_TRUE(p->parameters().has("sync_names"));
  for (const ParameterSpec& s : p->parameters().specs()) {
    EXPECT_FALSE(s.help.empty()) << s.name;
    // The default, written as the CLI writes it, reads back.
    EXPECT_NO_THROW(p->editParameters().setFromString(s.name, formatParameterValue(s.defaultValue)))
        << s.name;
    if ((s.type == ParameterType::Double || s.type == ParameterType::Int) &&
        std::isfinite(s.maximum)) {
      EXPECT_THROW(p->editParameters().setFromString(s.name, formatParameterValue(s.maximum + 1)),
                   std::invalid_argument)
          << s.name;
    }
  }
}

TEST_P(PostProcessorContract, WritesTheSameFilesForTheSameInputWithAHeader) {
  const auto p = make();
  const RobotTrajectory t = makeTrajectory(jointCount());
  const auto first = p->write(t), second = p->write(t);
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].name, second[k].name);
    EXPECT_EQ(first[k].content, second[k].content) << first[k].name;
  }
  const std::string& main = first.front().content;
  for (const char* piece : {"cell.afford", "run 12", "seed 7", "cell contract", "robot 'arm'"})
    EXPECT_NE(main.find(piece), std::string::npos) << piece << " missing from\n"
                                                   << main.substr(0, 400);
  // Every file is named after the program.
  for (const ProgramFile& f : first) EXPECT_EQ(f.name.rfind("arm", 0), 0u) << f.name;
}

TEST_P(PostProcessorContract, ProgramNameAndSyncNamesAreUsed) {
  const auto p = make();
  p->editParameters().set("program_name", std::string("cell7"));
  p->editParameters().set("sync_names", std::string("handshake"));
  const auto files = p->write(makeTrajectory(jointCount()));
  EXPECT_EQ(files.front().name.rfind("cell7", 0), 0u) << files.front().name;
  std::string all;
  for (const ProgramFile& f : files) all += f.content;
  EXPECT_NE(all.find("handshake"), std::string::npos);
}

TEST_P(PostProcessorContract, RefusesAPositionOutsideTheLimitsNamingTheSample) {
  const auto p = make();
  RobotTrajectory t = makeTrajectory(jointCount());
  t.positions[37][1] = 3.2;
  try {
    p->write(t);
    FAIL() << "accepted a joint outside its limits";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 37"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("arm/joint_2"), std::string::npos) << e.what();
  }
}

TEST_P(PostProcessorContract, RefusesAVelocityAboveTheLimitNamingTheSample) {
  const auto p = make();
  RobotTrajectory t = makeTrajectory(jointCount());
  t.velocities[80][0] = -2.1;
  try {
    p->write(t);
    FAIL() << "accepted a velocity above its limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 80"), std::string::npos) << e.what();
  }
}

TEST_P(PostProcessorContract, RefusesAJointCountTheControllerCannotTake) {
  const auto p = make();
  const PostProcessorSpecs& s = p->specs();
  if (s.maxJoints < 64) {
    try {
      p->write(makeTrajectory(s.maxJoints + 1));
      FAIL() << "accepted " << s.maxJoints + 1 << " joints";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::to_string(s.maxJoints)), std::string::npos)
          << e.what();
    }
  }
  if (s.minJoints > 1) {
    EXPECT_THROW(p->write(makeTrajectory(s.minJoints - 1)), std::invalid_argument);
  }
}

TEST_P(PostProcessorContract, RefusesBadNamesAndBrokenInvariants) {
  const auto p = make();
  const RobotTrajectory good = makeTrajectory(jointCount());
  p->editParameters().set("sync_names", std::string("a,b"));
  EXPECT_THROW(p->write(good), std::invalid_argument);  // one sync point only
  p->editParameters().set("sync_names", std::string("1st"));
  EXPECT_THROW(p->write(good), std::invalid_argument);
  p->editParameters().set("sync_names", std::string());
  p->editParameters().set("program_name", std::string("my program"));
  EXPECT_THROW(p->write(good), std::invalid_argument);
  p->editParameters().set("program_name", std::string());
  RobotTrajectory broken = good;
  broken.times[10] = broken.times[9] - 0.1;
  EXPECT_THROW(p->write(broken), std::invalid_argument);
  broken = good;
  broken.positions[3].pop_back();
  EXPECT_THROW(p->write(broken), std::invalid_argument);
  broken = good;
  broken.events[1].endSample = broken.size();
  EXPECT_THROW(p->write(broken), std::invalid_argument);
}

TEST_P(PostProcessorContract, WritesARobotAloneWithoutEvents) {
  const auto p = make();
  RobotTrajectory t = makeTrajectory(jointCount());
  t.events.clear();
  t.syncNames.clear();
  EXPECT_NO_THROW(p->write(t));
}

INSTANTIATE_TEST_SUITE_P(EveryPostProcessor, PostProcessorContract,
                         ::testing::ValuesIn(postProcessorNames()), [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(PostProcessorRegistry, FindsTheBuiltInPostProcessors) {
  const auto names = postProcessorNames();
  for (const char* n : {"joint-trajectory", "urscript", "rapid", "krl", "example-csv"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_THROW(registry().createPostProcessor("fanuc"), std::invalid_argument);
}

}  // namespace
}  // namespace afford
