// The campaign file reader: YAML through the scene file's YamlReader, so mistakes are reported
// the same way (file:line: key.path: what is wrong, the closest valid key).
#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "afford/campaign/campaign.hpp"
#include "afford/cell/examples.hpp"
#include "afford/io/yaml_reader.hpp"
#include "afford/storage/sha256.hpp"

namespace afford::campaign {
namespace fs = std::filesystem;
using YAML::Node;

const char* toString(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::Example:
      return "example";
    case ProblemKind::Project:
      return "project";
    case ProblemKind::Scene:
      return "scene";
  }
  return "?";
}

namespace {

// More seeds than any campaign runs; guards against a typo expanding into billions of tasks.
constexpr std::uint64_t kMaxSeeds = 10'000'000;

class CampaignReader : YamlReader {
 public:
  CampaignReader(std::string file, fs::path base) : YamlReader(std::move(file)), base_(base) {}

  Campaign run(const Node& root) {
    if (!root.IsMap())
      fail(root, "",
           "the campaign file holds " + describeYaml(root) + ", expected a map with the keys " +
               joined(kTopKeys));
    checkKeys(root, "", kTopKeys);
    Campaign c;
    const std::string stem = fs::path(file()).stem().string();
    c.name = stem.empty() ? "campaign" : stem;
    if (const Node n = root["name"]) c.name = name(n, "name");
    c.resultsDir = fs::weakly_canonical(base_ / ((stem.empty() ? c.name : stem) + ".results"));
    if (const Node n = root["results"])
      c.resultsDir = fs::weakly_canonical(base_ / text(n, "results"));

    const Node problems = root["problems"];
    if (!problems) fail(root, "", "no 'problems'; list the examples, projects or scenes to solve");
    requireList(problems, "problems", "a list of problems ('- example: NAME')");
    for (std::size_t i = 0; i < problems.size(); ++i)
      readProblem(problems[i], "problems[" + std::to_string(i) + "]", c.problems);
    if (c.problems.empty())
      fail(problems, "problems", "the list is empty; give one problem at least");

    const Node planners = root["planners"];
    if (!planners)
      fail(root, "", "no 'planners'; list the planners to compare ('- planner: mrrt')");
    requireList(planners, "planners", "a list of planners ('- planner: mrrt')");
    for (std::size_t i = 0; i < planners.size(); ++i)
      readPlanner(planners[i], "planners[" + std::to_string(i) + "]", c.planners);
    if (c.planners.empty())
      fail(planners, "planners", "the list is empty; give one planner at least");

    if (const Node n = root["optimizers"]) {
      requireList(n, "optimizers", "a list of optimizers ('- none', '- shortcut')");
      for (std::size_t i = 0; i < n.size(); ++i)
        c.optimizers.push_back(readOptimizer(n[i], "optimizers[" + std::to_string(i) + "]"));
      if (c.optimizers.empty()) fail(n, "optimizers", "the list is empty; leave it out for 'none'");
    } else {
      c.optimizers.push_back(OptimizerConfig{});
    }

    const Node seeds = root["seeds"];
    if (!seeds) fail(root, "", "no 'seeds'; give a count ('seeds: 20'), {first, count} or a list");
    c.seeds = readSeeds(seeds);

    if (const Node n = root["time_limit"]) {
      c.timeLimit = number(n, "time_limit");
      if (!(c.timeLimit > 0)) fail(n, "time_limit", "must be positive (seconds per task)");
    }
    if (const Node n = root["max_iterations"]) {
      c.maxIterations = integer<std::int64_t>(n, "max_iterations");
      if (c.maxIterations < -1) fail(n, "max_iterations", "must be -1 (no cap) or at least 0");
    }
    if (const Node n = root["threads"]) {
      c.threads = integer<int>(n, "threads");
      if (c.threads < 1) fail(n, "threads", "must be at least 1");
    }
    if (const Node n = root["acm_samples"]) {
      c.acmSamples = integer<int>(n, "acm_samples");
      if (c.acmSamples < 0) fail(n, "acm_samples", "must be 0 (no matrix) or positive");
    }
    if (const Node n = root["memory_mb"]) {
      c.memoryMb = integer<int>(n, "memory_mb");
      if (c.memoryMb < 0) fail(n, "memory_mb", "must be 0 (the cluster's default) or positive");
    }
    return c;
  }

 private:
  inline static const std::vector<std::string> kTopKeys = {
      "name",       "results",        "problems", "planners",    "optimizers", "seeds",
      "time_limit", "max_iterations", "threads",  "acm_samples", "memory_mb"};

  void readProblem(const Node& n, const std::string& path, std::vector<ProblemSpec>& out) {
    requireMap(n, path, "a map {example: NAME} or {project: FILE} or {scene: FILE}");
    checkKeys(n, path, {"example", "project", "scene", "name"});
    const int kinds = int(bool(n["example"])) + int(bool(n["project"])) + int(bool(n["scene"]));
    if (kinds != 1) fail(n, path, "give exactly one of 'example', 'project' or 'scene'");
    std::vector<ProblemSpec> read;
    if (const Node e = n["example"]) {
      const std::string example = name(e, path + ".example");
      std::vector<std::string> known;
      for (const ExampleInfo& info : listExamples()) known.push_back(info.name);
      if (example == "all") {
        if (n["name"]) fail(n["name"], path + ".name", "'example: all' takes no name");
        for (const std::string& k : known)
          read.push_back(ProblemSpec{k, ProblemKind::Example, k, "example " + k});
      } else {
        if (std::find(known.begin(), known.end(), example) == known.end()) {
          const std::string closest = closestName(example, known);
          fail(e, path + ".example",
               "no built-in example '" + example + "'" +
                   (closest.empty() ? "" : " (did you mean '" + closest + "'?)") +
                   "; examples: " + joined(known) + ", or 'all'");
        }
        read.push_back(ProblemSpec{example, ProblemKind::Example, example, "example " + example});
      }
    } else {
      const bool project = bool(n["project"]);
      const std::string key = project ? "project" : "scene";
      const Node f = n[key];
      const fs::path file = fs::weakly_canonical(base_ / text(f, path + "." + key));
      std::ifstream in(file, std::ios::binary);
      if (!in)
        fail(f, path + "." + key,
             "cannot read '" + file.string() + "'; check the path (relative to the campaign file)");
      std::ostringstream bytes;
      bytes << in.rdbuf();
      read.push_back(ProblemSpec{file.stem().string(),
                                 project ? ProblemKind::Project : ProblemKind::Scene, file.string(),
                                 storage::sha256Hex(bytes.str())});
    }
    if (const Node nm = n["name"]) read.front().name = name(nm, path + ".name");
    for (ProblemSpec& p : read) {
      if (auto [it, fresh] = problemLines_.emplace(p.name, at(n, path).line); !fresh)
        fail(n, path,
             "a problem named '" + p.name + "' is already listed at line " +
                 std::to_string(it->second) + "; give this one another 'name'");
      out.push_back(std::move(p));
    }
  }

  void readPlanner(const Node& n, const std::string& path, std::vector<PlannerConfig>& out) {
    requireMap(n, path, "a map {planner: NAME, parameters: {...}, grid: {...}}");
    checkKeys(n, path, {"planner", "name", "parameters", "grid"});
    const Node p = n["planner"];
    if (!p) fail(n, path, "no 'planner'; name the planner plugin (afford planners)");
    PlannerConfig base;
    base.planner = name(p, path + ".planner");
    base.label = base.planner;
    if (const Node v = n["name"]) base.label = name(v, path + ".name");
    if (const Node v = n["parameters"]) base.parameters = assignments(v, path + ".parameters");

    // The grid: every combination of the listed values, the first key varying slowest.
    std::vector<std::pair<std::string, std::vector<std::string>>> axes;
    if (const Node g = n["grid"]) {
      requireMap(g, path + ".grid", "a map of parameter: [values]");
      for (const auto& item : g) {
        const std::string key = text(item.first, path + ".grid");
        const std::string where = path + ".grid." + key;
        const Node values = item.second;
        requireList(values, where, "a list of values to try");
        if (values.size() == 0) fail(values, where, "the list is empty; give one value at least");
        std::vector<std::string> v;
        for (std::size_t i = 0; i < values.size(); ++i)
          v.push_back(text(values[i], where + "[" + std::to_string(i) + "]"));
        for (const std::string& fixed : base.parameters)
          if (fixed.rfind(key + "=", 0) == 0)
            fail(item.first, where, "'" + key + "' is both in parameters and in grid; keep one");
        axes.emplace_back(key, std::move(v));
      }
    }
    std::vector<std::size_t> digit(axes.size(), 0);
    while (true) {
      PlannerConfig c = base;
      std::string point;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const std::string assignment = axes[a].first + "=" + axes[a].second[digit[a]];
        c.parameters.push_back(assignment);
        point += (point.empty() ? "" : ",") + assignment;
      }
      if (!point.empty()) c.label += "[" + point + "]";
      if (auto [it, fresh] = plannerLines_.emplace(c.label, at(n, path).line); !fresh)
        fail(n, path,
             "a planner configuration '" + c.label + "' is already listed at line " +
                 std::to_string(it->second) + "; give this one another 'name'");
      out.push_back(std::move(c));
      std::size_t a = axes.size();
      while (a > 0 && ++digit[a - 1] == axes[a - 1].second.size()) digit[--a] = 0;
      if (a == 0) break;
    }
  }

  OptimizerConfig readOptimizer(const Node& n, const std::string& path) {
    OptimizerConfig o;
    if (n.IsScalar()) {
      o.optimizer = name(n, path);
      return o;
    }
    requireMap(n, path, "an optimizer name or a map {optimizer: NAME, parameters: {...}}");
    checkKeys(n, path, {"optimizer", "parameters"});
    const Node v = n["optimizer"];
    if (!v) fail(n, path, "no 'optimizer'; name the optimizer plugin or 'none'");
    o.optimizer = name(v, path + ".optimizer");
    if (const Node p = n["parameters"]) o.parameters = assignments(p, path + ".parameters");
    return o;
  }

  std::vector<std::uint64_t> readSeeds(const Node& n) {
    std::vector<std::uint64_t> seeds;
    if (n.IsScalar()) {
      const auto count = integer<std::uint64_t>(n, "seeds");
      if (count < 1 || count > kMaxSeeds)
        fail(n, "seeds", "the count must be between 1 and " + std::to_string(kMaxSeeds));
      for (std::uint64_t s = 1; s <= count; ++s) seeds.push_back(s);
    } else if (n.IsMap()) {
      checkKeys(n, "seeds", {"first", "count"});
      std::uint64_t first = 1;
      if (const Node f = n["first"]) first = integer<std::uint64_t>(f, "seeds.first");
      const Node c = n["count"];
      if (!c) fail(n, "seeds", "no 'count'; say how many seeds from 'first'");
      const auto count = integer<std::uint64_t>(c, "seeds.count");
      if (count < 1 || count > kMaxSeeds)
        fail(c, "seeds.count", "must be between 1 and " + std::to_string(kMaxSeeds));
      if (first > UINT64_MAX - count) fail(c, "seeds.count", "first + count overflows 64 bits");
      for (std::uint64_t s = 0; s < count; ++s) seeds.push_back(first + s);
    } else if (n.IsSequence()) {
      std::set<std::uint64_t> seen;
      for (std::size_t i = 0; i < n.size(); ++i) {
        const std::string where = "seeds[" + std::to_string(i) + "]";
        const auto s = integer<std::uint64_t>(n[i], where);
        if (!seen.insert(s).second)
          fail(n[i], where, "seed " + std::to_string(s) + " is listed twice; keep one");
        seeds.push_back(s);
      }
      if (seeds.empty()) fail(n, "seeds", "the list is empty; give one seed at least");
    } else {
      fail(n, "seeds",
           "expected a count, {first, count} or a list of seeds, got " + describeYaml(n));
    }
    return seeds;
  }

  fs::path base_;
  std::map<std::string, int> problemLines_, plannerLines_;
};

}  // namespace

Campaign parseCampaignString(const std::string& text, const std::string& sourceName,
                             const fs::path& baseDirectory) {
  const Node root = parseYaml(text, sourceName);
  Campaign c = CampaignReader(sourceName, fs::absolute(baseDirectory)).run(root);
  return c;
}

Campaign loadCampaignFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw ImportError(SourceLocation{file.string(), 0, ""},
                      "cannot open the campaign file; check that it exists and is readable");
  std::ostringstream text;
  text << in.rdbuf();
  Campaign c = parseCampaignString(text.str(), file.string(), fs::absolute(file).parent_path());
  c.file = fs::weakly_canonical(fs::absolute(file));
  return c;
}

}  // namespace afford::campaign
