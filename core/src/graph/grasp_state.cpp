#include "afford/graph/grasp_state.hpp"

#include <stdexcept>

namespace afford {

namespace {

int indexByName(const auto& annotations, const std::string& name, const char* what) {
  for (std::size_t k = 0; k < annotations.size(); ++k)
    if (annotations[k].name == name) return static_cast<int>(k);
  std::string names;
  for (const auto& a : annotations) names += (names.empty() ? "" : ", ") + a.name;
  throw std::invalid_argument(std::string("no ") + what + " named '" + name + "' in the cell (" +
                              what + "s: " + (names.empty() ? std::string("none") : names) + ")");
}

}  // namespace

StateIndex graspStateOf(const Graph& graph, const std::vector<HeldHandle>& grasps) {
  const Model& model = graph.model();
  std::vector<int> assignment(model.grippers.size(), -1);
  std::vector<char> handleUsed(model.handles.size(), 0);
  for (const HeldHandle& g : grasps) {
    const int gi = indexByName(model.grippers, g.gripper, "gripper");
    const int hi = indexByName(model.handles, g.handle, "handle");
    if (assignment[gi] >= 0)
      throw std::invalid_argument("gripper '" + g.gripper + "' is given two handles ('" +
                                  model.handles[assignment[gi]].name + "' and '" + g.handle +
                                  "'); a gripper holds one handle");
    if (handleUsed[hi])
      throw std::invalid_argument("handle '" + g.handle + "' is held by two grippers");
    assignment[gi] = hi;
    handleUsed[hi] = 1;
  }
  std::string states;
  for (StateIndex s = 0; s < static_cast<StateIndex>(graph.states().size()); ++s) {
    const State& state = graph.state(s);
    if (state.isWaypoint()) continue;
    if (state.assignment == assignment) return s;
    states += (states.empty() ? "'" : ", '") + state.name + "'";
  }
  throw std::invalid_argument("the graph's rules leave no state where " + describeGrasps(grasps) +
                              "; the states are " + states + " (change the rules or the grasps)");
}

std::vector<HeldHandle> graspsOf(const Graph& graph, StateIndex state) {
  const Model& model = graph.model();
  std::vector<HeldHandle> out;
  const std::vector<int>& a = graph.state(state).assignment;
  for (std::size_t g = 0; g < a.size(); ++g)
    if (a[g] >= 0) out.push_back({model.grippers[g].name, model.handles[a[g]].name});
  return out;
}

std::string describeGrasps(const std::vector<HeldHandle>& grasps) {
  if (grasps.empty()) return "nothing is held";
  std::string out;
  for (const HeldHandle& g : grasps)
    out += (out.empty() ? "" : ", ") + g.gripper + " holds " + g.handle;
  return out;
}

}  // namespace afford
