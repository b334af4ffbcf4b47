#include "afford/planning/post_processor.hpp"

#include "afford/planning/program_steps.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace afford {

namespace {

std::vector<std::string> splitNames(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    out.push_back(b == std::string::npos ? std::string() : item.substr(b, e - b + 1));
  }
  return out;
}

std::string unitOf(const ProgramJoint& j) {
  return j.type == JointType::Prismatic ? "m" : "rad";
}

std::string sampleText(const RobotTrajectory& t, std::size_t k) {
  std::ostringstream os;
  os << "robot '" << t.robot << "', sample " << k << " (t = " << t.times[k] << " s)";
  return os.str();
}

void checkShape(const RobotTrajectory& t, const PostProcessorSpecs& specs) {
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("robot '" + t.robot + "': " + why);
  };
  const std::size_t n = t.joints.size();
  if (n < specs.minJoints || n > specs.maxJoints) {
    std::ostringstream os;
    os << "has " << n << " joints; the " << specs.name << " post-processor (" << specs.controller
       << ") takes ";
    if (specs.minJoints == specs.maxJoints)
      os << "exactly " << specs.minJoints;
    else if (n < specs.minJoints)
      os << "at least " << specs.minJoints;
    else
      os << "at most " << specs.maxJoints;
    if (!specs.jointLimitReason.empty()) os << " (" << specs.jointLimitReason << ")";
    throw bad(os.str());
  }
  for (const ProgramJoint& j : t.joints)
    if (j.type != JointType::Revolute && j.type != JointType::Prismatic)
      throw bad("joint '" + j.name + "' is " + toString(j.type) +
                "; controller axes are revolute or prismatic");
  if (t.times.empty()) throw bad("the trajectory has no sample");
  if (t.positions.size() != t.size() || t.velocities.size() != t.size() ||
      t.toolSpeeds.size() != t.size())
    throw bad("positions, velocities and tool speeds need one entry per sample");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t.times[k]) || (k == 0 ? t.times[k] != 0.0 : t.times[k] < t.times[k - 1]))
      throw std::invalid_argument(sampleText(t, k) + ": times must start at 0 and not decrease");
    if (t.positions[k].size() != n || t.velocities[k].size() != n)
      throw std::invalid_argument(sampleText(t, k) + ": a row without one value per joint");
  }
  double last = 0.0;
  for (std::size_t e = 0; e < t.events.size(); ++e) {
    const ProgramEvent& ev = t.events[e];
    if (ev.time < last || ev.startSample > ev.endSample || ev.endSample >= t.size() ||
        ev.duration < 0.0)
      throw bad("gripper event " + std::to_string(e) + " is out of order or out of range");
    if (ev.sync >= static_cast<int>(t.syncNames.size()))
      throw bad("gripper event " + std::to_string(e) + " names an unknown sync point");
    last = ev.time;
  }
}

void checkLimits(const RobotTrajectory& t) {
  for (std::size_t k = 0; k < t.size(); ++k)
    for (std::size_t j = 0; j < t.joints.size(); ++j) {
      const ProgramJoint& joint = t.joints[j];
      const double q = t.positions[k][j], v = t.velocities[k][j];
      std::ostringstream os;
      if (!std::isfinite(q) || !std::isfinite(v) || !std::isfinite(t.toolSpeeds[k])) {
        os << sampleText(t, k) << ": joint '" << joint.name << "' is not finite";
        throw std::invalid_argument(os.str());
      }
      if (q < joint.lower - 1e-9 || q > joint.upper + 1e-9) {
        os << sampleText(t, k) << ": joint '" << joint.name << "' = " << q << " " << unitOf(joint)
           << " is outside its limits [" << joint.lower << ", " << joint.upper
           << "]; the program would leave the range the run was planned in";
        throw std::invalid_argument(os.str());
      }
      if (std::abs(v) > joint.velocityLimit * (1.0 + 1e-6)) {
        os << sampleText(t, k) << ": joint '" << joint.name << "' moves at " << v << " "
           << unitOf(joint) << "/s, above its velocity limit " << joint.velocityLimit;
        throw std::invalid_argument(os.str());
      }
    }
}

}  // namespace

PostProcessor::PostProcessor(PostProcessorSpecs specs) : specs_(std::move(specs)) {
  declareParameter({"program_name",
                    ParameterType::Text,
                    std::string(),
                    0,
                    0,
                    {},
                    "identifier of the program and stem of its files (letters, digits, '_'; "
                    "starts with a letter); empty: the robot's name"});
  declareParameter({"sync_names",
                    ParameterType::Text,
                    std::string(),
                    0,
                    0,
                    {},
                    "comma-separated names of the synchronization points with other robots, in "
                    "time order (events where one robot's gripper acts on an object another "
                    "holds); empty or missing names: sync1, sync2, ..."});
}

std::string PostProcessor::programName(const std::string& robot) const {
  const std::string& given = parameters_.getText("program_name");
  if (!given.empty()) return given;
  std::string out;
  for (char c : robot) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (out.empty() || !std::isalpha(static_cast<unsigned char>(out.front()))) out = "p_" + out;
  return out;
}

std::vector<ProgramFile> PostProcessor::write(const RobotTrajectory& trajectory) const {
  checkShape(trajectory, specs_);
  checkLimits(trajectory);
  const std::string& given = parameters_.getText("program_name");
  if (!given.empty() && !isIdentifier(given))
    throw std::invalid_argument(
        "parameter 'program_name' = '" + given +
        "': not an identifier (letters, digits, '_'; starts with a letter)");
  RobotTrajectory named = trajectory;
  const std::string& syncText = parameters_.getText("sync_names");
  if (!syncText.empty()) {
    const std::vector<std::string> names = splitNames(syncText);
    if (names.size() > named.syncNames.size())
      throw std::invalid_argument("parameter 'sync_names' = '" + syncText + "' gives " +
                                  std::to_string(names.size()) + " names; the run has " +
                                  std::to_string(named.syncNames.size()) +
                                  " synchronization points");
    std::set<std::string> seen;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (names[k].empty()) continue;
      if (!isIdentifier(names[k]) || !seen.insert(names[k]).second)
        throw std::invalid_argument("parameter 'sync_names': '" + names[k] +
                                    "' is not an identifier or repeats another name");
      named.syncNames[k] = names[k];
    }
  }
  std::vector<ProgramFile> files = doWrite(named);
  if (files.empty()) throw std::logic_error("post-processor '" + specs_.name + "' wrote no file");
  std::set<std::string> names;
  for (const ProgramFile& f : files)
    if (f.name.empty() || f.name.find('/') != std::string::npos || f.name == "." ||
        f.name == ".." || !names.insert(f.name).second || f.content.empty())
      throw std::logic_error("post-processor '" + specs_.name + "' wrote a file named '" + f.name +
                             "' (empty, repeated, with a folder, or without content)");
  return files;
}

}  // namespace afford
