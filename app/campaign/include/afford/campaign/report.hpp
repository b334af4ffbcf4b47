/// @file report.hpp
/// `afford campaign report`: Afford's own plots of a campaign's finished results, as SVG —
/// success over time per planner configuration (the fraction of a problem's runs solved within
/// t seconds), the distribution of solve times (box plots with every run shown), and per
/// transition of the constraint graph the share of extension tries that failed, per
/// configuration (a heat map, one per problem).
///
/// Thread safety: reentrant.
#pragma once

#include <filesystem>
#include <vector>

#include "afford/campaign/result.hpp"

namespace afford::campaign {

/// Writes `success-over-time.svg`, `time-distribution.svg` and `transition-failures.svg` into
/// `folder` (created) and returns their paths. Results of problems not in `campaign` are
/// ignored. Throws std::runtime_error naming a file that cannot be written.
std::vector<std::filesystem::path> writeReport(const Campaign& campaign,
                                               const std::vector<TaskResult>& finished,
                                               const std::filesystem::path& folder);

}  // namespace afford::campaign
