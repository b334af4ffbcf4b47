#include "afford/campaign/report.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "afford/campaign/svg.hpp"

namespace afford::campaign {
namespace fs = std::filesystem;

namespace {

// The results of one problem, grouped by configuration in order of first appearance.
struct ProblemResults {
  std::string problem;
  std::vector<std::string> configurations;
  std::map<std::string, std::vector<const TaskResult*>> runs;
};

std::vector<ProblemResults> group(const Campaign& c, const std::vector<TaskResult>& finished) {
  std::vector<ProblemResults> out;
  for (const ProblemSpec& p : c.problems) {
    ProblemResults g;
    g.problem = p.name;
    for (const TaskResult& r : finished) {
      if (r.problem != p.name) continue;
      auto [it, fresh] = g.runs.try_emplace(r.configuration);
      if (fresh) g.configurations.push_back(r.configuration);
      it->second.push_back(&r);
    }
    if (!g.configurations.empty()) out.push_back(std::move(g));
  }
  return out;
}

std::vector<std::string> allConfigurations(const std::vector<ProblemResults>& groups) {
  std::vector<std::string> names;
  for (const ProblemResults& g : groups)
    for (const std::string& n : g.configurations)
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  return names;
}

constexpr double kPanelWidth = 360, kPanelHeight = 220, kMarginLeft = 70, kMarginTop = 60,
                 kGapX = 80, kGapY = 90;

// Panel (x0, y0) of problem i in a grid of `columns`.
std::pair<double, double> panelOrigin(std::size_t i, std::size_t columns) {
  return {kMarginLeft + static_cast<double>(i % columns) * (kPanelWidth + kGapX),
          kMarginTop + static_cast<double>(i / columns) * (kPanelHeight + kGapY)};
}

// A page of one panel per problem, `columns` wide, with room for a legend of `entries` lines on
// the right.
SvgDocument panelPage(std::size_t panels, std::size_t columns, std::size_t entries) {
  const std::size_t rows = (panels + columns - 1) / columns;
  const double width = kMarginLeft + static_cast<double>(columns) * (kPanelWidth + kGapX) + 160;
  const double height = kMarginTop + static_cast<double>(rows) * (kPanelHeight + kGapY);
  return SvgDocument(width, std::max(height, 100.0 + 16.0 * static_cast<double>(entries)));
}

void axes(SvgDocument& svg, double x0, double y0, const std::string& title, double xMax,
          const std::string& xLabel, double yMax, const std::string& yLabel, const char* yFormat) {
  svg.text(x0 + kPanelWidth / 2, y0 - 10, title, 13);
  svg.line(x0, y0 + kPanelHeight, x0 + kPanelWidth, y0 + kPanelHeight, "#000000");
  svg.line(x0, y0, x0, y0 + kPanelHeight, "#000000");
  for (int k = 0; k <= 4; ++k) {
    const double fx = k / 4.0;
    const double x = x0 + fx * kPanelWidth, y = y0 + kPanelHeight - fx * kPanelHeight;
    if (xMax > 0) {  // a box plot's x axis is its configurations, not a scale
      svg.line(x, y0 + kPanelHeight, x, y0 + kPanelHeight + 4, "#000000");
      svg.text(x, y0 + kPanelHeight + 16, formatNumber("%.3g", fx * xMax), 10);
    }
    svg.line(x0 - 4, y, x0, y, "#000000");
    if (k > 0) svg.line(x0, y, x0 + kPanelWidth, y, "#dddddd", 0.5);
    svg.text(x0 - 7, y + 3, formatNumber(yFormat, fx * yMax), 10, "end");
  }
  svg.text(x0 + kPanelWidth / 2, y0 + kPanelHeight + 32, xLabel, 11);
  svg.text(x0 - 45, y0 + kPanelHeight / 2, yLabel, 11, "middle", -90.0);
}

void legend(SvgDocument& svg, const std::vector<std::string>& names, double x, double y) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double yi = y + static_cast<double>(i) * 16;
    svg.line(x, yi - 4, x + 18, yi - 4, paletteColour(i), 3);
    svg.text(x + 24, yi, names[i], 11, "start");
  }
}

fs::path successOverTime(const Campaign& c, const std::vector<ProblemResults>& groups,
                         const fs::path& folder) {
  const std::vector<std::string> names = allConfigurations(groups);
  const std::size_t columns = std::min<std::size_t>(3, groups.size());
  SvgDocument svg = panelPage(groups.size(), columns, names.size());
  const double width = svg.width();
  svg.text(width / 2, 24, "Campaign '" + c.name + "': share of runs solved within t", 15);
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const auto origin = panelOrigin(i, columns);
    const double x0 = origin.first, y0 = origin.second;
    axes(svg, x0, y0, groups[i].problem, c.timeLimit, "planning time t (s)", 1.0, "solved", "%.2f");
    for (const std::string& name : groups[i].configurations) {
      const auto& runs = groups[i].runs.at(name);
      std::vector<double> times;
      for (const TaskResult* r : runs)
        if (r->outcome == Outcome::Solved) times.push_back(r->planningTime);
      std::sort(times.begin(), times.end());
      const auto px = [&](double t) { return x0 + std::min(t / c.timeLimit, 1.0) * kPanelWidth; };
      const auto py = [&](double share) { return y0 + kPanelHeight - share * kPanelHeight; };
      std::vector<std::pair<double, double>> points = {{px(0), py(0)}};
      for (std::size_t k = 0; k < times.size(); ++k) {
        points.emplace_back(px(times[k]), py(double(k) / runs.size()));
        points.emplace_back(px(times[k]), py(double(k + 1) / runs.size()));
      }
      points.emplace_back(px(c.timeLimit), py(double(times.size()) / runs.size()));
      const auto colour = std::find(names.begin(), names.end(), name) - names.begin();
      svg.polyline(points, paletteColour(static_cast<std::size_t>(colour)), 2);
    }
  }
  legend(svg, names, width - 150, kMarginTop + 10);
  const fs::path path = folder / "success-over-time.svg";
  svg.save(path.string());
  return path;
}

fs::path timeDistribution(const Campaign& c, const std::vector<ProblemResults>& groups,
                          const fs::path& folder) {
  const std::vector<std::string> names = allConfigurations(groups);
  const std::size_t columns = std::min<std::size_t>(3, groups.size());
  SvgDocument svg = panelPage(groups.size(), columns, names.size());
  const double width = svg.width();
  svg.text(width / 2, 24,
           "Campaign '" + c.name + "': planning time of solved runs (box: quartiles, line: median)",
           15);
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const auto origin = panelOrigin(i, columns);
    const double x0 = origin.first, y0 = origin.second;
    double tMax = 0.0;
    for (const auto& [name, runs] : groups[i].runs)
      for (const TaskResult* r : runs)
        if (r->outcome == Outcome::Solved) tMax = std::max(tMax, r->planningTime);
    tMax = tMax > 0 ? tMax * 1.1 : c.timeLimit;
    axes(svg, x0, y0, groups[i].problem, 0.0, "", tMax, "planning time (s)", "%.3g");
    const std::size_t n = groups[i].configurations.size();
    const double slot = kPanelWidth / static_cast<double>(n);
    const auto py = [&](double t) { return y0 + kPanelHeight - t / tMax * kPanelHeight; };
    for (std::size_t k = 0; k < n; ++k) {
      const std::string& name = groups[i].configurations[k];
      const auto& runs = groups[i].runs.at(name);
      std::vector<double> times;
      for (const TaskResult* r : runs)
        if (r->outcome == Outcome::Solved) times.push_back(r->planningTime);
      std::sort(times.begin(), times.end());
      const auto colourIndex =
          static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
      const std::string colour = paletteColour(colourIndex);
      const double cx = x0 + (k + 0.5) * slot;
      svg.text(cx, y0 + kPanelHeight + 16,
               std::to_string(times.size()) + "/" + std::to_string(runs.size()) + " solved", 10);
      if (times.empty()) continue;
      const auto quantile = [&](double q) {
        const double pos = q * static_cast<double>(times.size() - 1);
        const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
        const std::size_t hi = std::min(lo + 1, times.size() - 1);
        return times[lo] + (times[hi] - times[lo]) * (pos - static_cast<double>(lo));
      };
      const double boxWidth = std::min(50.0, slot * 0.5);
      const double q1 = quantile(0.25), q2 = quantile(0.5), q3 = quantile(0.75);
      svg.line(cx, py(times.front()), cx, py(times.back()), colour, 1);
      svg.rect(cx - boxWidth / 2, py(q3), boxWidth, std::max(1.0, py(q1) - py(q3)), "#ffffff",
               colour);
      svg.line(cx - boxWidth / 2, py(q2), cx + boxWidth / 2, py(q2), colour, 2.5);
      // Every run as a dot beside the box, spread sideways by rank so equal times stay visible.
      for (std::size_t m = 0; m < times.size(); ++m)
        svg.circle(cx + boxWidth / 2 + 6 + static_cast<double>(m % 5) * 3, py(times[m]), 2, colour,
                   0.6);
    }
  }
  legend(svg, names, width - 150, kMarginTop + 10);
  const fs::path path = folder / "time-distribution.svg";
  svg.save(path.string());
  return path;
}

fs::path transitionFailures(const Campaign& c, const std::vector<ProblemResults>& groups,
                            const fs::path& folder) {
  constexpr double kCellWidth = 110, kCellHeight = 24, kLabelWidth = 260, kGap = 70;
  // Layout: one heat map per problem, stacked vertically.
  std::vector<std::vector<std::string>> transitions(groups.size());
  double height = 60;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    for (const auto& [name, runs] : groups[i].runs)
      for (const TaskResult* r : runs)
        for (const TransitionStatistics& t : r->statistics.transitions)
          if (std::find(transitions[i].begin(), transitions[i].end(), t.name) ==
              transitions[i].end())
            transitions[i].push_back(t.name);
    height += kGap + std::max<std::size_t>(1, transitions[i].size()) * kCellHeight + 40;
  }
  std::size_t maxColumns = 1;
  for (const ProblemResults& g : groups) maxColumns = std::max(maxColumns, g.configurations.size());
  const double width = kLabelWidth + maxColumns * kCellWidth + 40;
  SvgDocument svg(width, height);
  svg.text(width / 2, 24,
           "Campaign '" + c.name + "': failed share of extension tries per transition", 15);
  double y = 60 + kGap;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const ProblemResults& g = groups[i];
    svg.text(kLabelWidth, y - 34, g.problem, 13, "start");
    for (std::size_t k = 0; k < g.configurations.size(); ++k)
      svg.text(kLabelWidth + (k + 0.5) * kCellWidth, y - 8, g.configurations[k], 10);
    if (transitions[i].empty())
      svg.text(kLabelWidth, y + 16, "no transition statistics recorded", 11, "start");
    for (std::size_t row = 0; row < transitions[i].size(); ++row) {
      const std::string& name = transitions[i][row];
      const double ry = y + static_cast<double>(row) * kCellHeight;
      svg.text(kLabelWidth - 8, ry + kCellHeight / 2 + 4, name, 10, "end");
      for (std::size_t k = 0; k < g.configurations.size(); ++k) {
        std::int64_t tries = 0, successes = 0;
        for (const TaskResult* r : g.runs.at(g.configurations[k]))
          for (const TransitionStatistics& t : r->statistics.transitions)
            if (t.name == name) tries += t.tries, successes += t.successes;
        const double x = kLabelWidth + static_cast<double>(k) * kCellWidth;
        if (tries == 0) {
          svg.rect(x, ry, kCellWidth, kCellHeight, "#eeeeee");
          svg.text(x + kCellWidth / 2, ry + kCellHeight / 2 + 4, "no tries", 10);
          continue;
        }
        const double failed = 1.0 - double(successes) / double(tries);
        svg.rect(x, ry, kCellWidth, kCellHeight, redRamp(failed));
        svg.text(x + kCellWidth / 2, ry + kCellHeight / 2 + 4,
                 formatNumber("%.2f", failed) + " of " + std::to_string(tries), 10, "middle", 0.0,
                 failed > 0.6 ? "#ffffff" : "#000000");
      }
    }
    y += std::max<std::size_t>(1, transitions[i].size()) * kCellHeight + 40 + kGap;
  }
  const fs::path path = folder / "transition-failures.svg";
  svg.save(path.string());
  return path;
}

}  // namespace

std::vector<fs::path> writeReport(const Campaign& c, const std::vector<TaskResult>& finished,
                                  const fs::path& folder) {
  const std::vector<ProblemResults> groups = group(c, finished);
  if (groups.empty())
    throw std::invalid_argument("campaign '" + c.name +
                                "' has no finished result to plot; run it first");
  fs::create_directories(folder);
  return {successOverTime(c, groups, folder), timeDistribution(c, groups, folder),
          transitionFailures(c, groups, folder)};
}

}  // namespace afford::campaign
