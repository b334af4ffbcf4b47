#include "goal_agreement.hpp"

#include <algorithm>

#include "afford/graph/membership.hpp"
#include "afford/math/se3.hpp"

namespace afford::mrrt {

namespace {

// Leaf values agree within the precision the graph's projections work to.
bool sameValue(const Vector& a, const Vector& b, double tolerance) {
  return a.size() > 0 && a.size() == b.size() && (a - b).norm() <= tolerance;
}
}  // namespace

GoalAgreement::GoalAgreement(const Graph& graph, std::shared_ptr<const Model> model)
    : graph_(&graph), model_(std::move(model)), kinematics_(*model_) {
  partOf_.assign(graph.transitions().size(), -1);
  for (int t = 0; t < static_cast<int>(graph.transitions().size()); ++t) {
    const Transition& tr = graph.transition(t);
    if (!tr.isLevelSet()) continue;
    std::string key;
    for (const auto& c : tr.levelSet->targetLeaf.implicitConstraints) key += c->name() + ";";
    for (const auto& c : tr.levelSet->condition.implicitConstraints) key += c->name() + ";";
    int p = 0;
    while (p < static_cast<int>(parts_.size()) && parts_[p].key != key) ++p;
    if (p == static_cast<int>(parts_.size())) {
      TargetPart part;
      part.key = key;
      part.targetLeaf = &tr.levelSet->targetLeaf;
      part.condition = std::make_shared<Solver>(model_, tr.levelSet->condition);
      for (const auto& c : tr.levelSet->targetLeaf.implicitConstraints)
        if (const auto* f = dynamic_cast<const ContactPlacement*>(c->function().get()))
          part.placement = f;
      parts_.push_back(std::move(part));
    }
    partOf_[t] = p;
  }
}

const ContactPlacement* GoalAgreement::placementOf(TransitionIndex t) const {
  const int p = partOf_[t];
  return p < 0 ? nullptr : parts_[p].placement;
}

std::vector<Vector> GoalAgreement::partValues(const Vector& q) const {
  std::vector<Vector> values;
  for (const TargetPart& part : parts_) {
    SolverData data(*part.condition);
    values.push_back(part.condition->isSatisfied(data, q, membershipTolerance(*graph_))
                         ? flattenLeaf(graph_->leafOf(*part.targetLeaf, q))
                         : Vector());
  }
  return values;
}

/// Per target part: the world pose of the placed object's contact frame at q (kinematics
/// already computed), or the identity for parts that are not placements.
std::vector<SE3> GoalAgreement::partPoses(const Data& data) const {
  std::vector<SE3> poses;
  for (const TargetPart& part : parts_) {
    if (!part.placement) {
      poses.emplace_back();
      continue;
    }
    const AttachedFrame& f = part.placement->objectPolygons().front().frame;
    poses.push_back(data.oMi[f.joint] * f.placement);
  }
  return poses;
}

// A placed object agrees in world pose: its relative placement alone could be on a support
// that is not yet in place.
void GoalAgreement::update(const Roadmap& roadmap, int goalCount) {
  if (scoredGoals_ != goalCount) {
    goals_.clear();
    for (const RoadmapNode& n : roadmap.nodes())
      if (n.goal >= 0) {
        forwardKinematics(*model_, kinematics_, n.q);
        goals_.push_back({partValues(n.q), partPoses(kinematics_)});
      }
    nodeScore_.clear();
    scoredGoals_ = goalCount;
  }
  const auto& leaves = roadmap.leaves();
  while (leafParts_.size() < leaves.size())
    leafParts_.push_back(partValues(roadmap.node(leaves[leafParts_.size()].representative).q));
  while (nodeScore_.size() < roadmap.size()) {
    const RoadmapNode& node = roadmap.node(static_cast<int>(nodeScore_.size()));
    const std::vector<Vector>& v = leafParts_[node.leaf];
    forwardKinematics(*model_, kinematics_, node.q);
    const std::vector<SE3> poses = partPoses(kinematics_);
    int score = 0;
    const double poseTolerance = std::max(1e-5, membershipTolerance(*graph_));
    for (const GoalParts& g : goals_) {
      int agree = 0;
      for (std::size_t p = 0; p < v.size(); ++p) {
        if (v[p].size() == 0 || g.values[p].size() == 0) continue;
        if (parts_[p].placement)
          agree += (poses[p].t - g.poses[p].t).norm() <= poseTolerance &&
                   log3(g.poses[p].R.transpose() * poses[p].R).norm() <= poseTolerance;
        else
          agree += sameValue(v[p], g.values[p], membershipTolerance(*graph_));
      }
      score = std::max(score, agree);
    }
    nodeScore_.push_back(score);
  }
}

bool GoalAgreement::isGoalValue(TransitionIndex t, const Vector& rhs) const {
  const int p = partOf_[t];
  for (const GoalParts& g : goals_)
    if (sameValue(rhs, g.values[p], membershipTolerance(*graph_))) return true;
  return false;
}

}  // namespace afford::mrrt
