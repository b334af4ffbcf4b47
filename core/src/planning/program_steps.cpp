#include "afford/planning/program_steps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace afford {

std::vector<ProgramStep> programSteps(const RobotTrajectory& t) {
  std::vector<ProgramStep> steps;
  steps.push_back({ProgramStep::Kind::Move, 0, 0, -1});
  std::size_t cursor = 0;
  auto moveTo = [&](std::size_t sample) {
    if (sample > cursor) steps.push_back({ProgramStep::Kind::Move, cursor, sample, -1});
    cursor = std::max(cursor, sample);
  };
  for (std::size_t e = 0; e < t.events.size(); ++e) {
    const ProgramEvent& ev = t.events[e];
    const int index = static_cast<int>(e);
    moveTo(ev.startSample);
    using K = ProgramStep::Kind;
    switch (ev.role) {
      case ProgramEvent::Role::Own:
        if (ev.sync >= 0) steps.push_back({K::Wait, cursor, cursor, index});
        steps.push_back({K::Gripper, cursor, cursor, index});
        if (ev.sync >= 0) steps.push_back({K::Signal, cursor, cursor, index});
        break;
      case ProgramEvent::Role::Passive:
        steps.push_back({K::Signal, cursor, cursor, index});
        steps.push_back({K::Wait, cursor, cursor, index});
        break;
      case ProgramEvent::Role::Other:
        steps.push_back({K::Hold, cursor, cursor, index});
        break;
    }
    // The dwell's samples repeat the configuration: the motion goes on from its end.
    cursor = std::max(cursor, ev.endSample);
  }
  moveTo(t.size() - 1);
  return steps;
}

namespace {

// Largest per-joint distance of q from the segment a-b (closest point in joint space).
double deviation(const std::vector<double>& q, const std::vector<double>& a,
                 const std::vector<double>& b) {
  double dot = 0.0, len2 = 0.0;
  for (std::size_t j = 0; j < q.size(); ++j) {
    dot += (q[j] - a[j]) * (b[j] - a[j]);
    len2 += (b[j] - a[j]) * (b[j] - a[j]);
  }
  const double s = len2 > 0.0 ? std::clamp(dot / len2, 0.0, 1.0) : 0.0;
  double worst = 0.0;
  for (std::size_t j = 0; j < q.size(); ++j)
    worst = std::max(worst, std::abs(q[j] - (a[j] + s * (b[j] - a[j]))));
  return worst;
}

void simplify(const std::vector<std::vector<double>>& p, std::size_t a, std::size_t b,
              double tolerance, std::vector<std::size_t>& keep) {
  if (b <= a + 1) return;
  double worst = -1.0;
  std::size_t at = a;
  for (std::size_t k = a + 1; k < b; ++k) {
    const double d = deviation(p[k], p[a], p[b]);
    if (d > worst) {
      worst = d;
      at = k;
    }
  }
  if (worst <= tolerance && !(tolerance == 0.0 && worst > 0.0)) return;
  simplify(p, a, at, tolerance, keep);
  keep.push_back(at);
  simplify(p, at, b, tolerance, keep);
}

}  // namespace

std::vector<std::size_t> waypointsOf(const RobotTrajectory& t, std::size_t first, std::size_t last,
                                     double tolerance) {
  std::vector<std::size_t> keep{first};
  simplify(t.positions, first, last, tolerance, keep);
  if (last != first) keep.push_back(last);
  return keep;
}

std::string formatFixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  std::string s(buf);
  if (s.find_first_not_of("-0.") == std::string::npos && s.front() == '-') s.erase(0, 1);
  return s;
}

std::string formatWithin(double value, int decimals, double lower, double upper) {
  const double unit = std::pow(10.0, -decimals);
  double rounded = std::round(value / unit) * unit;
  if (rounded > upper) rounded = std::floor(upper / unit) * unit;
  if (rounded < lower) rounded = std::ceil(lower / unit) * unit;
  return formatFixed(rounded, decimals);
}

double degrees(double radians) {
  return radians * 180.0 / std::numbers::pi;
}

std::string formatAxisDegreesMm(const ProgramJoint& joint, double value, int decimals) {
  const double scale = joint.type == JointType::Prismatic ? 1000.0 : degrees(1.0);
  return formatWithin(value * scale, decimals, joint.lower * scale, joint.upper * scale);
}

std::vector<std::string> programHeaderLines(const RobotTrajectory& t,
                                            const PostProcessorSpecs& specs,
                                            const std::string& program, bool degreesUnits) {
  const ProgramHeader& h = t.header;
  std::vector<std::string> out;
  out.push_back(program + ": " + specs.controller + " program for robot '" + t.robot +
                "', written by Afford's " + specs.name + " post-processor");
  out.push_back("project " + h.project + ", run " + std::to_string(h.run) + ", seed " +
                std::to_string(h.seed) + ", cell " + h.cell);
  out.push_back("planner " + h.planner + ", optimizer " + h.optimizer + ", solved by Afford " +
                h.affordVersion);
  std::ostringstream d;
  d << "duration " << formatFixed(t.times.back(), 3) << " s, " << t.size() << " samples";
  out.push_back(d.str());
  for (std::size_t j = 0; j < t.joints.size(); ++j) {
    const ProgramJoint& pj = t.joints[j];
    const bool prismatic = pj.type == JointType::Prismatic;
    const double scale =
        prismatic ? (degreesUnits ? 1000.0 : 1.0) : (degreesUnits ? degrees(1.0) : 1.0);
    const std::string unit =
        prismatic ? (degreesUnits ? "mm" : "m") : (degreesUnits ? "deg" : "rad");
    std::ostringstream os;
    os << "axis " << j + 1 << ": " << pj.name << " [" << pj.lower * scale << ", "
       << pj.upper * scale << "] " << unit << ", max " << pj.velocityLimit * scale << " " << unit
       << "/s";
    out.push_back(os.str());
  }
  for (const ProgramEvent& e : t.events) {
    if (e.role == ProgramEvent::Role::Other) continue;
    std::ostringstream os;
    os << "t = " << formatFixed(e.time, 3) << " s: " << e.gripper << " "
       << (e.kind == GripperEvent::Kind::Close ? "closes on " : "opens from ") << e.handle;
    if (e.sync >= 0) os << " (sync point " << t.syncNames[std::size_t(e.sync)] << ")";
    out.push_back(os.str());
  }
  return out;
}

bool isIdentifier(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s.front()))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

std::string localName(const std::string& prefixed) {
  const auto slash = prefixed.rfind('/');
  return slash == std::string::npos ? prefixed : prefixed.substr(slash + 1);
}

}  // namespace afford
