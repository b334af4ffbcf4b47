// `afford post-processors`: the controller post-processors found (plugins), with the
// controller, the joint counts they take and their declared parameters, as text or JSON.
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace afford::cli {
namespace {

bool postProcessorsJson = false;

std::string jointRange(const PostProcessorSpecs& s) {
  if (s.maxJoints == std::numeric_limits<std::size_t>::max())
    return std::to_string(s.minJoints) + " or more joints";
  if (s.minJoints == s.maxJoints) return std::to_string(s.minJoints) + " joints";
  return std::to_string(s.minJoints) + " to " + std::to_string(s.maxJoints) + " joints";
}

int runPostProcessors(bool json) {
  PluginRegistry& reg = plugins();
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (const PluginInfo& info : reg.postProcessors()) {
      const auto post = reg.createPostProcessor(info.name);
      const PostProcessorSpecs& specs = post->specs();
      list.push_back({{"name", info.name},
                      {"version", info.version},
                      {"file", info.file.string()},
                      {"description", info.description},
                      {"controller", specs.controller},
                      {"joints", jointRange(specs)},
                      {"parameters", parametersJson(post->parameters())}});
    }
    std::cout << nlohmann::json{{"post_processors", list}}.dump(2) << "\n";
    return 0;
  }
  if (reg.postProcessors().empty())
    std::cout << "no post-processor found (searched the plugin folders; set AFFORD_PLUGIN_PATH)\n";
  for (const PluginInfo& info : reg.postProcessors()) {
    const auto post = reg.createPostProcessor(info.name);
    const PostProcessorSpecs& specs = post->specs();
    std::cout << info.name << " " << info.version << "  (" << info.file.string() << ")\n  "
              << info.description << "\n  controller: " << specs.controller << ", "
              << jointRange(specs)
              << (specs.jointLimitReason.empty() ? "" : " (" + specs.jointLimitReason + ")")
              << "\n";
    printParameters(std::cout, post->parameters());
  }
  std::cout << "export: afford export FILE --format NAME --robot ROBOT [--param K=V]... "
               "[--out DIR]\n";
  return 0;
}

}  // namespace

void addPostProcessorsCommand(CLI::App& app) {
  auto* c = app.add_subcommand(
      "post-processors",
      "List the controller post-processors (plugins) with their parameters, for 'afford export "
      "--format NAME'");
  c->add_flag("--json", postProcessorsJson, "Print JSON");
  registerCommand(c, [] { return runPostProcessors(postProcessorsJson); });
}

}  // namespace afford::cli
