// Security margins per part, link and pair of them (CollisionOptions::marginOverrides) and
// collision pairs the task disables (CollisionOptions::disabledPairs), on a model built in code
// whose distances are known: a 10 cm box (with a 2 cm knob on a fixed joint) floating above a
// table whose top is at z = 0.5, beside a 2-link arm.
#include <gtest/gtest.h>

#include <cmath>

#include "afford/collision/collision.hpp"
#include "afford/model/builder.hpp"
#include "afford/model/configuration.hpp"
#include "collision_cells.hpp"
#include "test_support.hpp"

namespace afford::test {
namespace {

std::shared_ptr<const Model> boxOverTable() {
  RobotDescription arm;
  arm.name = "arm";
  arm.links.push_back(boxLink("link0", Vector3(0.2, 0.2, 0.2)));
  arm.links.push_back(boxLink("link1", Vector3(0.5, 0.05, 0.05), SE3::translation({0.25, 0, 0})));
  arm.joints.push_back(revolute("joint1", "link0", "link1", SE3(), Vector3::UnitY()));
  RobotDescription box;
  box.name = "box";
  box.links.push_back(boxLink("body", Vector3(0.1, 0.1, 0.1)));
  // The knob sits on the box's +x face, 5 cm above the box's bottom: as high as the centre.
  box.links.push_back(boxLink("knob", Vector3(0.02, 0.02, 0.02)));
  box.joints.push_back(fixedJoint("knob_mount", "body", "knob", SE3::translation({0.06, 0, 0})));
  ModelBuilder b;
  PartOptions robot;
  robot.basePose = SE3::translation({-1, 0, 1.5});
  b.add("arm", arm, nullptr, robot);
  PartOptions object;
  object.kind = PartKind::Object;
  object.rootJoint = JointType::Floating;
  object.rootLower = Vector3(-2, -2, -2);
  object.rootUpper = Vector3(2, 2, 2);
  b.add("box", box, nullptr, object);
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("cell",
        environment("cell",
                    {geometry("table", Box{Vector3(2, 2, 0.1)}, SE3::translation({0, 0, 0.45}))}),
        nullptr, env);
  return b.build();
}

/// The arm horizontal (far from everything) and the box's bottom `gap` above the table top.
Vector boxAt(const Model& model, double gap) {
  Vector q = model.neutralConfiguration();
  setJointConfiguration(model, model.jointIndex("box/root_joint"),
                        {0.0, 0.0, 0.5 + gap + 0.05, 0, 0, 0, 1}, q);
  return q;
}

int geometryOf(const Model& model, const std::string& link) {
  for (int i = 0; i < static_cast<int>(model.collisionGeometries.size()); ++i)
    if (model.collisionGeometries[i].name.rfind(link + "/", 0) == 0) return i;
  ADD_FAILURE() << "no geometry on " << link;
  return -1;
}

std::string messageOf(const std::shared_ptr<const Model>& model, const CollisionOptions& o) {
  try {
    CollisionModel cm(model, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MarginOverrides, ThePairTakesTheMostSpecificStatement) {
  const auto model = boxOverTable();
  const int body = geometryOf(*model, "box/body"), knob = geometryOf(*model, "box/knob"),
            table = geometryOf(*model, "cell/base"), link1 = geometryOf(*model, "arm/link1");
  CollisionOptions o;
  o.margins.objectEnvironment = 0.001;
  o.margins.robotObject = 0.002;
  // Each row adds a more specific statement for (box/body, cell/base) than the rows before.
  const std::vector<std::pair<MarginOverride, double>> steps = {
      {{"box", "", 0.010}, 0.010},                 // a part
      {{"box/body", "", 0.020}, 0.020},            // a link
      {{"cell", "box", 0.030}, 0.030},             // two parts (either order)
      {{"box/body", "cell", 0.040}, 0.040},        // a link and a part
      {{"cell/base", "box/body", 0.005}, 0.005}};  // two links: wins even when smaller
  EXPECT_DOUBLE_EQ(CollisionModel(model, o).pairMargin(body, table), 0.001);
  for (const auto& [statement, expected] : steps) {
    o.marginOverrides.push_back(statement);
    const CollisionModel cm(model, o);
    SCOPED_TRACE(statement.first + " / " + statement.second);
    EXPECT_DOUBLE_EQ(cm.pairMargin(body, table), expected);
    EXPECT_DOUBLE_EQ(cm.pairMargin(table, body), expected);  // symmetric
  }
  const CollisionModel all(model, o);
  // The knob is not box/body: its most specific statement is the part pair.
  EXPECT_DOUBLE_EQ(all.pairMargin(knob, table), 0.030);
  // The arm against the box: only the part statement "box" names it.
  EXPECT_DOUBLE_EQ(all.pairMargin(link1, knob), 0.010);
  // ... and against the body, the link statement.
  EXPECT_DOUBLE_EQ(all.pairMargin(link1, body), 0.020);
  // Active pairs carry the resolved margin.
  for (const CollisionPair& p : all.activePairs())
    EXPECT_DOUBLE_EQ(p.margin, all.pairMargin(p.geometry1, p.geometry2));
  // Equally specific statements: the largest margin.
  CollisionOptions tie;
  tie.marginOverrides = {{"box/body", "cell", 0.01}, {"cell/base", "box", 0.03}};
  EXPECT_DOUBLE_EQ(CollisionModel(model, tie).pairMargin(body, table), 0.03);
  EXPECT_EQ(
      marginSpecificity(*model, {"box/body", "cell/base", 0}, model->collisionGeometries[body].body,
                        model->collisionGeometries[table].body),
      4);
  EXPECT_EQ(marginSpecificity(*model, {"arm", "", 0}, model->collisionGeometries[body].body,
                              model->collisionGeometries[table].body),
            -1);
}

TEST(MarginOverrides, TheBoxCollidesExactlyWhenCloserThanItsPairMargin) {
  const auto model = boxOverTable();
  CollisionOptions o;
  o.margins.objectEnvironment = 0.05;  // overridden below for the box against the cell
  o.marginOverrides = {{"box", "cell", 0.03}};
  const CollisionModel cm(model, o);
  CollisionData cdata(cm);
  Data data(*model);
  for (const double gap : {0.001, 0.02, 0.0299, 0.0301, 0.04, 0.2}) {
    SCOPED_TRACE(gap);
    CollisionRequest request;
    request.stopAtFirstCollision = false;
    CollisionResult result;
    const bool collides =
        checkCollision(cm, cdata, *model, data, boxAt(*model, gap), request, result);
    EXPECT_EQ(collides, gap < 0.03);
    if (!collides) continue;
    ASSERT_FALSE(result.contacts.empty());
    const CollisionContact& c = result.contacts.front();
    EXPECT_TRUE(c.withinMarginOnly);
    EXPECT_DOUBLE_EQ(c.margin, 0.03);
    EXPECT_NEAR(c.distance, gap, 1e-6);
    // Distances report the clearance against the same margin.
    DistanceRequest dr;
    DistanceResult d;
    computeDistance(cm, cdata, *model, data, boxAt(*model, gap), dr, d);
    ASSERT_GE(d.closest, 0);
    EXPECT_NEAR(d.minClearance, gap - 0.03, 1e-6);
  }
}

TEST(MarginOverrides, BadStatementsAreRefusedWithTheClosestName) {
  const auto model = boxOverTable();
  CollisionOptions o;
  o.marginOverrides = {{"bx", "", 0.01}};
  EXPECT_NE(messageOf(model, o).find("'bx' is not a part or a link of the cell (did you mean "
                                     "'box'?)"),
            std::string::npos)
      << messageOf(model, o);
  o.marginOverrides = {{"box/bod", "cell", 0.01}};
  EXPECT_NE(messageOf(model, o).find("did you mean 'box/body'?"), std::string::npos);
  o.marginOverrides = {{"box", "", -0.01}};
  EXPECT_NE(messageOf(model, o).find("margin -0.01 (must be finite and >= 0"), std::string::npos);
  o.marginOverrides = {{"box", "", std::nan("")}};
  EXPECT_NE(messageOf(model, o).find("must be finite"), std::string::npos);
  o.marginOverrides = {{"box", "cell", 0.01}, {"cell", "box", 0.02}};
  EXPECT_NE(messageOf(model, o).find("already have a margin statement"), std::string::npos);
  o.marginOverrides.clear();
  o.margins.robotObject = -1;
  EXPECT_NE(messageOf(model, o).find("robot-object security margin -1"), std::string::npos);
}

TEST(DisabledPairs, ACrossPartPairIsNotCheckedAndTheFilterSaysWhy) {
  const auto model = boxOverTable();
  const int body = geometryOf(*model, "box/body"), table = geometryOf(*model, "cell/base"),
            knob = geometryOf(*model, "box/knob");
  const Vector resting = boxAt(*model, -0.01);  // 1 cm into the table
  CollisionOptions o;
  o.disabledPairs = {{"cell/base", "box/body"}};
  const CollisionModel cm(model, o);
  EXPECT_EQ(cm.filter(body, table), PairFilter::Task);
  EXPECT_EQ(cm.filter(table, body), PairFilter::Task);
  EXPECT_STREQ(toString(cm.filter(body, table)), "disabled by the task");
  EXPECT_EQ(cm.filter(knob, table), PairFilter::None);  // another link of the box
  for (const CollisionPair& p : cm.activePairs())
    EXPECT_FALSE(p.geometry1 == std::min(body, table) && p.geometry2 == std::max(body, table));
  CollisionData cdata(cm);
  Data data(*model);
  CollisionRequest request;
  CollisionResult result;
  EXPECT_FALSE(checkCollision(cm, cdata, *model, data, resting, request, result));
  // Without the statement the same configuration collides.
  const CollisionModel plain(model);
  CollisionData plainData(plain);
  EXPECT_TRUE(checkCollision(plain, plainData, *model, data, resting, request, result));
  EXPECT_EQ(plain.activePairs().size(), cm.activePairs().size() + 1);
  // Unknown links name the closest one; parts are not links here.
  CollisionOptions bad;
  bad.disabledPairs = {{"box/bdy", "cell/base"}};
  EXPECT_NE(messageOf(model, bad)
                .find("'box/bdy' is not a link of the cell (did you mean "
                      "'box/body'?)"),
            std::string::npos)
      << messageOf(model, bad);
  bad.disabledPairs = {{"box", "cell/base"}};
  EXPECT_NE(messageOf(model, bad).find("'box' is not a link"), std::string::npos);
  bad.disabledPairs = {{"box/body", "box/body"}};
  EXPECT_NE(messageOf(model, bad).find("the same link twice"), std::string::npos);
  bad.disabledPairs = {{"box/body", "cell/base"}, {"cell/base", "box/body"}};
  EXPECT_NE(messageOf(model, bad).find("given twice"), std::string::npos);
}

TEST(PairTypes, NamesRoundTripAndTyposAreCorrected) {
  for (PairType t : kPairTypes) EXPECT_EQ(pairTypeFromString(toString(t)), t);
  try {
    pairTypeFromString("robot-enviroment");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'robot-environment'?"), std::string::npos);
  }
  SecurityMargins m;
  m.of(PairType::ObjectObject) = 0.25;
  EXPECT_DOUBLE_EQ(m.objectObject, 0.25);
}

}  // namespace
}  // namespace afford::test
