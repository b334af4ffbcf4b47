#include "afford/graph/export.hpp"

#include <sstream>

namespace afford {

namespace {

/// A DOT double-quoted string: quotes and backslashes escaped; newlines as \n (centred lines).
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
  return out + "\"";
}

std::string joined(const std::vector<std::string>& items, const std::string& sep) {
  if (items.empty()) return "(none)";
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

std::string formatWeight(double w) {
  std::ostringstream os;
  os << w;
  return os.str();
}

void listConstraints(std::ostringstream& os, const char* title, const ConstraintSet& set) {
  const auto names = constraintNames(set);
  os << "    " << title << ":" << (names.empty() ? " (none)" : "") << "\n";
  for (const auto& n : names) os << "      - " << n << "\n";
}

}  // namespace

std::string toDot(const Graph& graph) {
  std::ostringstream os;
  os << "digraph \"constraint graph\" {\n";
  os << "  graph [rankdir=LR];\n";
  os << "  node [fontsize=10];\n  edge [fontsize=8];\n";
  for (StateIndex i = 0; i < static_cast<int>(graph.states().size()); ++i) {
    const State& s = graph.state(i);
    const std::string tooltip = "constraints:\n" + joined(constraintNames(s.constraints), "\n");
    os << "  s" << i << " [label=" << quoted(s.name) << ", tooltip=" << quoted(tooltip);
    if (s.isWaypoint())
      os << ", shape=ellipse, style=dashed, color=gray40";
    else
      os << ", shape=box, style=rounded";
    os << "];\n";
  }
  for (const Transition& t : graph.transitions()) {
    const std::string tooltip =
        "parametrization:\n" + joined(constraintNames(t.parametrization), "\n");
    os << "  s" << t.from << " -> s" << t.to
       << " [label=" << quoted(t.name + "\nw=" + formatWeight(t.weight))
       << ", tooltip=" << quoted(tooltip);
    if (t.isLevelSet())
      os << ", style=bold, color=blue";
    else if (t.isShort)
      os << ", style=dashed";
    os << "];\n";
  }
  os << "}\n";
  return os.str();
}

std::string summary(const Graph& graph) {
  std::ostringstream os;
  os << "constraint graph: " << graph.states().size() << " states (" << graph.numberOfGraspStates()
     << " grasp states), " << graph.transitions().size() << " transitions, "
     << graph.chains().size() << " waypoint chains\n";
  for (const auto& w : graph.warnings()) os << "warning: " << w << "\n";
  os << "states (in priority order):\n";
  for (StateIndex i : graph.priorityOrder()) {
    const State& s = graph.state(i);
    os << "  [" << i << "] " << s.name;
    if (s.isWaypoint()) os << " (waypoint: " << toString(s.waypoint) << ")";
    os << "\n";
    listConstraints(os, "constraints", s.constraints);
    listConstraints(os, "parametrization", s.parametrization);
  }
  os << "transitions:\n";
  for (TransitionIndex i = 0; i < static_cast<int>(graph.transitions().size()); ++i) {
    const Transition& t = graph.transition(i);
    os << "  [" << i << "] " << t.name << " (" << toString(t.kind)
       << (t.isLevelSet() ? ", level set" : "") << (t.isShort ? ", short" : "")
       << "): " << graph.state(t.from).name << " -> " << graph.state(t.to).name << ", in "
       << graph.state(t.containingState).name << ", weight " << formatWeight(t.weight) << "\n";
    listConstraints(os, "parametrization", t.parametrization);
    if (t.levelSet) {
      listConstraints(os, "target leaf", t.levelSet->targetLeaf);
      listConstraints(os, "leaf condition", t.levelSet->condition);
    }
  }
  os << "waypoint chains:\n";
  for (const WaypointChain& c : graph.chains()) {
    os << "  " << c.name << " (" << toString(c.kind) << ", weight " << formatWeight(c.weight)
       << "):";
    for (TransitionIndex e : c.edges) os << " [" << e << "]";
    os << "\n";
  }
  return os.str();
}

}  // namespace afford
