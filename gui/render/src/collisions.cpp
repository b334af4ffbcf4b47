#include "afford/render/collisions.hpp"

#include <algorithm>
#include <cassert>
#include <stdexcept>

namespace afford::render {

std::vector<CollidingPair> collidingPairs(const CollisionModel& cmodel, CollisionData& cdata,
                                          Data& data, const Vector& q,
                                          const CollidingPairsOptions& options) {
  if (!(options.touchTolerance >= 0.0))
    throw std::invalid_argument("collidingPairs: touch tolerance is " +
                                std::to_string(options.touchTolerance) +
                                ", expected a non-negative distance");
  CollisionRequest request;
  request.stopAtFirstCollision = false;
  request.enableContact = options.touchTolerance > 0.0;  // for the penetration depths
  request.validateConfiguration = true;
  request.ignoredPairs = options.ignoredPairs;
  CollisionResult result;
  checkCollision(cmodel, cdata, cmodel.model(), data, q, request, result);
  std::vector<CollidingPair> pairs;
  for (const CollisionContact& c : result.contacts) {
    if (request.enableContact && !c.withinMarginOnly &&
        c.penetrationDepth <= options.touchTolerance)
      continue;  // touching
    CollidingPair p;
    p.body1 = c.body1;
    p.body2 = c.body2;
    p.name1 = c.bodyName1;
    p.name2 = c.bodyName2;
    if (p.body1 > p.body2) {
      std::swap(p.body1, p.body2);
      std::swap(p.name1, p.name2);
    }
    assert(p.body1 != p.body2);  // same-body pairs are never active
    p.type = c.type;
    p.withinMarginOnly = c.withinMarginOnly;
    pairs.push_back(std::move(p));
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const CollidingPair& a, const CollidingPair& b) {
    return std::pair(a.body1, a.body2) < std::pair(b.body1, b.body2);
  });
  // One entry per body pair: margin-only when every geometry pair of it is.
  std::vector<CollidingPair> out;
  for (CollidingPair& p : pairs) {
    if (!out.empty() && out.back().body1 == p.body1 && out.back().body2 == p.body2) {
      out.back().withinMarginOnly = out.back().withinMarginOnly && p.withinMarginOnly;
      continue;
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<FrameIndex> collidingBodies(const std::vector<CollidingPair>& pairs) {
  std::vector<FrameIndex> bodies;
  for (const CollidingPair& p : pairs) {
    bodies.push_back(p.body1);
    bodies.push_back(p.body2);
  }
  std::sort(bodies.begin(), bodies.end());
  bodies.erase(std::unique(bodies.begin(), bodies.end()), bodies.end());
  return bodies;
}

namespace {
const Problem& checkedProblem(const std::shared_ptr<const Problem>& problem) {
  if (!problem || !problem->graph || !problem->collision)
    throw std::invalid_argument(
        "ReplayCollisions: the problem is null or has no graph or collision model");
  return *problem;
}
}  // namespace

ReplayCollisions::ReplayCollisions(std::shared_ptr<const Problem> problem)
    : problem_(std::move(problem)),
      filters_(*checkedProblem(problem_).graph, *problem_->collision),
      cdata_(*problem_->collision),
      data_(*problem_->model) {}

ReplayCollisions::~ReplayCollisions() = default;

std::vector<FrameIndex> ReplayCollisions::collidingBodies(const Model& model, const Vector& q,
                                                          const std::string& transition,
                                                          double touchTolerance) {
  CollidingPairsOptions options;
  options.touchTolerance = touchTolerance;
  if (const auto t =
          transition.empty() ? std::nullopt : problem_->graph->findTransition(transition))
    options.ignoredPairs = &filters_.transition(*t);
  std::vector<FrameIndex> bodies;
  for (const CollidingPair& p : collidingPairs(*problem_->collision, cdata_, data_, q, options))
    for (const std::string* name : {&p.name1, &p.name2})
      if (const auto f = model.findFrame(*name)) bodies.push_back(*f);
  std::sort(bodies.begin(), bodies.end());
  bodies.erase(std::unique(bodies.begin(), bodies.end()), bodies.end());
  return bodies;
}

}  // namespace afford::render
