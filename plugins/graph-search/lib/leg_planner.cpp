#include "leg_planner.hpp"

#include <algorithm>

#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"

namespace afford::graph_search {

namespace {
/// An extension shorter than this (Lie-group distance) adds no node (as mrrt's 1 mm).
constexpr double kMinProgress = 1e-3;
constexpr double kSameConfiguration = 1e-9;
/// Steps of one connect (RRT-Connect) before it gives up.
constexpr int kMaxConnectSteps = 50;

void append(std::vector<Vector>& out, const std::vector<Vector>& samples) {
  for (const Vector& q : samples)
    if (out.empty() || (out.back() - q).norm() > kSameConfiguration) out.push_back(q);
}
}  // namespace

int LegPlanner::Tree::add(Node node) {
  const int id = static_cast<int>(nodes.size());
  index.add(id, node.q);
  nodes.push_back(std::move(node));
  return id;
}

LegPlanner::LegPlanner(const Problem& problem, mrrt::TransitionExtender& extender,
                       const Settings& settings)
    : problem_(&problem),
      extender_(&extender),
      settings_(settings),
      metric_(std::make_shared<const ConfigurationMetric>(problem.model, problem.distanceWeights)) {
}

std::optional<LegPlanner::Steer> LegPlanner::steer(TransitionIndex t, const Solver& solver,
                                                   const Vector& q0, const Vector& q1) {
  bool complete = false;
  const ConstrainedPath::Ptr path = extender_->projectPath(t, solver, q0, q1, complete);
  if (!path) return std::nullopt;
  PathValidationResult vres;
  const bool valid = extender_->validate(t, *path, vres);
  const std::vector<Vector>& w = path->waypoints();
  const std::vector<double>& at = path->waypointParameters();
  Steer s;
  s.certified = path->certified();
  if (valid) {
    s.samples = w;
    s.reached = complete;
  } else {
    // The longest prefix ending at a projected sample inside the valid part.
    std::size_t k = 0;
    while (k + 1 < w.size() && at[k + 1] <= vres.validLength) ++k;
    s.samples.assign(w.begin(), w.begin() + static_cast<long>(k) + 1);
  }
  if (s.samples.size() < 2) return std::nullopt;
  if (distance(*problem_->model, s.samples.front(), s.samples.back(), problem_->distanceWeights) <
          kMinProgress &&
      !s.reached)
    return std::nullopt;
  return s;
}

std::vector<Vector> LegPlanner::samplesFromRoot(const Tree& tree, int n) {
  std::vector<int> chain;
  for (int k = n; k >= 0; k = tree.nodes[k].parent) chain.push_back(k);
  std::reverse(chain.begin(), chain.end());
  std::vector<Vector> out{tree.nodes[chain.front()].q};
  for (std::size_t i = 1; i < chain.size(); ++i) append(out, tree.nodes[chain[i]].piece);
  return out;
}

LegResult LegPlanner::plan(TransitionIndex t, const Vector& a, const Vector& b,
                           std::int64_t maxIterations, std::mt19937_64& rng,
                           const std::function<bool()>& stop) {
  const Graph& graph = *problem_->graph;
  const Model& model = *problem_->model;
  const auto solver = std::make_shared<const Solver>(
      graph.pathSolver(t, &a, std::nullopt, settings_.restingObjects));
  LegResult result;
  bool certified = true;
  auto finish = [&](std::vector<Vector> samples) {
    result.path = ConstrainedPath::create(solver, std::move(samples), certified, t,
                                          problem_->distanceWeights);
  };
  // The direct path is the first iteration.
  if (stop && stop()) {
    result.stopped = true;
    return result;
  }
  ++result.iterations;
  if (auto direct = steer(t, *solver, a, b); direct && direct->reached) {
    result.nodes = 2;
    certified = direct->certified;
    finish(direct->samples);
    return result;
  }
  Tree start(metric_), goal(metric_);
  start.add({a, -1, {}});
  goal.add({b, -1, {}});
  Tree* grow = &start;
  Tree* other = &goal;
  SolverData data(*solver);
  while (result.iterations < maxIterations) {
    if (stop && stop()) {
      result.stopped = true;
      break;
    }
    ++result.iterations;
    // Extend `grow` towards a sample of the leaf.
    Vector target = randomConfiguration(model, rng);
    const Neighbor near = grow->index.nearest(target);
    if (near.distance > settings_.range)
      target = interpolate(model, grow->nodes[near.id].q, target, settings_.range / near.distance);
    if (solver->solve(data, target).converged() && withinBounds(model, target, 1e-9)) {
      const Vector qNear = grow->nodes[near.id].q;
      if (auto s = steer(t, *solver, qNear, target)) {
        certified = certified && s->certified;
        const Vector qNew = s->samples.back();
        const int added = grow->add({qNew, near.id, std::move(s->samples)});
        // Connect `other` to the new node (RRT-Connect's connect): steps of at most `range`
        // from its nearest node, each kept as far as it is valid, until the node is reached or
        // a step stops short.
        int from = other->index.nearest(qNew).id;
        for (int step = 0; step < kMaxConnectSteps; ++step) {
          const Vector qFrom = other->nodes[from].q;
          const double d = distance(model, qFrom, qNew, problem_->distanceWeights);
          Vector towards = qNew;
          const bool last = d <= settings_.range;
          if (!last) {
            towards = interpolate(model, qFrom, qNew, settings_.range / d);
            if (!solver->solve(data, towards).converged()) break;
          }
          auto c = steer(t, *solver, qFrom, towards);
          if (!c) break;
          certified = certified && c->certified;
          const bool reached = c->reached;
          const Vector qEnd = c->samples.back();
          from = other->add({qEnd, from, std::move(c->samples)});
          if (!reached) break;
          if (last) {
            const bool fromStart = grow == &start;
            std::vector<Vector> fromA = samplesFromRoot(start, fromStart ? added : from);
            std::vector<Vector> fromB = samplesFromRoot(goal, fromStart ? from : added);
            std::reverse(fromB.begin(), fromB.end());
            append(fromA, fromB);
            result.nodes = start.nodes.size() + goal.nodes.size();
            finish(std::move(fromA));
            return result;
          }
        }
      }
    }
    std::swap(grow, other);
  }
  result.nodes = start.nodes.size() + goal.nodes.size();
  return result;
}

}  // namespace afford::graph_search
