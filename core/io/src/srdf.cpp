#include "afford/io/srdf.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>

#include "afford/io/input_limits.hpp"
#include "afford/io/value_check.hpp"
#include "xml_util.hpp"

namespace afford {
using tinyxml2::XMLElement;

namespace {

class SrdfReader {
 public:
  explicit SrdfReader(std::string file) : file_(std::move(file)) {}

  SemanticDescription run(const XMLElement* robot) {
    SemanticDescription s;
    s.sourcePath = file_;
    if (std::string(robot->Name()) != "robot")
      fail(robot, std::string("the root element is <") + robot->Name() +
                      ">, expected <robot>; is this an SRDF file?");
    if (const char* n = robot->Attribute("name")) s.robotName = n;
    std::size_t elements = 0;
    for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement())
      ++elements;
    if (elements > inputLimits().maxSrdfElements)
      fail(robot, "the SRDF has " + std::to_string(elements) +
                      " elements below <robot>, above the limit of " +
                      limitText(inputLimits().maxSrdfElements, "AFFORD_MAX_SRDF_ELEMENTS"));
    static const std::set<std::string> ignored = {"virtual_joint", "passive_joint",
                                                  "disable_default_collisions", "enable_collisions",
                                                  "link_sphere_approximation"};
    for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "disable_collisions") {
        DisabledCollision d;
        d.link1 = required(e, "link1");
        d.link2 = required(e, "link2");
        if (const char* r = e->Attribute("reason")) d.reason = r;
        s.disabledCollisions.push_back(std::move(d));
      } else if (tag == "group") {
        s.groups.push_back(group(e));
      } else if (tag == "group_state") {
        s.groupStates.push_back(groupState(e));
      } else if (tag == "end_effector") {
        EndEffectorDescription ee;
        ee.name = required(e, "name");
        ee.parentLink = required(e, "parent_link");
        ee.group = required(e, "group");
        if (const char* g = e->Attribute("parent_group")) ee.parentGroup = g;
        s.endEffectors.push_back(std::move(ee));
      } else if (tag == "gripper") {
        s.grippers.push_back(gripper(e));
      } else if (tag == "handle") {
        s.handles.push_back(handle(e));
      } else if (tag == "contact") {
        s.contacts.push_back(contact(e));
      } else if (!ignored.count(tag)) {
        s.warnings.push_back(
            ImportError::format(xml::at(file_, e), "unknown SRDF tag <" + tag + "> ignored"));
      }
    }
    return s;
  }

 private:
  [[noreturn]] void fail(const XMLElement* e, const std::string& message) const {
    throw ImportError(xml::at(file_, e), message);
  }

  /// Every required attribute of an SRDF but a joint value is a name.
  std::string required(const XMLElement* e, const char* attr) const {
    return std::string_view(attr) == "value" ? xml::requiredAttribute(file_, e, attr)
                                             : xml::requiredName(file_, e, attr);
  }

  const XMLElement* onlyChild(const XMLElement* e, const char* tag, bool isRequired) const {
    const XMLElement* c = e->FirstChildElement(tag);
    if (!c) {
      if (isRequired) fail(e, std::string("missing <") + tag + ">; add exactly one");
      return nullptr;
    }
    if (const XMLElement* again = c->NextSiblingElement(tag))
      fail(again, std::string("a second <") + tag + "> (first at line " +
                      std::to_string(c->GetLineNum()) + "); give exactly one");
    return c;
  }

  std::vector<double> numbers(const XMLElement* e, const char* attr, std::size_t count) const {
    return xml::parseNumbers(required(e, attr), count, xml::at(file_, e),
                             std::string("attribute ") + attr);
  }

  double clearance(const XMLElement* e) const {
    const double c = optionalNumber(e, "clearance", 0.0);
    if (const auto problem = io::clearanceProblem(c)) fail(e, *problem);
    return c;
  }

  double optionalNumber(const XMLElement* e, const char* attr, double fallback) const {
    const char* v = e->Attribute(attr);
    if (!v) return fallback;
    return xml::parseNumbers(v, 1, xml::at(file_, e), std::string("attribute ") + attr)[0];
  }

  std::string text(const XMLElement* e) const {
    const char* t = e->GetText();
    return t ? t : "";
  }

  static bool blank(const std::string& s) {
    return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); });
  }

  Quaternion quaternion(const XMLElement* e, double w, double x, double y, double z,
                        const std::string& what) const {
    if (const auto problem = io::quaternionProblem(w, x, y, z))
      fail(e, what + ": the quaternion (w x y z) " + xml::formatNumber(w) + " " +
                  xml::formatNumber(x) + " " + xml::formatNumber(y) + " " + xml::formatNumber(z) +
                  " " + *problem);
    return Quaternion(w, x, y, z).normalized();
  }

  SE3 position(const XMLElement* owner) const {
    const XMLElement* p = onlyChild(owner, "position", true);
    const std::string body = text(p);
    const bool hasText = !blank(body);
    const bool hasXyz = p->Attribute("xyz") != nullptr;
    int rotations = 0;
    for (const char* a : {"rpy", "wxyz", "xyzw"}) rotations += p->Attribute(a) != nullptr;
    if (hasText && (hasXyz || rotations > 0))
      fail(p, "position given both as text '" + body +
                  "' and as attributes; use either text 'x y z qw qx qy qz' or attributes "
                  "xyz=\"...\" with one of rpy, wxyz, xyzw");
    const SourceLocation where = xml::at(file_, p);
    if (hasText) {
      const auto v = xml::parseNumbers(body, where, "position");
      if (v.size() != 7)
        fail(p, "position '" + body + "' has " + std::to_string(v.size()) +
                    " numbers, expected 7 (x y z qw qx qy qz, quaternion w first)");
      return SE3(quaternion(p, v[3], v[4], v[5], v[6], "position"), Vector3(v[0], v[1], v[2]));
    }
    if (!hasXyz && rotations == 0)
      fail(p,
           "empty position; write text 'x y z qw qx qy qz' or attributes xyz=\"...\" with "
           "one of rpy, wxyz, xyzw");
    if (rotations > 1) fail(p, "position has more than one of rpy, wxyz, xyzw; keep exactly one");
    Vector3 t = Vector3::Zero();
    if (hasXyz) {
      const auto v = numbers(p, "xyz", 3);
      t = Vector3(v[0], v[1], v[2]);
    }
    if (p->Attribute("rpy")) {
      const auto v = numbers(p, "rpy", 3);
      return SE3::fromRpy(t, Vector3(v[0], v[1], v[2]));
    }
    if (p->Attribute("wxyz")) {
      const auto v = numbers(p, "wxyz", 4);
      return SE3(quaternion(p, v[0], v[1], v[2], v[3], "attribute wxyz"), t);
    }
    if (p->Attribute("xyzw")) {
      const auto v = numbers(p, "xyzw", 4);
      return SE3(quaternion(p, v[3], v[0], v[1], v[2], "attribute xyzw"), t);
    }
    return SE3::translation(t);
  }

  std::string link(const XMLElement* owner) const {
    return required(onlyChild(owner, "link", true), "name");
  }

  DofMask mask(const XMLElement* m) const {
    std::istringstream in(text(m));
    std::vector<std::string> tokens;
    for (std::string t; in >> t;) tokens.push_back(t);
    auto bad = [&](const std::string& why) {
      fail(m, "mask '" + text(m) + "' " + why +
                  "; write six booleans (true = constrained): translations x y z, "
                  "rotations x y z");
    };
    if (tokens.size() != 6) bad("has " + std::to_string(tokens.size()) + " values, expected 6");
    DofMask out{};
    for (std::size_t k = 0; k < 6; ++k) {
      std::string t = tokens[k];
      std::transform(t.begin(), t.end(), t.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (t == "true" || t == "1")
        out[k] = true;
      else if (t == "false" || t == "0")
        out[k] = false;
      else
        bad("has '" + tokens[k] + "', not a boolean");
    }
    return out;
  }

  GroupDescription group(const XMLElement* e) const {
    GroupDescription g;
    g.name = required(e, "name");
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string tag = c->Name();
      if (tag == "link")
        g.links.push_back(required(c, "name"));
      else if (tag == "joint")
        g.joints.push_back(required(c, "name"));
      else if (tag == "chain")
        g.chains.emplace_back(required(c, "base_link"), required(c, "tip_link"));
      else if (tag == "group")
        g.subgroups.push_back(required(c, "name"));
    }
    return g;
  }

  GroupStateDescription groupState(const XMLElement* e) const {
    GroupStateDescription s;
    s.name = required(e, "name");
    s.group = required(e, "group");
    for (const XMLElement* j = e->FirstChildElement("joint"); j;
         j = j->NextSiblingElement("joint")) {
      const std::string name = required(j, "name");
      auto values = xml::parseNumbers(required(j, "value"), xml::at(file_, j), "attribute value");
      if (values.empty()) fail(j, "attribute value is empty; give the joint's value(s)");
      s.jointValues.emplace_back(name, std::move(values));
    }
    return s;
  }

  GripperAnnotation gripper(const XMLElement* e) const {
    GripperAnnotation g;
    g.name = required(e, "name");
    g.clearance = clearance(e);
    g.position = position(e);
    g.link = link(e);
    for (const XMLElement* d = e->FirstChildElement("disable_collision"); d;
         d = d->NextSiblingElement("disable_collision"))
      g.disabledCollisionLinks.push_back(required(d, "link"));
    for (const XMLElement* f = e->FirstChildElement("finger"); f;
         f = f->NextSiblingElement("finger")) {
      FingerJoint finger;
      finger.joint = required(f, "joint");
      finger.open = numbers(f, "open", 1)[0];
      finger.closed = numbers(f, "closed", 1)[0];
      g.fingers.push_back(std::move(finger));
    }
    return g;
  }

  HandleAnnotation handle(const XMLElement* e) const {
    HandleAnnotation h;
    h.name = required(e, "name");
    h.clearance = clearance(e);
    h.position = position(e);
    h.link = link(e);
    if (const XMLElement* m = onlyChild(e, "mask", false)) h.mask = mask(m);
    if (const XMLElement* m = onlyChild(e, "mask_complement", false)) h.maskComplement = mask(m);
    if (const XMLElement* a = onlyChild(e, "approaching_direction", false)) {
      const auto v = xml::parseNumbers(text(a), 3, xml::at(file_, a), "approaching_direction");
      const Vector3 d(v[0], v[1], v[2]);
      if (const auto problem = io::directionProblem(d, "approaching_direction")) fail(a, *problem);
      h.approachingDirection = d.normalized();
    }
    return h;
  }

  ContactAnnotation contact(const XMLElement* e) const {
    ContactAnnotation c;
    c.name = required(e, "name");
    c.link = link(e);
    const XMLElement* p = onlyChild(e, "point", true);
    const auto flat = xml::parseNumbers(text(p), xml::at(file_, p), "point");
    if (flat.empty() || flat.size() % 3 != 0)
      fail(p, "point list has " + std::to_string(flat.size()) +
                  " numbers, expected a non-empty multiple of 3 (x y z per point)");
    for (std::size_t k = 0; k < flat.size(); k += 3)
      c.points.emplace_back(flat[k], flat[k + 1], flat[k + 2]);
    const XMLElement* s = onlyChild(e, "shape", true);
    const auto idx = xml::parseNumbers(text(s), xml::at(file_, s), "shape");
    if (c.points.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      fail(p, "point list has " + std::to_string(c.points.size()) + " points, too many to index");
    std::size_t k = 0;
    while (k < idx.size()) {
      const double nd = idx[k];
      const std::size_t follow = idx.size() - k - 1;
      if (nd != std::floor(nd) || nd < 3)
        fail(s, "shape: polygon size " + xml::formatNumber(nd) +
                    " is not an integer of at least 3; write 'N i1 .. iN' per polygon");
      // Compared as doubles before any cast: a size of 1e300 (or 2^64 - 1) must neither wrap
      // the index sum nor overflow the conversion.
      if (nd > static_cast<double>(follow))
        fail(s, "shape: polygon announces " + xml::formatNumber(nd) + " indices but only " +
                    std::to_string(follow) + " follow");
      const std::size_t n = static_cast<std::size_t>(nd);
      std::vector<int> poly;
      for (std::size_t i = 0; i < n; ++i) {
        const double v = idx[k + 1 + i];
        // Checked as a double before the cast; polygonProblem then judges the index.
        if (v != std::floor(v) || v < std::numeric_limits<int>::min() ||
            v > std::numeric_limits<int>::max())
          fail(s, "shape: point index " + xml::formatNumber(v) +
                      " is not a whole number; indices count the points from 0");
        poly.push_back(static_cast<int>(v));
      }
      if (const auto problem = io::polygonProblem(poly, c.points.size()))
        fail(s, "shape: " + *problem);
      c.polygons.push_back(std::move(poly));
      k += 1 + n;
    }
    if (c.polygons.empty()) fail(s, "shape is empty; give at least one polygon 'N i1 .. iN'");
    return c;
  }

  std::string file_;
};

}  // namespace

SemanticDescription parseSrdfString(const std::string& text, const std::string& sourceName) {
  tinyxml2::XMLDocument doc;
  xml::parseDocument(doc, text, sourceName);
  const XMLElement* root = doc.RootElement();
  if (!root)
    throw ImportError(SourceLocation{sourceName, 0, ""}, "empty document; expected <robot>");
  return SrdfReader(sourceName).run(root);
}

SemanticDescription loadSrdfFile(const std::filesystem::path& file) {
  return parseSrdfString(readInputFile(file, "SRDF"), file.string());
}

}  // namespace afford
