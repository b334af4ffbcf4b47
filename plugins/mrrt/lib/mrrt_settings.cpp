#include "mrrt_settings.hpp"

namespace afford::mrrt {

const ParameterBindings<Settings>& settingsBindings() {
  static const ParameterBindings<Settings> bindings = [] {
    using S = Settings;
    ParameterBindings<S> b;
    b.real(&S::range, "range", {1e-3, 100.0},
           "largest Lie-group distance from q_near towards q_rand before projection")
        .real(&S::goalBias, "goal_bias", {0.0, 1.0},
              "probability to take q_rand from a node of another connected component")
        .integer(&S::maxNodes, "max_nodes", {2.0, 1e7},
                 "roadmap size at which the planner stops growing (status IterationLimit)")
        .boolean(&S::leafTracking, "leaf_tracking",
                 "use level-set transitions towards leaves reached by other components "
                 "(crossed foliation)")
        // Why 1 by default: docs/benchmarks.md (level_set_probability on swap).
        .real(&S::levelSetProbability, "level_set_probability", {0.0, 1.0},
              "when leaf_tracking is on and q_near's state has level-set transitions, "
              "probability to first try one towards another component's leaf (a normal "
              "extension follows when it fails)")
        .boolean(&S::followLevelSets, "follow_level_sets",
                 "with waypoints = chain, a level-set extension that ends in a waypoint of the "
                 "chain realizing the same grasp or release goes on along that chain's next "
                 "edges in the same iteration")
        .real(&S::leafFirst, "leaf_first", {0.0, 1.0},
              "probability that q_near is the nearest node of a leaf drawn uniformly among the "
              "component's leaves, instead of the component's nearest node: spreads "
              "extensions over the leaves (e_distri) rather than over space")
        .real(&S::goalLeafBias, "goal_leaf_bias", {0.0, 1.0},
              "probability that the start component extends from a leaf whose nodes agree with "
              "a goal configuration on k objects placed where the goal has them (k drawn among "
              "the levels reached, weight 2^k), its level-set targets being the goal's "
              "placements: builds sequences of exact placements (stack)")
        .choice(&S::waypoints, "waypoints",
                {{"chain", Waypoints::Chain}, {"edge", Waypoints::Edge}},
                "chain: a selected waypoint chain is expanded edge by edge in one iteration; "
                "edge: one edge per iteration (later edges from waypoint nodes)")
        .choice(&S::restingObjects, "resting_objects",
                {{"locked", RestingObjects::Locked}, {"constrained", RestingObjects::Constrained}},
                "objects resting on a fixed support along motions and connections: locked at "
                "their pose (explicit, six fewer unknowns each) or kept by their placement and "
                "complement constraints (the graph's form; slower, same solutions). Extension "
                "targets always use the graph's form")
        .choice(&S::projector, "projector",
                {{"progressive", Projector::Progressive}, {"dichotomy", Projector::Dichotomy}},
                "continuous path projector along the transition's path constraints")
        .choice(&S::validation, "validation",
                {{"progressive", ValidationMethod::Progressive},
                 {"dichotomy", ValidationMethod::Dichotomy},
                 {"discretized", ValidationMethod::Discretized}},
                "path validation method (validation.hpp)")
        .integer(&S::connectAttempts, "connect_attempts", {0, 1000},
                 "per new node and other component: closest compatible nodes tried")
        .integer(&S::goalConfigurations, "goal_configurations", {1, 100},
                 "goal configurations generated from goalJointValues (one more is generated "
                 "lazily every goal_period iterations while unsolved)")
        .integer(&S::goalPeriod, "goal_period", {1, 1e9},
                 "iterations between lazily generated goal configurations")
        .integer(&S::hessianSamples, "hessian_samples", {0, 10000},
                 "samples of the per-transition Hessian bound estimate (0: use hessian_bound "
                 "for every transition)")
        .real(&S::hessianBound, "hessian_bound", {1e-6, 1e9},
              "M of the continuity radius when not estimated")
        .real(&S::tolerance, "tolerance", {1e-7, 1.0}, "continuous validation tolerance (m)");
    return b;
  }();
  return bindings;
}

}  // namespace afford::mrrt
