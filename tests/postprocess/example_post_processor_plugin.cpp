// The minimal complete post-processor plugin of the author's guide (docs/post-processors.md):
// "example-csv" writes <program>.csv, one line per sample (time, then the joint values in the
// controller's order), and a line per gripper action or sync handshake where it happens. Built
// in the tree as a test fixture, so the contract suite checks the guide's example too.
#include <sstream>

#include "afford/planning/plugin.hpp"
#include "afford/planning/program_steps.hpp"

namespace {

class ExampleCsvPostProcessor : public afford::PostProcessor {
 public:
  ExampleCsvPostProcessor()
      : PostProcessor({"example-csv", "joint values as CSV (the plugin guide's example)",
                       "any (CSV)", 1, 32, "an arbitrary cap, to show the check"}) {
    declareParameter({"decimals",
                      afford::ParameterType::Int,
                      std::int64_t{6},
                      1,
                      12,
                      {},
                      "digits after the decimal point"});
  }

 protected:
  std::vector<afford::ProgramFile> doWrite(const afford::RobotTrajectory& t) const override {
    const int decimals = static_cast<int>(parameters().getInt("decimals"));
    const std::string program = programName(t.robot);
    std::ostringstream csv;
    for (const std::string& line : afford::programHeaderLines(t, specs(), program, false))
      csv << "# " << line << "\n";
    for (const afford::ProgramStep& step : afford::programSteps(t)) {
      if (step.kind != afford::ProgramStep::Kind::Move) {
        const afford::ProgramEvent& e = t.events[std::size_t(step.event)];
        csv << "# " << (step.kind == afford::ProgramStep::Kind::Gripper ? e.gripper : "sync")
            << " at " << afford::formatFixed(e.time, 3) << "\n";
        continue;
      }
      for (std::size_t k = step.first; k <= step.last; ++k) {
        csv << afford::formatFixed(t.times[k], decimals);
        for (std::size_t j = 0; j < t.joints.size(); ++j)
          csv << ","
              << afford::formatWithin(t.positions[k][j], decimals, t.joints[j].lower,
                                      t.joints[j].upper);
        csv << "\n";
      }
    }
    return {{program + ".csv", csv.str()}};
  }
};

afford::PostProcessor* create() {
  return new ExampleCsvPostProcessor();
}
const AffordPluginFactory factories[] = {{"example-csv", AFFORD_PLUGIN_POST_PROCESSOR, "1.0",
                                          "joint values as CSV (example)", nullptr, nullptr,
                                          &create}};

}  // namespace

AFFORD_DEFINE_PLUGIN("afford-example-csv", factories)
