// The built-in example cells: every one builds, is listed, starts and ends with its objects
// resting on supports (or, where its task's goal holds them, held in the air) and no other
// contact, and the grasps its task needs are reachable by a collision-free arm configuration.
#include <gtest/gtest.h>
#include "afford/model/contact_polygons.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "afford/cell/examples.hpp"
#include "afford/collision/collision.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "grasp_ik.hpp"

namespace afford {
namespace {

constexpr double kRestingDepth = 1e-6;  // penetration of an object touching its support
constexpr double kPlaneTolerance = 1e-9;

// ---------------------------------------------------------------------------------------------
// Contact polygons in the world

using WorldPolygon = WorldContactPolygon;

/// Requires forwardKinematics(model, data, q).
std::vector<WorldPolygon> worldPolygons(const Model& model, const Data& data) {
  return worldContactPolygons(model, data);
}

// Whether `object`'s centroid lies in `support`'s plane and inside it, normals opposed.
bool restsOn(const WorldPolygon& object, const WorldPolygon& support) {
  if (object.normal.dot(support.normal) > -1.0 + 1e-9) return false;
  if (std::abs(support.normal.dot(object.centroid - support.vertices[0])) > kPlaneTolerance)
    return false;
  const std::size_t n = support.vertices.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vector3 edge = support.vertices[(k + 1) % n] - support.vertices[k];
    if (edge.cross(object.centroid - support.vertices[k]).dot(support.normal) < -kPlaneTolerance)
      return false;
  }
  return true;
}

bool isFreeObject(const Part& p) {
  return p.kind == PartKind::Object && p.rootJoint == JointType::Floating;
}

using Supports = std::map<int, std::set<FrameIndex>>;  // object part -> bodies it rests on

// For every free-flying object part: the bodies it rests on (empty when it rests on nothing).
Supports supports(const Model& model, const Vector& q) {
  Data data(model);
  forwardKinematics(model, data, q);
  const std::vector<WorldPolygon> polygons = worldPolygons(model, data);
  Supports out;
  for (int part = 0; part < static_cast<int>(model.parts.size()); ++part) {
    if (!isFreeObject(model.parts[part])) continue;
    out[part];
    for (const WorldPolygon& o : polygons) {
      if (o.part != part) continue;
      for (const WorldPolygon& s : polygons)
        if (s.part != part && restsOn(o, s)) out[part].insert(s.body);
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Collision with the allowed exceptions

// The colliding pairs at q, as "body1 / body2 (depth)", but for resting contacts: an object
// and a body it rests on, penetration depth <= kRestingDepth.
std::vector<std::string> unexpectedCollisions(const CollisionModel& cmodel, const Vector& q,
                                              const Supports& resting) {
  const Model& model = cmodel.model();
  CollisionData cdata(cmodel);
  Data data(model);
  CollisionRequest request;
  request.stopAtFirstCollision = false;
  request.enableContact = true;
  CollisionResult result;
  checkCollision(cmodel, cdata, model, data, q, request, result);
  std::vector<std::string> out;
  for (const CollisionContact& c : result.contacts) {
    bool isResting = false;
    if (!c.withinMarginOnly && c.penetrationDepth <= kRestingDepth) {
      for (const auto& [a, b] : {std::pair(c.body1, c.body2), std::pair(c.body2, c.body1)}) {
        const auto it = resting.find(model.frames[a].part);
        if (it != resting.end() && it->second.count(b)) isResting = true;
      }
    }
    if (!isResting)
      out.push_back(c.bodyName1 + " / " + c.bodyName2 + " (depth " +
                    std::to_string(c.penetrationDepth) + ")");
  }
  return out;
}

std::set<std::pair<FrameIndex, FrameIndex>> collidingBodies(const CollisionModel& cmodel,
                                                            const Vector& q) {
  CollisionData cdata(cmodel);
  Data data(cmodel.model());
  CollisionRequest request;
  request.stopAtFirstCollision = false;
  CollisionResult result;
  checkCollision(cmodel, cdata, cmodel.model(), data, q, request, result);
  std::set<std::pair<FrameIndex, FrameIndex>> out;
  for (const CollisionContact& c : result.contacts) out.insert({c.body1, c.body2});
  return out;
}

// ---------------------------------------------------------------------------------------------
// The examples, their expected contents and the grasps their tasks need

struct Expected {
  const char* name;
  std::size_t parts;
  int nq, nv;
  std::size_t grippers, handles, contacts;
};

const Expected kExpected[] = {
    {"pick-place", 3, 14, 13, 1, 6, 2},   {"hold-above", 3, 14, 13, 1, 6, 2},
    {"swap", 4, 21, 19, 1, 12, 5},        {"flip", 3, 14, 13, 1, 2, 5},
    {"flip-crossed", 3, 14, 13, 1, 2, 5}, {"drawer", 2, 8, 8, 1, 1, 2},
    {"handover", 4, 21, 20, 2, 2, 3},     {"stack", 6, 35, 31, 1, 8, 9},
};

void PrintTo(const Expected& e, std::ostream* os) {
  *os << e.name;
}

struct Grasp {
  std::string gripper, handle;
};

// A configuration of the task (initial, goal, or an intermediate one: the initial with some
// joints set) and grasps to hold at the same time, solved one after the other.
struct GraspCheck {
  std::string configuration;  // "initial", "goal", or a label of the intermediate one
  std::map<std::string, std::vector<double>> joints;  // applied on the initial configuration
  std::vector<Grasp> grasps;
  bool objectsRest = true;  // every free object rests on a support (false: one is held)
};

std::vector<double> floating(const Vector3& t, const Quaternion& r) {
  return {t.x(), t.y(), t.z(), r.x(), r.y(), r.z(), r.w()};
}

std::vector<GraspCheck> graspChecks(const std::string& example) {
  const auto single = [](const char* conf, const char* gripper, const char* handle) {
    return GraspCheck{conf, {}, {{gripper, handle}}};
  };
  std::vector<GraspCheck> out;
  if (example == "pick-place") {
    // The box stands on the left: the side handles facing the robot (x_minus) and the middle of
    // the table (y_minus) are approached pointing away from the base. The others would need the
    // hand to point back towards the base, past the wrist's 2.2 rad bend.
    for (const char* h : {"top", "top_crossed", "side_x_minus", "side_y_minus"})
      out.push_back(single("initial", "arm/gripper", (std::string("box/") + h).c_str()));
    for (const char* h : {"top", "top_crossed", "side_x_minus", "side_y_plus"})
      out.push_back(single("goal", "arm/gripper", (std::string("box/") + h).c_str()));
  } else if (example == "hold-above") {
    out.push_back(single("initial", "arm/gripper", "box/top"));
    // The goal: the box in the air, held by its top handle (goalGrasps).
    GraspCheck goal = single("goal", "arm/gripper", "box/top");
    goal.objectsRest = false;
    out.push_back(goal);
  } else if (example == "swap") {
    for (const char* conf : {"initial", "goal"})
      for (const char* box : {"box_a", "box_b"})
        out.push_back(single(conf, "arm/gripper", (std::string(box) + "/top").c_str()));
    // The buffer: box_a parked on pad C.
    out.push_back({"box_a on pad C",
                   {{"box_a/root_joint", {0.5, 0.22, 0.45, 0, 0, 0, 1}}},
                   {{"arm/gripper", "box_a/top"}}});
  } else if (example == "flip" || example == "flip-crossed") {
    out.push_back(single("initial", "arm/gripper", "block/top"));
    out.push_back(single("goal", "arm/gripper", "block/bottom"));
    // The regrasp: lying on its x_minus face (block x up), top face towards -y; put down
    // holding "top" (approach +y), picked again by "bottom" (approach -y).
    Matrix3 R;
    R.col(0) = Vector3::UnitZ();
    R.col(1) = -Vector3::UnitX();
    R.col(2) = -Vector3::UnitY();
    const std::vector<double> side = floating(Vector3(0.5, 0.0, 0.46), Quaternion(R));
    out.push_back(
        {"block on its end face", {{"block/root_joint", side}}, {{"arm/gripper", "block/top"}}});
    out.push_back(
        {"block on its end face", {{"block/root_joint", side}}, {{"arm/gripper", "block/bottom"}}});
  } else if (example == "drawer") {
    out.push_back(single("initial", "arm/gripper", "cabinet/front"));
    out.push_back(single("goal", "arm/gripper", "cabinet/front"));
  } else if (example == "handover") {
    for (const char* h : {"bar/end_a", "bar/end_b"}) {
      out.push_back(single("initial", "right_arm/gripper", h));
      out.push_back(single("goal", "left_arm/gripper", h));
    }
    // The exchange: the bar in the air over the middle of the table, held by both.
    const std::vector<double> air =
        floating(Vector3(0.0, 0.0, 0.5), Quaternion(Eigen::AngleAxisd(M_PI / 2, Vector3::UnitZ())));
    out.push_back({"bar held by both arms",
                   {{"bar/root_joint", air}},
                   {{"right_arm/gripper", "bar/end_a"}, {"left_arm/gripper", "bar/end_b"}},
                   false});
  } else if (example == "stack") {
    for (const char* cube : {"cube_a", "cube_b", "cube_c", "cube_d"})
      out.push_back(single("initial", "arm/gripper", (std::string(cube) + "/top").c_str()));
    // Building the tower: cube k is put on the tower of the k cubes below it (cubes k+1.. still
    // at their start), so it is held on top of the tower; the last one is the goal itself.
    const char* names[] = {"cube_a", "cube_b", "cube_c", "cube_d"};
    const CellDescription d = exampleCell("stack");
    for (int k = 0; k < 4; ++k) {
      GraspCheck check{"tower of " + std::to_string(k + 1),
                       {},
                       {{"arm/gripper", std::string(names[k]) + "/top"}}};
      for (int i = 0; i <= k; ++i) {
        const std::string joint = std::string(names[i]) + "/root_joint";
        check.joints[joint] = d.goalJointValues.at(joint);
      }
      out.push_back(check);
    }
    out.push_back(single("goal", "arm/gripper", "cube_d/top"));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

class ExampleTest : public ::testing::TestWithParam<Expected> {
 protected:
  void SetUp() override {
    description_ = exampleCell(GetParam().name);
    cell_ = buildCell(description_, ImportOptions());
    goal_ = cell_.initialConfiguration;
    for (const auto& [joint, values] : description_.goalJointValues)
      setJointConfiguration(*cell_.model, cell_.model->jointIndex(joint), values, goal_);
    cmodel_ = std::make_unique<CollisionModel>(cell_.model);
  }

  const Model& model() const { return *cell_.model; }

  Vector configuration(const GraspCheck& check) const {
    Vector q = check.configuration == "goal" ? goal_ : cell_.initialConfiguration;
    for (const auto& [joint, values] : check.joints)
      setJointConfiguration(model(), model().jointIndex(joint), values, q);
    return q;
  }

  template <typename T>
  static const T& named(const std::vector<T>& list, const std::string& name) {
    const auto it =
        std::find_if(list.begin(), list.end(), [&](const T& a) { return a.name == name; });
    if (it == list.end()) throw std::out_of_range("no annotation named " + name);
    return *it;
  }

  CellDescription description_;
  Cell cell_;
  Vector goal_;
  std::unique_ptr<CollisionModel> cmodel_;
};

TEST_P(ExampleTest, IsListedWithASummary) {
  const std::vector<ExampleInfo> list = listExamples();
  const auto it = std::find_if(list.begin(), list.end(),
                               [&](const ExampleInfo& e) { return e.name == GetParam().name; });
  ASSERT_NE(it, list.end());
  EXPECT_FALSE(it->summary.empty());
  EXPECT_EQ(it->summary.find('\n'), std::string::npos);
  EXPECT_EQ(description_.name, GetParam().name);
  EXPECT_FALSE(description_.goalJointValues.empty());
}

TEST_P(ExampleTest, HasTheExpectedPartsAndAnnotations) {
  const Expected& e = GetParam();
  EXPECT_EQ(model().parts.size(), e.parts);
  EXPECT_EQ(model().nq, e.nq);
  EXPECT_EQ(model().nv, e.nv);
  EXPECT_EQ(model().grippers.size(), e.grippers);
  EXPECT_EQ(model().handles.size(), e.handles);
  EXPECT_EQ(model().contacts.size(), e.contacts);
  EXPECT_TRUE(model().warnings.empty());
  for (const Part& p : model().parts)
    if (isFreeObject(p)) {
      const Joint& root = model().joints[p.joints.front()];
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(std::isfinite(model().lowerPositionLimit[root.idxQ + k])) << p.prefix;
        EXPECT_TRUE(std::isfinite(model().upperPositionLimit[root.idxQ + k])) << p.prefix;
      }
    }
}

TEST_P(ExampleTest, InitialAndGoalAreWithinBoundsAndNormalized) {
  for (const Vector* q : {&cell_.initialConfiguration, &goal_}) {
    EXPECT_NO_THROW(checkConfiguration(model(), *q));
    EXPECT_TRUE(withinBounds(model(), *q));
  }
}

TEST_P(ExampleTest, ObjectsRestOnSupportsAndTouchNothingElse) {
  for (const auto& [label, q] :
       {std::pair<std::string, Vector>("initial", cell_.initialConfiguration),
        std::pair<std::string, Vector>("goal", goal_)}) {
    SCOPED_TRACE(label);
    const auto resting = supports(model(), q);
    // An object the task holds at the goal (TaskModel::goalGrasps) rests on nothing there.
    std::set<int> held;
    if (label == "goal")
      for (const HeldHandle& g : description_.task.goalGrasps)
        held.insert(model().frames[model().frameIndex(named(model().handles, g.handle).link)].part);
    for (const auto& [part, bodies] : resting) {
      const std::string& prefix = model().parts[part].prefix;
      if (held.count(part))
        EXPECT_TRUE(bodies.empty()) << prefix << " is held at the goal but rests on a support";
      else
        EXPECT_FALSE(bodies.empty()) << prefix << " rests on no support";
    }
    const auto bad = unexpectedCollisions(*cmodel_, q, resting);
    EXPECT_TRUE(bad.empty()) << ::testing::PrintToString(bad);
  }
}

TEST_P(ExampleTest, TheTaskGraspsAreReachableWithoutCollision) {
  std::mt19937_64 rng(20240);
  for (const GraspCheck& check : graspChecks(GetParam().name)) {
    Vector q = configuration(check);
    const Supports resting = supports(model(), q);
    if (check.objectsRest) {
      for (const auto& [part, bodies] : resting) {
        EXPECT_FALSE(bodies.empty())
            << check.configuration << ": " << model().parts[part].prefix << " rests on no support";
      }
    }
    std::vector<std::string> lastRejected;
    for (const Grasp& g : check.grasps) {
      SCOPED_TRACE(check.configuration + ": " + g.gripper + " on " + g.handle);
      const GripperAnnotation& gripper = named(model().grippers, g.gripper);
      const HandleAnnotation& handle = named(model().handles, g.handle);
      // The fingers stay open (4 cm each side of the gripper frame), so the whole hand must
      // clear the held object: no pair is exempted.
      const FrameIndex object = model().frameIndex(handle.link);
      Data data(model());
      forwardKinematics(model(), data, q);
      const SE3 target = test::handlePlacement(model(), data, handle);
      const auto solution =
          test::solveGraspIk(model(), gripper, target, handle.mask, q, rng, [&](const Vector& x) {
            lastRejected = unexpectedCollisions(*cmodel_, x, resting);
            return lastRejected.empty();
          });
      ASSERT_TRUE(solution.has_value())
          << "no collision-free arm configuration found; the last one on the handle collided: "
          << ::testing::PrintToString(lastRejected);
      q = *solution;
      forwardKinematics(model(), data, q);
      const SE3 reached = test::gripperPlacement(model(), data, gripper);
      if (handle.mask == DofMask{true, true, true, true, true, true}) {
        EXPECT_TRUE(reached.isApprox(target, 1e-8));
      } else {
        // flip-crossed: the rotation about the handle's z-axis is free.
        ASSERT_EQ(handle.mask, (DofMask{true, true, true, true, true, false}));
        EXPECT_TRUE(reached.t.isApprox(target.t, 1e-8));
        EXPECT_TRUE(reached.R.col(2).isApprox(target.R.col(2), 1e-8));
      }
      // The object is between the fingers: closed, each finger cuts into it.
      Vector closed = q;
      for (const std::string& link : gripper.disabledCollisionLinks) {
        JointIndex j = model().frames[model().frameIndex(link)].parentJoint;
        if (model().joints[j].mimicMaster >= 0) j = model().joints[j].mimicMaster;
        closed[model().joints[j].idxQ] = model().lowerPositionLimit[model().joints[j].idxQ];
      }
      const std::set<std::pair<FrameIndex, FrameIndex>> touching =
          collidingBodies(*cmodel_, closed);
      for (const std::string& link : gripper.disabledCollisionLinks) {
        const FrameIndex finger = model().frameIndex(link);
        EXPECT_TRUE(touching.count({finger, object}) || touching.count({object, finger}))
            << link << " does not close on " << handle.link;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleTest, ::testing::ValuesIn(kExpected),
                         [](const ::testing::TestParamInfo<Expected>& info) {
                           std::string s = info.param.name;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

TEST(Examples, ListsEveryExampleOnce) {
  const std::vector<ExampleInfo> list = listExamples();
  ASSERT_EQ(list.size(), std::size(kExpected));
  for (std::size_t k = 0; k < list.size(); ++k) EXPECT_EQ(list[k].name, kExpected[k].name);
  EXPECT_THROW(exampleCell("no-such-example"), std::invalid_argument);
}

// The checks above notice an object a millimetre off its support, or sunk into it.
TEST(Examples, RestingCheckRejectsAFloatingOrSunkenObject) {
  const CellDescription d = exampleCell("pick-place");
  const Cell cell = buildCell(d, ImportOptions());
  const Model& model = *cell.model;
  const CollisionModel cmodel(cell.model);
  const int box = model.jointIndex("box/root_joint");
  const int zIndex = model.joints[box].idxQ + 2;
  const int part = model.joints[box].part;
  Vector q = cell.initialConfiguration;
  EXPECT_EQ(supports(model, q).at(part).size(), 1u);
  EXPECT_TRUE(unexpectedCollisions(cmodel, q, supports(model, q)).empty());
  q[zIndex] += 1e-3;
  EXPECT_TRUE(supports(model, q).at(part).empty());
  q[zIndex] -= 2e-3;
  EXPECT_TRUE(supports(model, q).at(part).empty());
  auto resting = supports(model, cell.initialConfiguration);
  EXPECT_FALSE(unexpectedCollisions(cmodel, q, resting).empty());
}

// Each arm of the hand-over reaches only its own end of the table: the other end's handles are
// farther from its shoulder than the arm is long (0.4 + 0.45 m to the wrist centre, which is
// 0.2 m behind the gripper frame along its approach axis).
TEST(Examples, HandoverArmsReachOnlyTheirOwnEnd) {
  const CellDescription d = exampleCell("handover");
  const Cell cell = buildCell(d, ImportOptions());
  const Model& model = *cell.model;
  Vector goal = cell.initialConfiguration;
  for (const auto& [joint, values] : d.goalJointValues)
    setJointConfiguration(model, model.jointIndex(joint), values, goal);
  Data data(model);
  const auto wristDistance = [&](const Vector& q, const std::string& arm,
                                 const HandleAnnotation& h) {
    forwardKinematics(model, data, q);
    const SE3 oMh = test::handlePlacement(model, data, h);
    const Vector3 wrist = oMh.act(Vector3(-0.2, 0.0, 0.0));
    const Vector3 shoulder = data.oMi[model.jointIndex(arm + "/shoulder_lift_joint")].t;
    return (wrist - shoulder).norm();
  };
  for (const HandleAnnotation& h : model.handles) {
    EXPECT_GT(wristDistance(cell.initialConfiguration, "left_arm", h), 0.85) << h.name;
    EXPECT_GT(wristDistance(goal, "right_arm", h), 0.85) << h.name;
    EXPECT_LT(wristDistance(cell.initialConfiguration, "right_arm", h), 0.85) << h.name;
    EXPECT_LT(wristDistance(goal, "left_arm", h), 0.85) << h.name;
  }
}

}  // namespace
}  // namespace afford

namespace afford {
namespace {

TEST(CellAnnotations, StoredAnnotationsReplaceThoseOfTheSrdf) {
  CellDescription cell = exampleCell("pick-place");
  const Cell original = buildCell(cell, ImportOptions());
  std::size_t handlesBefore = 0;
  CellPart* boxPart = nullptr;
  for (CellPart& part : cell.parts) {
    const PartAnnotations a = annotationsOf(part);
    handlesBefore += a.handles.size();
    if (!a.handles.empty() && part.kind == PartKind::Object) boxPart = &part;
  }
  ASSERT_NE(boxPart, nullptr);
  ASSERT_EQ(original.model->handles.size(), handlesBefore);

  // Same annotations as rows: the same model.
  PartAnnotations rows = annotationsOf(*boxPart);
  const std::size_t boxHandles = rows.handles.size();
  ASSERT_GE(boxHandles, 1u);
  boxPart->annotations = rows;
  EXPECT_EQ(buildCell(cell, ImportOptions()).model->handles.size(), handlesBefore);

  // One handle dropped and one renamed: the model follows the rows, not the SRDF text.
  rows.handles.pop_back();
  if (!rows.handles.empty()) rows.handles.front().name = "renamed_handle";
  boxPart->annotations = rows;
  const Cell edited = buildCell(cell, ImportOptions());
  EXPECT_EQ(edited.model->handles.size(), handlesBefore - 1);
  if (!rows.handles.empty()) {
    const bool found = std::any_of(edited.model->handles.begin(), edited.model->handles.end(),
                                   [](const HandleAnnotation& h) {
                                     return h.name.find("renamed_handle") != std::string::npos;
                                   });
    EXPECT_TRUE(found);
  }
  EXPECT_EQ(annotationsOf(*boxPart).handles.size(), boxHandles - 1);
}

}  // namespace
}  // namespace afford
