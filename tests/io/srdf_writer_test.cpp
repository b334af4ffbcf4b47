// The SRDF writer (afford/io/srdf_writer.hpp): parse → write → parse gives every field back,
// for the built-in examples' SRDF and every SRDF of ../shared/data; a part's edited
// annotations are written and read back (writePartSrdf, afford/cell/cell.hpp), and the rest of
// its file is kept.
#include "afford/io/srdf_writer.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "afford/cell/cell.hpp"
#include "afford/cell/examples.hpp"
#include "afford/io/srdf.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

void expectPoseNear(const SE3& a, const SE3& b, const std::string& what) {
  EXPECT_LE((a.R - b.R).cwiseAbs().maxCoeff(), 1e-12) << what << " rotation";
  EXPECT_LE((a.t - b.t).cwiseAbs().maxCoeff(), 1e-12) << what << " translation";
}

void expectVectorNear(const Vector3& a, const Vector3& b, const std::string& what) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-12) << what;
}

void expectSameGrippers(const std::vector<GripperAnnotation>& a,
                        const std::vector<GripperAnnotation>& b, const std::string& file) {
  ASSERT_EQ(a.size(), b.size()) << file;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string what = file + " gripper " + a[i].name;
    EXPECT_EQ(a[i].name, b[i].name) << what;
    EXPECT_EQ(a[i].link, b[i].link) << what;
    expectPoseNear(a[i].position, b[i].position, what);
    EXPECT_EQ(a[i].clearance, b[i].clearance) << what;
    EXPECT_EQ(a[i].disabledCollisionLinks, b[i].disabledCollisionLinks) << what;
  }
}

void expectSameHandles(const std::vector<HandleAnnotation>& a,
                       const std::vector<HandleAnnotation>& b, const std::string& file) {
  ASSERT_EQ(a.size(), b.size()) << file;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string what = file + " handle " + a[i].name;
    EXPECT_EQ(a[i].name, b[i].name) << what;
    EXPECT_EQ(a[i].link, b[i].link) << what;
    expectPoseNear(a[i].position, b[i].position, what);
    EXPECT_EQ(a[i].clearance, b[i].clearance) << what;
    EXPECT_EQ(a[i].mask, b[i].mask) << what;
    EXPECT_EQ(a[i].maskComplement, b[i].maskComplement) << what;
    expectVectorNear(a[i].approachingDirection, b[i].approachingDirection, what + " approach");
  }
}

void expectSameContacts(const std::vector<ContactAnnotation>& a,
                        const std::vector<ContactAnnotation>& b, const std::string& file) {
  ASSERT_EQ(a.size(), b.size()) << file;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string what = file + " contact " + a[i].name;
    EXPECT_EQ(a[i].name, b[i].name) << what;
    EXPECT_EQ(a[i].link, b[i].link) << what;
    ASSERT_EQ(a[i].points.size(), b[i].points.size()) << what;
    for (std::size_t k = 0; k < a[i].points.size(); ++k)
      expectVectorNear(a[i].points[k], b[i].points[k], what + " point " + std::to_string(k));
    EXPECT_EQ(a[i].polygons, b[i].polygons) << what;
  }
}

/// Field by field, warnings and sourcePath excepted.
void expectSameSemantics(const SemanticDescription& a, const SemanticDescription& b,
                         const std::string& file) {
  EXPECT_EQ(a.robotName, b.robotName) << file;
  ASSERT_EQ(a.groups.size(), b.groups.size()) << file;
  for (std::size_t i = 0; i < a.groups.size(); ++i) {
    EXPECT_EQ(a.groups[i].name, b.groups[i].name) << file;
    EXPECT_EQ(a.groups[i].links, b.groups[i].links) << file << " group " << a.groups[i].name;
    EXPECT_EQ(a.groups[i].joints, b.groups[i].joints) << file << " group " << a.groups[i].name;
    EXPECT_EQ(a.groups[i].chains, b.groups[i].chains) << file << " group " << a.groups[i].name;
    EXPECT_EQ(a.groups[i].subgroups, b.groups[i].subgroups) << file;
  }
  ASSERT_EQ(a.groupStates.size(), b.groupStates.size()) << file;
  for (std::size_t i = 0; i < a.groupStates.size(); ++i) {
    EXPECT_EQ(a.groupStates[i].name, b.groupStates[i].name) << file;
    EXPECT_EQ(a.groupStates[i].group, b.groupStates[i].group) << file;
    EXPECT_EQ(a.groupStates[i].jointValues, b.groupStates[i].jointValues)
        << file << " state " << a.groupStates[i].name;
  }
  ASSERT_EQ(a.disabledCollisions.size(), b.disabledCollisions.size()) << file;
  for (std::size_t i = 0; i < a.disabledCollisions.size(); ++i) {
    EXPECT_EQ(a.disabledCollisions[i].link1, b.disabledCollisions[i].link1) << file;
    EXPECT_EQ(a.disabledCollisions[i].link2, b.disabledCollisions[i].link2) << file;
    EXPECT_EQ(a.disabledCollisions[i].reason, b.disabledCollisions[i].reason) << file;
  }
  expectSameGrippers(a.grippers, b.grippers, file);
  expectSameHandles(a.handles, b.handles, file);
  expectSameContacts(a.contacts, b.contacts, file);
}

void expectRoundTrip(const SemanticDescription& original, const std::string& file) {
  const std::string written = writeSrdf(original);
  SemanticDescription again;
  ASSERT_NO_THROW(again = parseSrdfString(written, file + " (written)")) << written;
  EXPECT_TRUE(again.warnings.empty()) << file << ": " << again.warnings.front();
  expectSameSemantics(original, again, file);
}

TEST(SrdfWriter, RoundTripOfEveryBuiltInExampleSrdf) {
  std::set<std::string> seen;
  for (const ExampleInfo& info : listExamples())
    for (const CellPart& part : exampleCell(info.name).parts) {
      if (part.source.srdf.empty() || !seen.insert(part.source.srdfName).second) continue;
      SCOPED_TRACE(part.source.srdfName);
      expectRoundTrip(parseSrdfString(part.source.srdf, part.source.srdfName),
                      part.source.srdfName);
    }
  EXPECT_GE(seen.size(), 8u);
}

TEST(SrdfWriter, RoundTripOfEveryFieldKind) {
  SemanticDescription s;
  s.robotName = "r&d <robot>";  // escaped
  s.groups.push_back({"arm", {"l1", "l2"}, {"j1"}, {{"base", "tip"}}, {"hand"}});
  s.groupStates.push_back({"home", "arm", {{"j1", {0.1}}, {"root", {1, 2, 3, 0, 0, 0, 1}}}});
  s.disabledCollisions.push_back({"l1", "l2", "Adjacent"});
  s.disabledCollisions.push_back({"l1", "l3", ""});
  GripperAnnotation g;
  g.name = "g";
  g.link = "l2";
  g.position = SE3::fromRpy(Vector3(0.1, -0.2, 1.0 / 3.0), Vector3(0.3, -1.2, 2.9));
  g.clearance = 0.015;
  g.disabledCollisionLinks = {"l1", "l2"};
  s.grippers.push_back(g);
  HandleAnnotation h;
  h.name = "h";
  h.link = "l1";
  h.position = SE3(Quaternion(0.5, -0.5, -0.5, -0.5), Vector3(0, 0, 0.055));
  h.mask = {true, true, true, false, false, false};
  h.maskComplement = DofMask{false, false, false, true, true, false};
  h.approachingDirection = Vector3(1, 2, 3).normalized();
  s.handles.push_back(h);
  s.handles.push_back(
      HandleAnnotation{"plain", "l1", SE3(), 0.0, {}, std::nullopt, Vector3::UnitX()});
  s.handles.back().mask = {true, true, true, true, true, true};
  ContactAnnotation c;
  c.name = "c";
  c.link = "l1";
  c.points = {Vector3(0, 0, 0), Vector3(0.1, 0, 0), Vector3(0.1, 0.1, 0), Vector3(0, 0.1, 1e-17)};
  c.polygons = {{0, 1, 2, 3}, {0, 2, 3}};
  s.contacts.push_back(c);
  expectRoundTrip(s, "constructed");
}

TEST(SrdfWriterConformance, RoundTripOfEverySharedDataSrdf) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(data)) {
    if (entry.path().extension() != ".srdf") continue;
    ++files;
    SCOPED_TRACE(entry.path().string());
    expectRoundTrip(loadSrdfFile(entry.path()), entry.path().string());
  }
  EXPECT_GE(files, 20);
}

TEST(SrdfWriter, PartWithEditedAnnotationsReadsBackTheEdits) {
  CellDescription cell = exampleCell("pick-place");
  CellPart& box = cell.parts.at(2);
  PartAnnotations edited = annotationsOf(box);
  ASSERT_FALSE(edited.handles.empty());
  edited.handles[0].clearance = 0.123;
  edited.handles[0].mask = {true, true, true, true, true, false};
  edited.handles[0].position = SE3::fromRpy(Vector3(0.01, 0.02, 0.03), Vector3(0.4, 0.5, 0.6));
  edited.handles.pop_back();
  GripperAnnotation suction;
  suction.name = "suction";
  suction.link = "base_link";
  edited.grippers.push_back(suction);
  box.annotations = edited;

  const SemanticDescription original = parseSrdfString(box.source.srdf, "box.srdf");
  const SemanticDescription written = parseSrdfString(writePartSrdf(box), "written");
  expectSameGrippers(written.grippers, edited.grippers, "box");
  expectSameHandles(written.handles, edited.handles, "box");
  expectSameContacts(written.contacts, edited.contacts, "box");
  EXPECT_EQ(written.robotName, original.robotName);

  // Without edits the part writes back its own annotations; the arm keeps its disabled pairs.
  const CellPart& arm = cell.parts.at(0);
  const SemanticDescription armBack = parseSrdfString(writePartSrdf(arm), "arm");
  expectSameSemantics(parseSrdfString(arm.source.srdf, "arm"), armBack, "arm");
}

TEST(SrdfWriter, PartKeepsTheRestOfItsFile) {
  CellPart part;
  part.source.urdf = R"(<robot name="thing"><link name="base"/></robot>)";
  part.source.srdfName = "thing.srdf";
  part.source.srdf = R"(<?xml version="1.0"?>
<robot name="thing">
  <!-- written by the integrator -->
  <virtual_joint name="world_joint" type="fixed" parent_frame="world" child_link="base"/>
  <handle name="old" clearance="0.01"><position xyz="0 0 0"/><link name="base"/></handle>
  <end_effector name="tool" parent_link="base" group="g"/>
</robot>)";
  PartAnnotations a;
  a.handles.push_back(
      {"new", "base", SE3::translation(Vector3(0, 0, 0.1)), 0.02, {}, {}, Vector3::UnitX()});
  a.handles.back().mask = {true, true, true, true, true, true};
  part.annotations = a;
  const std::string out = writePartSrdf(part);
  EXPECT_NE(out.find("written by the integrator"), std::string::npos) << out;
  EXPECT_NE(out.find("<virtual_joint"), std::string::npos) << out;
  EXPECT_NE(out.find("<end_effector"), std::string::npos) << out;
  EXPECT_EQ(out.find("\"old\""), std::string::npos) << out;
  const SemanticDescription back = parseSrdfString(out, "out");
  expectSameHandles(back.handles, a.handles, "thing");

  // No SRDF: the annotations alone, under the URDF's robot name.
  part.source.srdf.clear();
  const SemanticDescription bare = parseSrdfString(writePartSrdf(part), "bare");
  EXPECT_EQ(bare.robotName, "thing");
  expectSameHandles(bare.handles, a.handles, "bare");
}

}  // namespace
}  // namespace afford
