// The diagnostics of the graph rules and the constraint graph: handles and grippers the rules
// leave unused, rules that match nothing, and a path of states from the initial state to the
// goal that grasps every object that must move.
#include <algorithm>
#include <deque>

#include "diagnoser.hpp"

namespace afford::diagnostics_detail {

// ----------------------------------------------------------------------------------------------
// Annotations and rules

bool Diagnoser::mayGrasp(int g, int h) const {
  return partOfLink(model_, model_.grippers[g].link) !=
             partOfLink(model_, model_.handles[h].link) &&
         rules_.allows(model_.grippers[g].name, model_.handles[h].name);
}

void Diagnoser::checkRules() {
  const int ng = static_cast<int>(model_.grippers.size());
  const int nh = static_cast<int>(model_.handles.size());
  for (int h = 0; h < nh; ++h) {
    const std::string& handle = model_.handles[h].name;
    std::set<int> forbidding;
    bool allowed = false, candidate = false;
    for (int g = 0; g < ng; ++g) {
      if (partOfLink(model_, model_.grippers[g].link) == partOfLink(model_, model_.handles[h].link))
        continue;
      candidate = true;
      if (mayGrasp(g, h)) {
        allowed = true;
        break;
      }
      forbidding.insert(rules_.decidingRule(model_.grippers[g].name, handle));
    }
    if (allowed) continue;
    std::vector<std::string> subjects = {handle};
    std::string because = "the cell has no gripper";
    if (candidate) {
      because = "forbidden by ";
      for (int r : forbidding) {
        because += (subjects.size() > 1 ? ", " : "") + ruleName(r);
        subjects.push_back(ruleName(r));
      }
    }
    add(Severity::Warning, "handle-not-graspable",
        "no gripper may grasp handle " + quoted(handle) + ": " + because, subjects,
        candidate ? "allow a gripper to grasp it (a graph rule with allow: true before the "
                    "forbidding one), or remove the handle"
                  : "add a robot with a gripper annotation");
  }
  for (int g = 0; g < ng; ++g) {
    bool any = false, candidate = false;
    for (int h = 0; h < nh && !any; ++h) {
      candidate = candidate || partOfLink(model_, model_.grippers[g].link) !=
                                   partOfLink(model_, model_.handles[h].link);
      any = mayGrasp(g, h);
    }
    if (any) continue;
    const std::string& gripper = model_.grippers[g].name;
    add(Severity::Warning, "gripper-grasps-nothing",
        "gripper " + quoted(gripper) + " may grasp no handle: " +
            (candidate ? "the graph rules forbid every handle for it"
                       : "the cell has no handle it could hold"),
        {gripper},
        candidate ? "allow it some handles (graph rules), or remove the gripper annotation"
                  : "annotate handles on the objects to manipulate");
  }
  for (std::size_t r = 0; r < rules_.size(); ++r) {
    const bool grippers =
        std::any_of(model_.grippers.begin(), model_.grippers.end(),
                    [&](const auto& g) { return rules_.matchesGripper(r, g.name); });
    const bool handles =
        std::any_of(model_.handles.begin(), model_.handles.end(),
                    [&](const auto& h) { return rules_.matchesHandle(r, h.name); });
    if (grippers && handles) continue;
    const GraphRule& rule = cell_.graphRules[r];
    add(Severity::Warning, "rule-matches-nothing",
        ruleName(static_cast<int>(r)) + " ('" + rule.grippers + "', '" + rule.handles + "'): its " +
            (grippers ? "handle" : "gripper") + " pattern matches no " +
            (grippers ? "handle" : "gripper") + " of the cell, so it decides nothing",
        {ruleName(static_cast<int>(r))},
        "correct the pattern (a full match on prefixed names, e.g. 'box/.*'), or remove the "
        "rule");
  }
}

// ----------------------------------------------------------------------------------------------
// The constraint graph

std::vector<char> Diagnoser::reachable(const std::vector<StateIndex>& from, bool reverse) const {
  const std::size_t n = graph_.states().size();
  std::vector<std::vector<StateIndex>> next(n);
  for (const Transition& t : graph_.transitions())
    reverse ? next[t.to].push_back(t.from) : next[t.from].push_back(t.to);
  std::vector<char> seen(n, 0);
  std::deque<StateIndex> queue;
  for (StateIndex s : from)
    if (!seen[s]) seen[s] = 1, queue.push_back(s);
  while (!queue.empty()) {
    const StateIndex s = queue.front();
    queue.pop_front();
    for (StateIndex t : next[s])
      if (!seen[t]) seen[t] = 1, queue.push_back(t);
  }
  return seen;
}

void Diagnoser::checkGraph() {
  const auto start = graph_.stateOf(initial_, o_.placementTolerance, false);
  if (!start) {
    add(Severity::Error, "initial-state-unknown",
        "the initial configuration is in no state of the constraint graph: some object is "
        "neither resting on a support (placement) nor held, or a locked joint is off",
        {}, "fix the placement and collision findings of the initial configuration");
    return;
  }
  if (cell_.goalJointValues.empty()) return;
  std::vector<StateIndex> targets = problem_.goalStates;  // a goal state the task names
  if (targets.empty())
    for (StateIndex s = 0; s < static_cast<StateIndex>(graph_.states().size()); ++s)
      if (!graph_.state(s).isWaypoint() && graph_.contains(s, goal_, o_.placementTolerance))
        targets.push_back(s);
  const bool goalInState = !targets.empty();
  if (!goalInState)  // the goal pose is reported above; aim at any grasp-free state
    for (StateIndex s = 0; s < static_cast<StateIndex>(graph_.states().size()); ++s) {
      const State& state = graph_.state(s);
      if (!state.isWaypoint() && state.numberOfGrasps() == 0) targets.push_back(s);
    }
  const std::vector<char> forward = reachable({*start}, false);
  const std::vector<char> backward = reachable(targets, true);
  std::vector<std::string> targetNames;
  for (StateIndex s : targets) targetNames.push_back(graph_.state(s).name);
  const std::string& startName = graph_.state(*start).name;
  if (std::none_of(targets.begin(), targets.end(), [&](StateIndex s) { return forward[s]; })) {
    std::vector<std::string> subjects = {startName};
    subjects.insert(subjects.end(), targetNames.begin(), targetNames.end());
    add(Severity::Error, "goal-state-unreachable",
        "no sequence of transitions of the constraint graph leads from the initial state " +
            quoted(startName) + " to " +
            (goalInState ? "a state of the goal (" : "a grasp-free state (") +
            joinQuoted(targetNames) + ")",
        subjects, "allow the grasps the task needs (graph rules), or change the goal");
    return;
  }
  for (int p : movingParts_) {
    if (model_.parts[p].kind != PartKind::Object) continue;
    bool grasped = false;
    for (StateIndex s = 0; s < static_cast<StateIndex>(graph_.states().size()) && !grasped; ++s) {
      if (!forward[s] || !backward[s]) continue;
      for (int h : graph_.state(s).assignment)
        if (h >= 0 && partOfLink(model_, model_.handles[h].link) == p) grasped = true;
    }
    if (!grasped) reportCannotMove(p);
  }
}

void Diagnoser::reportCannotMove(int p) {
  const std::string& prefix = model_.parts[p].prefix;
  std::vector<std::string> handles;
  bool anyAllowed = false;
  for (int h = 0; h < static_cast<int>(model_.handles.size()); ++h) {
    if (partOfLink(model_, model_.handles[h].link) != p) continue;
    handles.push_back(model_.handles[h].name);
    for (int g = 0; g < static_cast<int>(model_.grippers.size()); ++g)
      anyAllowed = anyAllowed || mayGrasp(g, h);
  }
  std::string why =
      handles.empty() ? "it has no handle"
      : anyAllowed
          ? "the states grasping it are not on a path from the initial state to "
            "the goal"
          : "the graph rules forbid every grasp of its handles (" + joinQuoted(handles) + ")";
  std::vector<std::string> subjects = {prefix};
  subjects.insert(subjects.end(), handles.begin(), handles.end());
  add(Severity::Error, "object-cannot-move",
      quoted(prefix) +
          " must move to its goal but no path of the constraint graph grasps it: " + why,
      subjects,
      handles.empty() ? "annotate a handle on " + quoted(prefix)
                      : "allow a gripper to grasp one of its handles (graph rules)");
}

}  // namespace afford::diagnostics_detail
