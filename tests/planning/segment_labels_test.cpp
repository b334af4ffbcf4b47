// Plain-word segment labels over the real graphs of the built-in cells: a whole pick and place
// walked through the graph's own chains, the support named from the end configuration (the
// swap cell's three pads), and the errors for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "afford/cell/examples.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/segment_labels.hpp"

namespace afford {
namespace {

std::shared_ptr<const Problem> problemOf(const CellDescription& cell) {
  ProblemOptions o;
  o.acm.samples = 50;
  return buildProblem(cell, ImportOptions(), o);
}

// The chain of `kind` that makes or undoes the grasp of `handle` by the first gripper from
// the state named `from`.
const WaypointChain& chainFor(const Graph& g, TransitionKind kind, const std::string& handle,
                              const std::string& from) {
  for (const WaypointChain& c : g.chains())
    if (c.kind == kind && g.model().handles.at(std::size_t(c.grasp.handle)).name == handle &&
        g.state(c.from).name == from)
      return c;
  throw std::runtime_error("no chain for " + handle + " from " + from);
}

TransitionIndex loopOf(const Graph& g, const std::string& state) {
  const auto t = g.findTransition("loop | " + state);
  if (!t) throw std::runtime_error("no loop for " + state);
  return *t;
}

TEST(SegmentLabels, APickAndPlaceReadsAsApproachGraspLiftCarryPlaceReleaseRetreat) {
  const auto problem = problemOf(exampleCell("pick-place"));
  const Graph& g = *problem->graph;
  const std::string holding = "arm/gripper grasps box/top";
  const WaypointChain& grasp = chainFor(g, TransitionKind::Grasp, "box/top", "free");
  const WaypointChain& release = chainFor(g, TransitionKind::Release, "box/top", holding);
  ASSERT_EQ(grasp.edges.size(), 4u);
  ASSERT_EQ(release.edges.size(), 4u);

  std::vector<TransitionIndex> path{loopOf(g, "f")};
  path.insert(path.end(), grasp.edges.begin(), grasp.edges.end());
  path.push_back(loopOf(g, holding));
  path.insert(path.end(), release.edges.begin(), release.edges.end());
  path.push_back(loopOf(g, "f"));
  path.push_back(-1);

  // One support (the table top): it is named without end configurations.
  const std::vector<std::string> expected{"approach box",
                                          "grasp box by top",
                                          "grasp box by top",
                                          "lift box",
                                          "lift box",
                                          "carry box",
                                          "place box on table top",
                                          "place box on table top",
                                          "release box",
                                          "retreat from box",
                                          "retreat",
                                          "move"};
  EXPECT_EQ(segmentLabels(g, path), expected);

  // By name, as stored runs keep them; unknown and empty names are "move".
  std::vector<std::string> names;
  for (TransitionIndex t : path) names.push_back(t < 0 ? "" : g.transition(t).name);
  EXPECT_EQ(segmentLabels(g, names), expected);
  EXPECT_EQ(segmentLabels(g, std::vector<std::string>{"no such transition"}),
            std::vector<std::string>{"move"});

  // A transit with no grasp after it and no release before it just moves the arm.
  EXPECT_EQ(segmentLabels(g, std::vector<TransitionIndex>{loopOf(g, "f")}),
            std::vector<std::string>{"move"});
}

// Level-set shortcuts (the flip cell's grasps with a free angle have them) read as the chain
// they stand for: its first edge's label.
TEST(SegmentLabels, ALevelSetShortcutReadsAsTheChainItStandsFor) {
  const auto problem = problemOf(exampleCell("flip"));
  const Graph& g = *problem->graph;
  int levelSets = 0;
  for (TransitionIndex t = 0; t < int(g.transitions().size()); ++t) {
    const Transition& ls = g.transition(t);
    if (!ls.isLevelSet() || ls.realizedBy < 0) continue;
    ++levelSets;
    const std::vector<std::string> label = segmentLabels(g, std::vector<TransitionIndex>{t});
    EXPECT_EQ(label,
              segmentLabels(g, std::vector<TransitionIndex>{g.chain(ls.realizedBy).edges.front()}))
        << ls.name;
    EXPECT_TRUE(label.front().rfind("grasp ", 0) == 0 || label.front().rfind("place ", 0) == 0)
        << ls.name << ": " << label.front();
  }
  EXPECT_GT(levelSets, 0);
}

TEST(SegmentLabels, ThePlaceLabelNamesThePadTheObjectEndsOn) {
  CellDescription cell = exampleCell("swap");
  const auto problem = problemOf(cell);
  const Graph& g = *problem->graph;
  const Model& m = g.model();
  const std::string holding = "arm/gripper grasps box_a/top";
  const WaypointChain& release = chainFor(g, TransitionKind::Release, "box_a/top", holding);
  const TransitionIndex place = release.edges.front();

  // box_a standing on each pad in turn (pad centres in examples.cpp), everything else as in
  // the initial configuration.
  const JointIndex joint = *m.findJoint("box_a/root_joint");
  const int iq = m.joints.at(std::size_t(joint)).idxQ;
  for (const auto& [y, pad] : {std::pair(-0.22, "table pad a"), std::pair(0.0, "table pad b"),
                               std::pair(0.22, "table pad c")}) {
    Vector q = problem->initial;
    q[iq] = 0.5, q[iq + 1] = y, q[iq + 2] = 0.45;
    q.segment<4>(iq + 3) << 0, 0, 0, 1;
    EXPECT_EQ(segmentLabels(g, std::vector<TransitionIndex>{place}, {q}),
              std::vector<std::string>{std::string("place box a on ") + pad});
  }
  // Without the end configuration the pad is unknown.
  EXPECT_EQ(segmentLabels(g, std::vector<TransitionIndex>{place}),
            std::vector<std::string>{"place box a"});
}

// A sampled trajectory as exports keep it: per sample its segment, transition name and
// configuration; the close event ends the grasp segment, the open starts the release.
TEST(SegmentLabels, SamplesAndEventsOfAnExportGetTheirSegmentsLabels) {
  const auto problem = problemOf(exampleCell("pick-place"));
  const Graph& g = *problem->graph;
  const WaypointChain& grasp = chainFor(g, TransitionKind::Grasp, "box/top", "free");
  const WaypointChain& release =
      chainFor(g, TransitionKind::Release, "box/top", "arm/gripper grasps box/top");
  const std::vector<double> q(problem->initial.data(),
                              problem->initial.data() + problem->initial.size());
  TrajectoryExport data;
  // Segment k lasts [k, k + 1) s with two samples; the gripper closes at 2 s (end of the
  // second grasp edge) and opens from 5.5 to 6 s (before the third release edge).
  const std::vector<TransitionIndex> path{
      grasp.edges[0],   grasp.edges[1],   grasp.edges[2],   loopOf(g, "arm/gripper grasps box/top"),
      release.edges[0], release.edges[1], release.edges[2], release.edges[3]};
  for (std::size_t k = 0; k < path.size(); ++k)
    for (double dt : {0.0, 0.5}) {
      data.times.push_back(double(k) + dt);
      data.segments.push_back(int(k));
      data.transitions.push_back(g.transition(path[k]).name);
      data.configurations.push_back(q);
    }
  data.events.push_back({2.0, 0.5, GripperEvent::Kind::Close, "arm/gripper", "box/top"});
  data.events.push_back({5.5, 0.5, GripperEvent::Kind::Open, "arm/gripper", "box/top"});
  const std::vector<std::string> labels = sampleLabels(g, data);
  ASSERT_EQ(labels.size(), data.size());
  EXPECT_EQ(labels.front(), "grasp box by top");
  EXPECT_EQ(labels[6], "carry box");
  EXPECT_EQ(labels.back(), "retreat from box");
  EXPECT_EQ(labels.at(sampleAt(data, 2.7)), "lift box");
  EXPECT_EQ(distinctSteps(labels), (std::vector<std::string>{"grasp box by top", "lift box",
                                                             "carry box", "place box on table top",
                                                             "release box", "retreat from box"}));
  const std::vector<std::string> steps = eventSteps(g, data);
  EXPECT_EQ(steps, (std::vector<std::string>{"grasp box by top", "release box"}));

  std::ostringstream csv;
  writeGripperEventsCsv(csv, data, steps);
  std::istringstream lines(csv.str());
  std::string header, close;
  std::getline(lines, header);
  std::getline(lines, close);
  EXPECT_EQ(header, "time,duration,kind,gripper,handle,step");
  EXPECT_EQ(close, "2,0.5,close,arm/gripper,box/top,grasp box by top");
  EXPECT_THROW(writeGripperEventsCsv(csv, data, {"one"}), std::invalid_argument);
}

TEST(SegmentLabels, BadInputNamesTheValue) {
  const auto problem = problemOf(exampleCell("pick-place"));
  const Graph& g = *problem->graph;
  const int n = int(g.transitions().size());
  try {
    segmentLabels(g, std::vector<TransitionIndex>{0, n});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("segment 1 follows transition " + std::to_string(n)),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(segmentLabels(g, std::vector<TransitionIndex>{0, 0}, {problem->initial}),
               std::invalid_argument);
  EXPECT_THROW(segmentLabels(g, std::vector<TransitionIndex>{0}, {Vector::Zero(3)}),
               std::invalid_argument);
}

TEST(SegmentLabels, PlainNameSpellsPrefixesAndUnderscoresAsSpaces) {
  EXPECT_EQ(plainName("table/top_surface"), "table top surface");
  EXPECT_EQ(plainName("box"), "box");
}

}  // namespace
}  // namespace afford
