#include "graph_search_settings.hpp"

namespace afford::graph_search {

const ParameterBindings<Settings>& settingsBindings() {
  static const ParameterBindings<Settings> bindings = [] {
    using S = Settings;
    ParameterBindings<S> b;
    b.integer(&S::maxSequenceLength, "max_sequence_length", {1, 1000},
              "most transitions in a candidate state sequence (waypoint states counted)")
        .boolean(&S::levelSets, "level_sets",
                 "also use level-set transitions as sequence edges (the waypoint solve chooses "
                 "their target leaf); off: grasps and releases go through their waypoint chains, "
                 "whose waypoint solve chooses every intermediate leaf as well")
        .real(&S::failurePenalty, "failure_penalty", {0.0, 1e6},
              "cost added to a transition each time a leg along it fails (one hop costs 1)")
        .real(&S::sequencePenalty, "sequence_penalty", {0.0, 1e6},
              "cost added to a sequence each time it is tried without a solution: the next "
              "sequence is the cheapest of the untried one and those tried (one hop costs 1)")
        .integer(&S::maxTransitionFailures, "max_transition_failures", {0, 1000000},
                 "leg failures after which a transition is left out of later sequences (0: "
                 "never)")
        .integer(&S::waypointSolutions, "waypoint_solutions", {1, 1000},
                 "waypoint solutions whose legs are planned per visit of a sequence")
        .integer(&S::restarts, "restarts", {1, 100000},
                 "initial guesses of the stacked Newton solve per waypoint solution and visit")
        .integer(&S::newtonIterations, "newton_iterations", {1, 100000},
                 "iteration cap of one stacked Newton solve")
        .integer(&S::legIterations, "leg_iterations", {1, 1e9},
                 "bidirectional RRT iterations per leg before the leg counts as failed")
        .real(&S::range, "range", {1e-3, 100.0},
              "largest Lie-group distance of one leg extension before projection")
        .choice(&S::restingObjects, "resting_objects",
                {{"locked", RestingObjects::Locked}, {"constrained", RestingObjects::Constrained}},
                "objects resting on a fixed support along legs: locked at their pose (six fewer "
                "unknowns each) or kept by their placement and complement constraints")
        .choice(&S::validation, "validation",
                {{"progressive", ValidationMethod::Progressive},
                 {"dichotomy", ValidationMethod::Dichotomy},
                 {"discretized", ValidationMethod::Discretized}},
                "path validation method (validation.hpp)")
        .integer(&S::hessianSamples, "hessian_samples", {0, 10000},
                 "samples of the per-transition Hessian bound estimate (0: use hessian_bound)")
        .real(&S::hessianBound, "hessian_bound", {1e-6, 1e9},
              "M of the continuity radius when not estimated")
        .real(&S::tolerance, "tolerance", {1e-7, 1.0}, "continuous validation tolerance (m)");
    return b;
  }();
  return bindings;
}

}  // namespace afford::graph_search
