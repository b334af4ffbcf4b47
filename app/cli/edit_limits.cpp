// `afford edit FILE set-joint-limits | clear-joint-limits | set-speed-scaling`: the task's joint
// limit overrides and the speed scaling of the time parametrization (docs/cli.md).
#include <optional>
#include <string>
#include <vector>

#include "afford/editor/commands.hpp"
#include "edit_commands.hpp"

namespace afford::cli {
namespace {

namespace ed = afford::editor;

struct LimitOptions {
  std::string joint;
  std::vector<double> lower, upper, velocity, acceleration;
  std::optional<double> velocityScaling, accelerationScaling;
} lo;

constexpr auto sub = &editSubcommand;

}  // namespace

void addLimitEditCommands(CLI::App* edit, const ApplyEdit& apply) {
  auto* set = sub(
      edit, "set-joint-limits",
      "Override a joint's position bounds, velocity or acceleration limits (a free "
      "root's bounds: x y [z])",
      [apply] {
        return apply([](const ed::Project&) {
          return ed::setJointLimits({lo.joint, lo.lower, lo.upper, lo.velocity, lo.acceleration});
        });
      });
  set->add_option("joint", lo.joint, "Prefixed joint name, e.g. arm/joint_2 or box/root_joint")
      ->required();
  set->add_option("--lower", lo.lower,
                  "Lower bound (revolute/prismatic), or x y [z] of a free root");
  set->add_option("--upper", lo.upper,
                  "Upper bound (revolute/prismatic), or x y [z] of a free root");
  set->add_option("--velocity", lo.velocity,
                  "Velocity limit: one value, or one per velocity coordinate");
  set->add_option("--acceleration", lo.acceleration,
                  "Acceleration limit: one value, or one per velocity coordinate");

  sub(edit, "clear-joint-limits", "Remove a joint's limit override (the URDF's apply again)",
      [apply] { return apply([](const ed::Project&) { return ed::clearJointLimits(lo.joint); }); })
      ->add_option("joint", lo.joint)
      ->required();

  auto* speed =
      sub(edit, "set-speed-scaling",
          "Time trajectories within a fraction of the velocity and acceleration "
          "limits (given only; each in (0, 1])",
          [apply] {
            return apply([](const ed::Project& project) {
              const TaskModel& t = project.cell().task;
              return ed::setSpeedScaling(lo.velocityScaling.value_or(t.velocityScaling),
                                         lo.accelerationScaling.value_or(t.accelerationScaling));
            });
          });
  speed->add_option("--velocity", lo.velocityScaling, "Velocity scaling, e.g. 0.5");
  speed->add_option("--acceleration", lo.accelerationScaling, "Acceleration scaling");
}

}  // namespace afford::cli
