// The collision statements and preplacement distances of `afford edit FILE ...`: pair-type
// margins, margins per part, link or pair, disabled pairs, preplacement per object or contact.
#include <optional>
#include <string>
#include <vector>

#include "afford/editor/commands.hpp"
#include "edit_commands.hpp"

namespace afford::cli {
namespace {

namespace ed = afford::editor;

struct CollisionEditOptions {
  double margin = 0.0, distance = 0.0;
  std::vector<std::string> bodies;
  std::optional<std::string> pairType;
  std::string object, contact, link1, link2;
} c;

constexpr auto sub = &editSubcommand;

}  // namespace

void addEditCollisionCommands(CLI::App* edit, const ApplyEdit& apply) {
  auto* sm =
      sub(edit, "set-margin",
          "Set a security margin: of a pair type (--pair-type), or of the pairs of a part or link, "
          "or of two of them (the most specific statement wins)",
          [apply] {
            return apply([](const ed::Project&) -> ed::CommandPtr {
              if (c.pairType) {
                if (!c.bodies.empty())
                  throw std::invalid_argument(
                      "set-margin: give either --pair-type or part/link names, not both");
                return ed::setPairTypeMargin(pairTypeFromString(*c.pairType), c.margin);
              }
              if (c.bodies.empty() || c.bodies.size() > 2)
                throw std::invalid_argument(
                    "set-margin: name one or two parts or prefixed links (e.g. pr2, or "
                    "pr2/l_gripper_palm_link box), or give --pair-type");
              return ed::setMarginOverride(
                  {c.bodies[0], c.bodies.size() == 2 ? c.bodies[1] : std::string(), c.margin});
            });
          });
  sm->add_option("margin", c.margin, "Metres, >= 0")->required();
  sm->add_option("bodies", c.bodies, "One or two parts or prefixed links");
  sm->add_option("--pair-type", c.pairType,
                 "robot-robot, robot-object, robot-environment, object-object or "
                 "object-environment");

  auto* rm =
      sub(edit, "remove-margin", "Remove the margin stated for a part or link, or a pair", [apply] {
        return apply([](const ed::Project&) {
          if (c.bodies.empty() || c.bodies.size() > 2)
            throw std::invalid_argument(
                "remove-margin: name the one or two parts or links of the statement");
          return ed::removeMarginOverride(c.bodies[0],
                                          c.bodies.size() == 2 ? c.bodies[1] : std::string());
        });
      });
  rm->add_option("bodies", c.bodies, "One or two parts or prefixed links")->required();

  for (const bool disable : {true, false}) {
    auto* d = sub(edit, disable ? "disable-collision" : "enable-collision",
                  disable ? "Never check two links for collision (across parts too)"
                          : "Check a pair the task disabled again",
                  [apply, disable] {
                    return apply([disable](const ed::Project&) {
                      return disable ? ed::disableCollisionPair({c.link1, c.link2})
                                     : ed::enableCollisionPair({c.link1, c.link2});
                    });
                  });
    d->add_option("link1", c.link1, "Prefixed link name")->required();
    d->add_option("link2", c.link2, "Prefixed link name")->required();
  }

  auto* sp = sub(edit, "set-preplacement",
                 "Set the height of the preplacement waypoint of an object, or of one of its "
                 "contacts (--contact)",
                 [apply] {
                   return apply([](const ed::Project&) {
                     return ed::setPreplacementDistance({c.object, c.contact, c.distance});
                   });
                 });
  sp->add_option("object", c.object, "The object part's name")->required();
  sp->add_option("distance", c.distance, "Metres, >= 0 (0: no preplacement waypoint)")->required();
  sp->add_option("--contact", c.contact, "A prefixed contact of the object");
  auto* rp = sub(edit, "remove-preplacement",
                 "Remove the preplacement distance of an object (or of its --contact)", [apply] {
                   return apply([](const ed::Project&) {
                     return ed::removePreplacementDistance(c.object, c.contact);
                   });
                 });
  rp->add_option("object", c.object, "The object part's name")->required();
  rp->add_option("--contact", c.contact, "A prefixed contact of the object");
}

}  // namespace afford::cli
