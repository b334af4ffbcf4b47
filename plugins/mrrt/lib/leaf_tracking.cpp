#include "leaf_tracking.hpp"

#include <algorithm>

#include "afford/constraints/solver.hpp"
#include "afford/graph/membership.hpp"
#include "afford/model/configuration.hpp"

namespace afford::mrrt {

namespace {}

LeafTracker::LeafTracker(const Graph& graph, std::shared_ptr<const Model> model)
    : graph_(&graph),
      model_(std::move(model)),
      targets_(graph.transitions().size()),
      leafKinematics_(*model_),
      nearKinematics_(*model_) {}

// Leaves are grouped as they are added; a leaf's representative never changes, so a leaf's
// group never does either.
void LeafTracker::update(TransitionIndex t, const Roadmap& roadmap) {
  Targets& targets = targets_[t];
  const auto& leaves = roadmap.leaves();
  if (targets.groupOfLeaf.size() >= leaves.size()) return;
  const Transition& tr = graph_->transition(t);
  const Solver condition(model_, tr.levelSet->condition, graph_->projection());
  SolverData cdata(condition);
  for (int l = static_cast<int>(targets.groupOfLeaf.size()); l < static_cast<int>(leaves.size());
       ++l) {
    const Vector& q = roadmap.node(leaves[l].representative).q;
    int group = -1;
    if (condition.isSatisfied(cdata, q, membershipTolerance(*graph_))) {
      const Vector rhs = flattenLeaf(graph_->leafOf(tr.levelSet->targetLeaf, q));
      for (int g = 0; g < static_cast<int>(targets.groups.size()) && group < 0; ++g)
        if ((targets.groups[g].rhs - rhs).norm() <= membershipTolerance(*graph_)) group = g;
      if (group < 0) {
        group = static_cast<int>(targets.groups.size());
        targets.groups.push_back({rhs, {}});
      }
      targets.groups[group].leaves.push_back(l);
    }
    targets.groupOfLeaf.push_back(group);
  }
}

std::vector<std::vector<int>> LeafTracker::candidates(TransitionIndex t, int fromRoot,
                                                      Roadmap& roadmap, bool towardsGoal,
                                                      const GoalAgreement& agreement) {
  update(t, roadmap);
  const Targets& targets = targets_[t];
  std::vector<std::vector<int>> out;
  std::vector<const Vector*> values;
  for (const Targets::Group& g : targets.groups) {
    std::vector<int> usable;
    for (int l : g.leaves)
      if (roadmap.root(roadmap.leaves()[l].representative) != fromRoot) usable.push_back(l);
    if (usable.empty()) continue;
    out.push_back(std::move(usable));
    values.push_back(&g.rhs);
  }
  if (!towardsGoal || out.empty()) return out;
  // Extending from the leaves closest to the goal: target the goal's own value.
  std::vector<std::vector<int>> goalValued;
  for (std::size_t k = 0; k < out.size(); ++k)
    if (agreement.isGoalValue(t, *values[k])) goalValued.push_back(out[k]);
  return goalValued.empty() ? out : goalValued;
}

void LeafTracker::seedTarget(TransitionIndex t, const ContactPlacement* placement,
                             const Vector& qNear, const Vector& qLeaf, Vector& q) {
  if (!placement) return;
  const ContactPlacement& f = *placement;
  forwardKinematics(*model_, leafKinematics_, qLeaf);
  const auto [o, s] = f.selectPair(leafKinematics_);
  const JointIndex jo = f.objectPolygons()[o].frame.joint;
  const JointIndex js = f.supportPolygons()[s].frame.joint;
  const Joint& joint = model_->joints[jo];
  if (joint.type != JointType::Floating || joint.parent != 0) return;
  const SE3 supportToObject = leafKinematics_.oMi[js].inverse() * leafKinematics_.oMi[jo];
  forwardKinematics(*model_, nearKinematics_, qNear);
  const SE3 world = nearKinematics_.oMi[js] * supportToObject;
  Vector pose(7);
  setFloatingPose(pose, 0, joint.placement.inverse() * world);
  ConstraintSet ik;
  for (const auto& c : graph_->transition(t).targetConstraints.implicitConstraints) {
    const auto* cp = dynamic_cast<const ContactPlacement*>(c->function().get());
    if (!cp || cp->objectPolygons().front().frame.joint != jo) ik.add(c);
  }
  for (const auto& c : graph_->transition(t).targetConstraints.explicitConstraints) ik.add(c);
  ik.merge(lockedJoint(*model_, joint.name));
  Solver solver(model_, ik, graph_->projection());
  solver.setRightHandSideFromConfiguration(qNear);
  solver.setRightHandSide(joint.name, pose);
  SolverData data(solver);
  Vector seeded = q;
  setFloatingPose(seeded, joint.idxQ, joint.placement.inverse() * world);
  if (solver.solve(data, seeded).converged()) q = seeded;
}

}  // namespace afford::mrrt
