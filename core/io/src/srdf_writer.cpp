#include "afford/io/srdf_writer.hpp"

#include <tinyxml2.h>

#include <string_view>
#include <vector>

#include "xml_util.hpp"

namespace afford {
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

namespace {

std::string numbers(const std::vector<double>& values) {
  std::string out;
  for (double v : values) {
    if (!out.empty()) out += ' ';
    out += xml::formatNumber(v);
  }
  return out;
}

/// The parser's text form: x y z qw qx qy qz.
std::string positionText(const SE3& m) {
  const Quaternion q = m.quaternion().normalized();
  return numbers({m.t.x(), m.t.y(), m.t.z(), q.w(), q.x(), q.y(), q.z()});
}

std::string maskText(const DofMask& mask) {
  std::string out;
  for (bool constrained : mask) {
    if (!out.empty()) out += ' ';
    out += constrained ? "true" : "false";
  }
  return out;
}

XMLElement* child(XMLElement* parent, const char* tag) {
  XMLElement* e = parent->GetDocument()->NewElement(tag);
  parent->InsertEndChild(e);
  return e;
}

XMLElement* child(XMLElement* parent, const char* tag, const char* attribute,
                  const std::string& value) {
  XMLElement* e = child(parent, tag);
  e->SetAttribute(attribute, value.c_str());
  return e;
}

XMLElement* textChild(XMLElement* parent, const char* tag, const std::string& text) {
  XMLElement* e = child(parent, tag);
  e->SetText(text.c_str());
  return e;
}

void writeStandard(XMLElement* robot, const SemanticDescription& s) {
  for (const GroupDescription& g : s.groups) {
    XMLElement* e = child(robot, "group", "name", g.name);
    for (const std::string& l : g.links) child(e, "link", "name", l);
    for (const std::string& j : g.joints) child(e, "joint", "name", j);
    for (const auto& [base, tip] : g.chains) {
      XMLElement* c = child(e, "chain", "base_link", base);
      c->SetAttribute("tip_link", tip.c_str());
    }
    for (const std::string& sub : g.subgroups) child(e, "group", "name", sub);
  }
  for (const GroupStateDescription& gs : s.groupStates) {
    XMLElement* e = child(robot, "group_state", "name", gs.name);
    e->SetAttribute("group", gs.group.c_str());
    for (const auto& [joint, values] : gs.jointValues)
      child(e, "joint", "name", joint)->SetAttribute("value", numbers(values).c_str());
  }
  for (const EndEffectorDescription& ee : s.endEffectors) {
    XMLElement* e = child(robot, "end_effector", "name", ee.name);
    e->SetAttribute("parent_link", ee.parentLink.c_str());
    e->SetAttribute("group", ee.group.c_str());
    if (!ee.parentGroup.empty()) e->SetAttribute("parent_group", ee.parentGroup.c_str());
  }
  for (const DisabledCollision& d : s.disabledCollisions) {
    XMLElement* e = child(robot, "disable_collisions", "link1", d.link1);
    e->SetAttribute("link2", d.link2.c_str());
    if (!d.reason.empty()) e->SetAttribute("reason", d.reason.c_str());
  }
}

void writeAnnotations(XMLElement* robot, const std::vector<GripperAnnotation>& grippers,
                      const std::vector<HandleAnnotation>& handles,
                      const std::vector<ContactAnnotation>& contacts) {
  for (const GripperAnnotation& g : grippers) {
    XMLElement* e = child(robot, "gripper", "name", g.name);
    e->SetAttribute("clearance", xml::formatNumber(g.clearance).c_str());
    textChild(e, "position", positionText(g.position));
    child(e, "link", "name", g.link);
    for (const std::string& l : g.disabledCollisionLinks) child(e, "disable_collision", "link", l);
    for (const FingerJoint& f : g.fingers) {
      XMLElement* fe = child(e, "finger", "joint", f.joint);
      fe->SetAttribute("open", xml::formatNumber(f.open).c_str());
      fe->SetAttribute("closed", xml::formatNumber(f.closed).c_str());
    }
  }
  for (const HandleAnnotation& h : handles) {
    XMLElement* e = child(robot, "handle", "name", h.name);
    e->SetAttribute("clearance", xml::formatNumber(h.clearance).c_str());
    textChild(e, "position", positionText(h.position));
    child(e, "link", "name", h.link);
    textChild(e, "mask", maskText(h.mask));
    if (h.maskComplement) textChild(e, "mask_complement", maskText(*h.maskComplement));
    // The parser normalizes the direction and defaults it to +x: only a different one is kept.
    if (h.approachingDirection != Vector3::UnitX()) {
      const Vector3& d = h.approachingDirection;
      textChild(e, "approaching_direction", numbers({d.x(), d.y(), d.z()}));
    }
  }
  for (const ContactAnnotation& c : contacts) {
    XMLElement* e = child(robot, "contact", "name", c.name);
    child(e, "link", "name", c.link);
    std::vector<double> flat;
    for (const Vector3& p : c.points) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
    textChild(e, "point", numbers(flat));
    std::string shape;
    for (const std::vector<int>& polygon : c.polygons) {
      if (!shape.empty()) shape += "  ";
      shape += std::to_string(polygon.size());
      for (int index : polygon) {
        shape += ' ';
        shape += std::to_string(index);
      }
    }
    textChild(e, "shape", shape);
  }
}

std::string print(const XMLDocument& doc) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return std::string(printer.CStr(), static_cast<std::size_t>(printer.CStrSize() - 1));
}

XMLElement* newDocument(XMLDocument& doc, const std::string& robotName) {
  doc.InsertEndChild(doc.NewDeclaration());
  XMLElement* robot = doc.NewElement("robot");
  if (!robotName.empty()) robot->SetAttribute("name", robotName.c_str());
  doc.InsertEndChild(robot);
  return robot;
}

}  // namespace

std::string writeSrdf(const SemanticDescription& semantics) {
  XMLDocument doc;
  XMLElement* robot = newDocument(doc, semantics.robotName);
  writeStandard(robot, semantics);
  writeAnnotations(robot, semantics.grippers, semantics.handles, semantics.contacts);
  return print(doc);
}

std::string writeAnnotatedSrdf(const std::string& srdf, const std::string& srdfName,
                               const std::string& urdf, const std::string& urdfName,
                               const PartAnnotations& annotations) {
  XMLDocument doc;
  XMLElement* robot = nullptr;
  if (!srdf.empty()) {
    xml::parseDocument(doc, srdf, srdfName);
    robot = doc.RootElement();
    for (XMLElement* e = robot->FirstChildElement(); e;) {
      XMLElement* next = e->NextSiblingElement();
      const std::string_view tag = e->Name();
      if (tag == "gripper" || tag == "handle" || tag == "contact") robot->DeleteChild(e);
      e = next;
    }
  } else {
    XMLDocument urdfDocument;
    xml::parseDocument(urdfDocument, urdf, urdfName);
    const XMLElement* root = urdfDocument.RootElement();
    const char* name = root ? root->Attribute("name") : nullptr;
    robot = newDocument(doc, name ? name : "");
  }
  writeAnnotations(robot, annotations.grippers, annotations.handles, annotations.contacts);
  return print(doc);
}

}  // namespace afford
