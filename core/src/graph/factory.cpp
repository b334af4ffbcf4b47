#include "afford/graph/factory.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

#include "afford/graph/state_rules.hpp"
#include "preplacement_distances.hpp"

namespace afford {

RuleMatcher::RuleMatcher(const std::vector<GraphRule>& rules) {
  for (std::size_t i = 0; i < rules.size(); ++i) {
    try {
      rules_.push_back(
          {RulePattern(rules[i].grippers), RulePattern(rules[i].handles), rules[i].allow});
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("graph rule " + std::to_string(i) + ": " + e.what());
    }
  }
}

bool RuleMatcher::matchesGripper(std::size_t rule, const std::string& name) const {
  return rules_.at(rule).grippers.fullMatch(name);
}

bool RuleMatcher::matchesHandle(std::size_t rule, const std::string& name) const {
  return rules_.at(rule).handles.fullMatch(name);
}

int RuleMatcher::decidingRule(const std::string& gripper, const std::string& handle) const {
  for (std::size_t i = 0; i < rules_.size(); ++i)
    if (matchesGripper(i, gripper) && matchesHandle(i, handle)) return static_cast<int>(i);
  return -1;
}

bool RuleMatcher::allows(const std::string& gripper, const std::string& handle) const {
  const int rule = decidingRule(gripper, handle);
  return rule < 0 || rules_[static_cast<std::size_t>(rule)].allow;
}

namespace {

bool listAllows(const GraphOptions& options, const std::string& gripper,
                const std::string& handle) {
  if (!options.allowedGrasps) return true;
  for (const auto& [g, h] : *options.allowedGrasps)
    if (g == gripper && h == handle) return true;
  return false;
}

/// What the factory knows about one Object part.
struct ObjectInfo {
  int part = -1;
  bool placeable = false;
  std::string contact;
  ConstraintSet placement, placementComplement, preplacement;
  ConstraintSet locked;  ///< joints locked while the object is not held
};

class Factory {
 public:
  Factory(std::shared_ptr<const Model> model, const GraphOptions& options)
      : modelPtr_(std::move(model)), model_(*modelPtr_), options_(options) {}

  std::shared_ptr<const Graph> build();

 private:
  int partOfLink(const std::string& link) const {
    return model_.frames[model_.frameIndex(link)].part;
  }
  void analyseParts();
  void enumerate();
  bool hasCycle(const std::vector<int>& assignment) const;
  const ConstraintSet& graspSet(int g, int h) { return cached(grasp_, g, h, 0); }
  const ConstraintSet& graspComplementSet(int g, int h) { return cached(graspComp_, g, h, 1); }
  const ConstraintSet& pregraspSet(int g, int h) { return cached(pregrasp_, g, h, 2); }
  const ConstraintSet& cached(std::map<std::pair<int, int>, ConstraintSet>& cache, int g, int h,
                              int which);
  ConstraintSet stateConstraints(const std::vector<int>& a);
  /// The locked joints (GraphOptions::lockedJoints) of the grasp state named `state`.
  ConstraintSet jointLocks(const std::string& state) const;
  void checkJointLocks() const;
  ConstraintSet stateParametrization(const std::vector<int>& a);
  /// The Object part whose handle h is, or nullptr.
  const ObjectInfo* objectOfHandle(int h) const {
    auto it = objects_.find(handlePart_[h]);
    return it == objects_.end() ? nullptr : &it->second;
  }
  bool held(const std::vector<int>& a, int part) const {
    for (int h : a)
      if (h >= 0 && handlePart_[h] == part) return true;
    return false;
  }
  std::string graspLabel(int g, int h) const {
    return model_.grippers[g].name + " > " + model_.handles[h].name;
  }
  std::string releaseLabel(int g, int h) const {
    return model_.grippers[g].name + " < " + model_.handles[h].name;
  }
  std::string shortName(StateIndex s) const {
    return states_[s].name == "free" ? std::string("f") : states_[s].name;
  }
  double weightFor(const std::string& name, double fallback) {
    auto it = options_.weights.find(name);
    if (it == options_.weights.end()) return fallback;
    used_.insert(name);
    if (it->second < 0.0 || it->second != it->second)
      throw std::invalid_argument("graph weight for '" + name + "' is negative or NaN");
    return it->second;
  }
  TransitionIndex addTransition(std::string name, TransitionKind kind, StateIndex from,
                                StateIndex to, StateIndex containing, ConstraintSet param,
                                double weight, bool isShort);
  void addGraspTransitions(StateIndex s, StateIndex t, int g, int h);

  std::shared_ptr<const Model> modelPtr_;
  const Model& model_;
  const GraphOptions& options_;
  std::vector<int> gripperPart_, handlePart_;
  std::map<int, ObjectInfo> objects_;
  std::map<std::pair<int, int>, ConstraintSet> grasp_, graspComp_, pregrasp_;
  std::vector<std::vector<int>> assignments_;
  std::map<std::vector<int>, StateIndex> stateOfAssignment_;
  std::vector<State> states_;
  std::vector<Transition> transitions_;
  std::vector<WaypointChain> chains_;
  std::vector<std::string> warnings_;
  std::set<std::string> used_;
};

const ConstraintSet& Factory::cached(std::map<std::pair<int, int>, ConstraintSet>& cache, int g,
                                     int h, int which) {
  auto key = std::make_pair(g, h);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const std::string& gn = model_.grippers[g].name;
  const std::string& hn = model_.handles[h].name;
  ConstraintSet set = which == 0   ? grasp(model_, gn, hn)
                      : which == 1 ? graspComplement(model_, gn, hn)
                                   : pregrasp(model_, gn, hn);
  return cache.emplace(key, std::move(set)).first->second;
}

void Factory::analyseParts() {
  for (const auto& g : model_.grippers) gripperPart_.push_back(partOfLink(g.link));
  for (const auto& h : model_.handles) handlePart_.push_back(partOfLink(h.link));
  for (int p = 0; p < static_cast<int>(model_.parts.size()); ++p) {
    const Part& part = model_.parts[p];
    if (part.kind != PartKind::Object) continue;
    ObjectInfo info;
    info.part = p;
    std::vector<std::string> own, supports;
    for (const auto& c : model_.contacts) {
      const int cp = partOfLink(c.link);
      if (cp == p)
        own.push_back(c.name);
      else if (model_.parts[cp].kind != PartKind::Robot)
        supports.push_back(c.name);
    }
    // The root joint: the part's joint whose parent is outside the part.
    JointIndex root = -1;
    for (JointIndex j : part.joints) {
      const JointIndex parent = model_.joints[j].parent;
      if (parent <= 0 || model_.joints[parent].part != p) {
        root = j;
        break;
      }
    }
    const bool freeRoot = root >= 0 && (model_.joints[root].type == JointType::Floating ||
                                        model_.joints[root].type == JointType::Planar);
    if (!own.empty() && freeRoot && !supports.empty()) {
      info.placeable = true;
      // The object may rest on any of its documented faces (a cube on its top or bottom).
      info.contact = own.front();
      info.placement = placement(model_, own, supports, options_.placementMargin);
      info.placementComplement = placementComplement(model_, own, supports);
      const std::vector<double> lifts =
          graph_detail::preplacementDistancesOf(model_, options_, p, own);
      const auto [lowest, highest] = std::minmax_element(lifts.begin(), lifts.end());
      if (*highest > 0.0)
        info.preplacement =
            *lowest == *highest
                ? preplacement(model_, own, supports, *highest, options_.placementMargin)
                : preplacement(model_, own, supports, lifts, options_.placementMargin);
    } else if (!own.empty() && freeRoot) {
      warnings_.push_back("object '" + part.prefix +
                          "' has a contact surface but the cell has no support: its joints are "
                          "locked when it is not held");
    }
    for (JointIndex j : part.joints) {
      if (info.placeable && j == root) continue;
      if (model_.joints[j].nq == 0) continue;  // mimic
      info.locked.merge(lockedJoint(model_, model_.joints[j].name));
    }
    objects_.emplace(p, std::move(info));
  }
}

bool Factory::hasCycle(const std::vector<int>& a) const {
  // Edge gripper part -> handle part for held pairs between Object parts.
  std::map<int, std::vector<int>> next;
  for (int g = 0; g < static_cast<int>(a.size()); ++g)
    if (a[g] >= 0 && objects_.count(gripperPart_[g]) && objects_.count(handlePart_[a[g]]))
      next[gripperPart_[g]].push_back(handlePart_[a[g]]);
  std::map<int, int> color;  // 0 new, 1 on stack, 2 done
  std::function<bool(int)> visit = [&](int p) {
    color[p] = 1;
    for (int n : next[p]) {
      if (color[n] == 1) return true;
      if (color[n] == 0 && visit(n)) return true;
    }
    color[p] = 2;
    return false;
  };
  for (const auto& [p, unused] : next)
    if (color[p] == 0 && visit(p)) return true;
  return false;
}

void Factory::enumerate() {
  const int ng = static_cast<int>(model_.grippers.size());
  const int nh = static_cast<int>(model_.handles.size());
  std::vector<std::vector<char>> allowed(ng, std::vector<char>(nh, 0));
  const RuleMatcher rules(options_.rules);
  if (options_.allowedGrasps) {
    for (const auto& [gn, hn] : *options_.allowedGrasps) {
      bool gOk = false, hOk = false;
      for (const auto& g : model_.grippers) gOk = gOk || g.name == gn;
      for (const auto& h : model_.handles) hOk = hOk || h.name == hn;
      if (!gOk || !hOk)
        throw std::invalid_argument("allowed grasp ('" + gn + "', '" + hn + "'): no " +
                                    (gOk ? "handle named '" + hn : "gripper named '" + gn) +
                                    "' in the model");
    }
  }
  for (int g = 0; g < ng; ++g)
    for (int h = 0; h < nh; ++h)
      allowed[g][h] = gripperPart_[g] != handlePart_[h] &&
                      rules.allows(model_.grippers[g].name, model_.handles[h].name) &&
                      listAllows(options_, model_.grippers[g].name, model_.handles[h].name);
  std::vector<int> a(ng, -1);
  std::vector<char> usedHandle(nh, 0);
  std::vector<std::string> gripperNames;
  for (const auto& g : model_.grippers) gripperNames.push_back(g.name);
  const StateRuleMatcher stateRules(options_.stateRules, gripperNames);
  const auto stateAllowed = [&](const std::vector<int>& assignment) {
    if (stateRules.empty()) return true;
    std::vector<std::string> held;
    for (int h : assignment) held.push_back(h < 0 ? std::string() : model_.handles[h].name);
    return stateRules.allows(held);
  };
  std::function<void(int)> assign = [&](int g) {
    if (g == ng) {
      if (!hasCycle(a) && stateAllowed(a)) assignments_.push_back(a);
      return;
    }
    a[g] = -1;
    assign(g + 1);
    for (int h = 0; h < nh; ++h) {
      if (!allowed[g][h] || usedHandle[h]) continue;
      a[g] = h;
      usedHandle[h] = 1;
      assign(g + 1);
      usedHandle[h] = 0;
      a[g] = -1;
    }
  };
  assign(0);
  if (assignments_.empty())
    throw std::invalid_argument(
        "the graph rules leave no grasp state (a state rule applies to no assignment, or "
        "forbids all); check the state rules");
}

ConstraintSet Factory::stateConstraints(const std::vector<int>& a) {
  ConstraintSet set;
  for (int g = 0; g < static_cast<int>(a.size()); ++g)
    if (a[g] >= 0) set.merge(graspSet(g, a[g]));
  for (const auto& [p, info] : objects_) {
    if (held(a, p)) continue;
    if (info.placeable) set.merge(info.placement);
    set.merge(info.locked);
  }
  return set;
}

ConstraintSet Factory::stateParametrization(const std::vector<int>& a) {
  ConstraintSet set;
  for (int g = 0; g < static_cast<int>(a.size()); ++g)
    if (a[g] >= 0) set.merge(graspComplementSet(g, a[g]));
  for (const auto& [p, info] : objects_) {
    if (held(a, p)) continue;
    if (info.placeable) set.merge(info.placementComplement);
    set.merge(info.locked);
  }
  return set;
}

ConstraintSet Factory::jointLocks(const std::string& state) const {
  ConstraintSet set;
  for (const GraphOptions::JointLock& lock : options_.lockedJoints)
    if (lock.states.empty() ||
        std::find(lock.states.begin(), lock.states.end(), state) != lock.states.end())
      set.merge(lockedJoint(model_, lock.joint));
  return set;
}

void Factory::checkJointLocks() const {
  for (const GraphOptions::JointLock& lock : options_.lockedJoints) {
    if (!model_.findJoint(lock.joint))
      throw std::invalid_argument("locked joint '" + lock.joint + "': no such joint in the model");
    for (const std::string& name : lock.states)
      if (std::none_of(states_.begin(), states_.end(),
                       [&](const State& s) { return s.name == name; })) {
        std::string names;
        for (const State& s : states_) names += (names.empty() ? "'" : ", '") + s.name + "'";
        throw std::invalid_argument("locked joint '" + lock.joint + "': no grasp state named '" +
                                    name + "' (the rules leave " + names + ")");
      }
  }
}

TransitionIndex Factory::addTransition(std::string name, TransitionKind kind, StateIndex from,
                                       StateIndex to, StateIndex containing, ConstraintSet param,
                                       double weight, bool isShort) {
  Transition t;
  t.name = std::move(name);
  t.kind = kind;
  t.from = from;
  t.to = to;
  t.containingState = containing;
  t.parametrization = std::move(param);
  t.pathConstraints = ConstraintSet::merged(states_[containing].constraints, t.parametrization);
  t.targetConstraints = ConstraintSet::merged(states_[to].constraints, t.pathConstraints);
  t.weight = weightFor(t.name, weight);
  t.isShort = isShort;
  transitions_.push_back(std::move(t));
  return static_cast<TransitionIndex>(transitions_.size() - 1);
}

void Factory::addGraspTransitions(StateIndex s, StateIndex t, int g, int h) {
  const ObjectInfo* object = objectOfHandle(h);
  const bool placedInS = object && object->placeable && !held(states_[s].assignment, object->part);
  const std::string sShort = shortName(s), tShort = shortName(t);
  const std::string label = graspLabel(g, h);

  // Links between consecutive chain nodes, used in both directions.
  struct Link {
    StateIndex fwdIn, revIn;
    ConstraintSet fwdParam, revParam;
    bool isShort;
  };
  std::vector<StateIndex> nodes{s};
  std::vector<Link> links;
  const ConstraintSet paramS = states_[s].parametrization;
  const ConstraintSet paramT = states_[t].parametrization;
  auto addWaypoint = [&](WaypointKind kind, const ConstraintSet& constraints,
                         const ConstraintSet& param) {
    State w;
    w.name = std::string(toString(kind)) + " " + label + " | " + sShort;
    w.assignment = states_[s].assignment;
    w.waypoint = kind;
    w.waypointGrasp = {g, h};
    w.base = s;
    w.grasped = t;
    w.constraints = constraints;
    w.parametrization = param;
    states_.push_back(std::move(w));
    return static_cast<StateIndex>(states_.size() - 1);
  };
  if (!options_.waypoints) {
    nodes.push_back(t);
    if (placedInS)
      links.push_back({s, t, paramS, paramT, false});
    else
      links.push_back({s, s, paramS, paramS, false});
  } else {
    const StateIndex pre =
        addWaypoint(WaypointKind::Pregrasp,
                    ConstraintSet::merged(states_[s].constraints, pregraspSet(g, h)), paramS);
    nodes.push_back(pre);
    links.push_back({s, s, paramS, paramS, false});
    if (!placedInS) {
      nodes.push_back(t);
      links.push_back({s, s, paramS, paramS, true});  // approach / retreat, object fixed
    } else {
      const StateIndex gwp =
          addWaypoint(WaypointKind::GraspWhilePlaced,
                      ConstraintSet::merged(states_[s].constraints, graspSet(g, h)), paramS);
      nodes.push_back(gwp);
      links.push_back({s, s, paramS, paramS, true});  // approach / retreat, object placed
      // The lift needs a gripper that moves away from the supports: one on a robot, or on an
      // object held in T (a magnet on a placed object holds its object where it stands).
      const int gp = gripperPart_[g];
      const bool gripperMoves = model_.parts[gp].kind == PartKind::Robot ||
                                (objects_.count(gp) && held(states_[t].assignment, gp));
      if (gripperMoves && !object->preplacement.implicitConstraints.empty()) {
        const StateIndex pp = addWaypoint(
            WaypointKind::Preplace,
            ConstraintSet::merged(states_[t].constraints, object->preplacement), paramT);
        nodes.push_back(pp);
        // Lift / lower along the support normal: the placement parameter stays constant.
        const ConstraintSet lift = ConstraintSet::merged(paramT, object->placementComplement);
        links.push_back({t, t, lift, lift, true});
      }
      nodes.push_back(t);
      links.push_back({t, t, paramT, paramT, false});
    }
  }

  const int n = static_cast<int>(links.size());
  // Forward (grasp) chain.
  WaypointChain fwd;
  fwd.name = label + " | " + sShort;
  fwd.kind = TransitionKind::Grasp;
  fwd.grasp = {g, h};
  fwd.from = s;
  fwd.to = t;
  fwd.states = nodes;
  fwd.weight = weightFor(fwd.name, options_.graspWeight);
  const ChainIndex fwdIndex = static_cast<ChainIndex>(chains_.size());
  for (int k = 0; k < n; ++k) {
    const std::string name =
        n == 1 ? fwd.name : fwd.name + " #" + std::to_string(k) + std::to_string(k + 1);
    const TransitionIndex e =
        addTransition(name, TransitionKind::Grasp, nodes[k], nodes[k + 1], links[k].fwdIn,
                      links[k].fwdParam, k == 0 ? fwd.weight : 1.0, links[k].isShort);
    transitions_[e].chain = fwdIndex;
    transitions_[e].chainStep = k;
    fwd.edges.push_back(e);
  }
  chains_.push_back(fwd);

  // Reverse (release) chain, nodes numbered as in the forward chain.
  WaypointChain rev;
  rev.name = releaseLabel(g, h) + " | " + tShort;
  rev.kind = TransitionKind::Release;
  rev.grasp = {g, h};
  rev.from = t;
  rev.to = s;
  rev.states.assign(nodes.rbegin(), nodes.rend());
  rev.weight = weightFor(rev.name, options_.graspWeight);
  const ChainIndex revIndex = static_cast<ChainIndex>(chains_.size());
  for (int k = n - 1; k >= 0; --k) {
    const std::string name =
        n == 1 ? rev.name : rev.name + " #" + std::to_string(k + 1) + std::to_string(k);
    const TransitionIndex e =
        addTransition(name, TransitionKind::Release, nodes[k + 1], nodes[k], links[k].revIn,
                      links[k].revParam, k == n - 1 ? rev.weight : 1.0, links[k].isShort);
    transitions_[e].chain = revIndex;
    transitions_[e].chainStep = n - 1 - k;
    rev.edges.push_back(e);
  }
  chains_.push_back(rev);

  if (!options_.levelSets) return;
  // Grasp level set: the new grasp's parameter is chosen among reached grasp leaves.
  const ConstraintSet& gc = graspComplementSet(g, h);
  if (!gc.implicitConstraints.empty()) {
    const TransitionIndex e = addTransition(fwd.name + " | ls", TransitionKind::Grasp, s, t, s,
                                            paramS, options_.levelSetWeight, false);
    transitions_[e].levelSet = LevelSet{paramS, gc, graspSet(g, h)};
    transitions_[e].realizedBy = fwdIndex;
  }
  // Release level set: the placement is chosen among reached placement leaves.
  if (placedInS) {
    const TransitionIndex e = addTransition(rev.name + " | ls", TransitionKind::Release, t, s, t,
                                            paramT, options_.levelSetWeight, false);
    transitions_[e].levelSet = LevelSet{paramT, object->placementComplement, object->placement};
    transitions_[e].realizedBy = revIndex;
  }
}

std::shared_ptr<const Graph> Factory::build() {
  for (const ImplicitPtr& c : options_.commonConstraints.implicitConstraints)
    if (c->hasParameter())
      throw std::invalid_argument("common constraint '" + c->name() +
                                  "' has Equality rows: a constraint of every state needs a "
                                  "fixed target (EqualToZero or an inequality)");
  if (!options_.commonConstraints.explicitConstraints.empty())
    throw std::invalid_argument("common constraint '" +
                                options_.commonConstraints.explicitConstraints.front()->name() +
                                "' is explicit; give its implicit form");
  if (!(options_.preplacementDistance >= 0.0) || !std::isfinite(options_.preplacementDistance))
    throw std::invalid_argument("preplacement distance " +
                                std::to_string(options_.preplacementDistance) +
                                " (must be finite and >= 0)");
  checkPreplacementDistances(model_, options_.preplacementDistances);
  analyseParts();
  enumerate();
  // Grasp states.
  for (const auto& a : assignments_) {
    State s;
    std::string name;
    for (int g = 0; g < static_cast<int>(a.size()); ++g) {
      if (a[g] < 0) continue;
      if (!name.empty()) name += ", ";
      name += model_.grippers[g].name + " grasps " + model_.handles[a[g]].name;
    }
    s.name = name.empty() ? "free" : name;
    s.assignment = a;
    const ConstraintSet locks = jointLocks(s.name);
    s.constraints = ConstraintSet::merged(stateConstraints(a), locks);
    s.constraints.merge(options_.commonConstraints);
    s.parametrization = ConstraintSet::merged(stateParametrization(a), locks);
    stateOfAssignment_[a] = static_cast<StateIndex>(states_.size());
    states_.push_back(std::move(s));
  }
  const int nGraspStates = static_cast<int>(states_.size());
  checkJointLocks();
  // Loops.
  for (StateIndex s = 0; s < nGraspStates; ++s) {
    const bool transfer = states_[s].numberOfGrasps() > 0;
    addTransition("loop | " + shortName(s),
                  transfer ? TransitionKind::Transfer : TransitionKind::Transit, s, s, s,
                  states_[s].parametrization, options_.loopWeight, false);
  }
  // Grasps and releases: S -> S + (g, h).
  for (StateIndex s = 0; s < nGraspStates; ++s) {
    const std::vector<int> a = states_[s].assignment;
    for (int g = 0; g < static_cast<int>(a.size()); ++g) {
      if (a[g] >= 0) continue;
      for (int h = 0; h < static_cast<int>(model_.handles.size()); ++h) {
        std::vector<int> b = a;
        b[g] = h;
        auto it = stateOfAssignment_.find(b);
        if (it == stateOfAssignment_.end()) continue;
        addGraspTransitions(s, it->second, g, h);
      }
    }
  }
  for (const auto& [name, w] : options_.weights)
    if (!used_.count(name))
      throw std::invalid_argument("graph weight for '" + name +
                                  "': no transition or chain has this name");
  return std::make_shared<const Graph>(modelPtr_, std::move(states_), std::move(transitions_),
                                       std::move(chains_), std::move(warnings_),
                                       options_.projection);
}

}  // namespace

bool graspAllowed(const GraphOptions& options, const std::string& gripper,
                  const std::string& handle) {
  return RuleMatcher(options.rules).allows(gripper, handle) && listAllows(options, gripper, handle);
}

std::shared_ptr<const Graph> buildGraph(std::shared_ptr<const Model> model,
                                        const GraphOptions& options) {
  if (!model) throw std::invalid_argument("buildGraph: null model");
  Factory factory(std::move(model), options);
  return factory.build();
}

}  // namespace afford
