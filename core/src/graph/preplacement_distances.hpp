// The distance each contact of an object gets from GraphOptions::preplacementDistances.
#pragma once

#include <string>
#include <vector>

#include "afford/graph/factory.hpp"

namespace afford::graph_detail {

/// The distance of each of `contacts` (prefixed contacts of object part `part`): its contact's
/// statement, else its object's, else `options.preplacementDistance`.
std::vector<double> preplacementDistancesOf(const Model& model, const GraphOptions& options,
                                            int part, const std::vector<std::string>& contacts);

}  // namespace afford::graph_detail
