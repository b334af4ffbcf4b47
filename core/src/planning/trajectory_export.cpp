#include "afford/planning/trajectory_export.hpp"

#include <charconv>
#include <cmath>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

#include "afford/graph/graph.hpp"
#include "afford/io/import_error.hpp"

namespace afford {
using nlohmann::json;

namespace {

constexpr const char* kFormat = "afford-trajectory";
constexpr int kVersion = 1;

/// Shortest text that reads back as the same double.
std::string number(double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ptr);
}

/// A CSV field, quoted (RFC 4180) when it holds a separator, a quote or a line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void checkInvariants(const TrajectoryExport& d) {
  const std::size_t n = d.times.size();
  if (d.configurations.size() != n || d.segments.size() != n || d.transitions.size() != n)
    throw std::invalid_argument("trajectory export: " + std::to_string(n) + " times but " +
                                std::to_string(d.configurations.size()) + " configurations, " +
                                std::to_string(d.segments.size()) + " segments and " +
                                std::to_string(d.transitions.size()) +
                                " transitions; give one of each per sample");
  for (std::size_t k = 0; k < n; ++k) {
    if (d.configurations[k].size() != d.coordinateNames.size())
      throw std::invalid_argument("trajectory export: sample " + std::to_string(k) + " has " +
                                  std::to_string(d.configurations[k].size()) + " values for " +
                                  std::to_string(d.coordinateNames.size()) + " coordinates");
    if (!std::isfinite(d.times[k]) || (k > 0 && d.times[k] < d.times[k - 1]))
      throw std::invalid_argument("trajectory export: time " + number(d.times[k]) + " of sample " +
                                  std::to_string(k) + " is not finite or goes back in time");
  }
}

json eventJson(const TrajectoryEventExport& e) {
  return json{{"time", e.time},
              {"duration", e.duration},
              {"kind", toString(e.kind)},
              {"gripper", e.gripper},
              {"handle", e.handle}};
}

/// Typed access to a parsed document, with the JSON path of every value in messages.
class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw ImportError(SourceLocation{source_, 0, path}, message);
  }

  const json& field(const json& object, const char* key, const std::string& path) const {
    const std::string at = path.empty() ? key : path + "." + key;
    if (!object.is_object()) fail(path, "expected an object");
    const auto it = object.find(key);
    if (it == object.end()) fail(at, "missing field '" + std::string(key) + "'");
    return *it;
  }

  std::string text(const json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, "expected a string, got " + std::string(v.type_name()));
    return v.get<std::string>();
  }

  double number(const json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, "expected a number, got " + std::string(v.type_name()));
    return v.get<double>();
  }

  template <class Int>
  Int integer(const json& v, const std::string& path) const {
    if (!v.is_number_integer())
      fail(path, "expected an integer, got " + std::string(v.type_name()));
    if constexpr (std::is_unsigned_v<Int>) {
      if (!v.is_number_unsigned()) fail(path, "expected a non-negative integer");
    }
    return v.get<Int>();
  }

  const json& array(const json& v, const std::string& path) const {
    if (!v.is_array()) fail(path, "expected an array, got " + std::string(v.type_name()));
    return v;
  }

 private:
  std::string source_;
};

}  // namespace

namespace {

// "<joint>" for one-coordinate joints, "<joint>.<role>" otherwise (docs/trajectory-format.md).
std::vector<std::string> coordinateNames(const Model& model, bool velocity) {
  static const std::vector<const char*> kNone = {""};
  static const std::vector<const char*> kContinuousQ = {".cos", ".sin"};
  static const std::vector<const char*> kPlanarQ = {".x", ".y", ".cos", ".sin"};
  static const std::vector<const char*> kFloatingQ = {".x", ".y", ".z", ".qx", ".qy", ".qz", ".qw"};
  static const std::vector<const char*> kPlanarV = {".vx", ".vy", ".wz"};
  static const std::vector<const char*> kFloatingV = {".vx", ".vy", ".vz", ".wx", ".wy", ".wz"};
  std::vector<std::string> names(static_cast<std::size_t>(velocity ? model.nv : model.nq));
  for (std::size_t j = 1; j < model.joints.size(); ++j) {
    const Joint& joint = model.joints[j];
    const int n = velocity ? joint.nv : joint.nq;
    if (n == 0) continue;  // fixed, and mimic joints that follow their master
    const std::vector<const char*>* suffixes = &kNone;
    switch (joint.type) {
      case JointType::Continuous:
        suffixes = velocity ? &kNone : &kContinuousQ;
        break;
      case JointType::Planar:
        suffixes = velocity ? &kPlanarV : &kPlanarQ;
        break;
      case JointType::Floating:
        suffixes = velocity ? &kFloatingV : &kFloatingQ;
        break;
      default:
        break;
    }
    const int start = velocity ? joint.idxV : joint.idxQ;
    for (int k = 0; k < n; ++k) names.at(start + k) = joint.name + suffixes->at(k);
  }
  return names;
}

}  // namespace

std::vector<std::string> configurationCoordinateNames(const Model& model) {
  return coordinateNames(model, false);
}

std::vector<std::string> velocityCoordinateNames(const Model& model) {
  return coordinateNames(model, true);
}

TrajectoryExport makeTrajectoryExport(const Trajectory& trajectory, const Model& model,
                                      const Graph& graph, const TrajectoryMetadata& metadata) {
  TrajectoryExport out;
  out.metadata = metadata;
  out.coordinateNames = configurationCoordinateNames(model);
  out.times = trajectory.times;
  out.segments = trajectory.segments;
  out.duration = trajectory.duration;
  out.configurations.reserve(trajectory.size());
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const Vector& q = trajectory.configurations.at(k);
    if (q.size() != model.nq)
      throw std::invalid_argument("trajectory sample " + std::to_string(k) + " has " +
                                  std::to_string(q.size()) +
                                  " values, the model nq = " + std::to_string(model.nq));
    out.configurations.emplace_back(q.data(), q.data() + q.size());
    const int t = trajectory.transitions.at(k);
    if (t >= static_cast<int>(graph.transitions().size()))
      throw std::invalid_argument("trajectory sample " + std::to_string(k) + ": transition " +
                                  std::to_string(t) + " is not a transition of the graph");
    out.transitions.push_back(t >= 0 ? graph.transition(t).name : std::string());
  }
  for (const GripperEvent& e : trajectory.events) {
    if (e.gripper < 0 || e.gripper >= static_cast<int>(model.grippers.size()) || e.handle < 0 ||
        e.handle >= static_cast<int>(model.handles.size()))
      throw std::invalid_argument("gripper event at t = " + number(e.time) + ": gripper " +
                                  std::to_string(e.gripper) + " or handle " +
                                  std::to_string(e.handle) + " is not of the model");
    out.events.push_back(TrajectoryEventExport{
        e.time, e.duration, e.kind, model.grippers[e.gripper].name, model.handles[e.handle].name});
  }
  return out;
}

void writeTrajectoryJson(std::ostream& out, const TrajectoryExport& d) {
  checkInvariants(d);
  const TrajectoryMetadata& m = d.metadata;
  const json metadata{{"cell", m.cell},
                      {"planner", m.planner},
                      {"optimizer", m.optimizer},
                      {"seed", m.seed},
                      {"afford_version", m.affordVersion}};
  // One sample or event per line: readable, and diffs of two runs line up.
  out << "{\n  \"format\": " << json(kFormat).dump() << ",\n  \"version\": " << kVersion
      << ",\n  \"metadata\": " << metadata.dump()
      << ",\n  \"coordinates\": " << json(d.coordinateNames).dump()
      << ",\n  \"duration\": " << json(d.duration).dump() << ",\n  \"samples\": [";
  for (std::size_t k = 0; k < d.size(); ++k) {
    const json sample{{"time", d.times[k]},
                      {"segment", d.segments[k]},
                      {"transition", d.transitions[k]},
                      {"q", d.configurations[k]}};
    out << (k == 0 ? "\n    " : ",\n    ") << sample.dump();
  }
  out << (d.size() ? "\n  ]" : "]") << ",\n  \"events\": [";
  for (std::size_t k = 0; k < d.events.size(); ++k)
    out << (k == 0 ? "\n    " : ",\n    ") << eventJson(d.events[k]).dump();
  out << (d.events.empty() ? "]" : "\n  ]") << "\n}\n";
}

TrajectoryExport readTrajectoryJson(std::istream& in, const std::string& sourceName) {
  const JsonReader r(sourceName);
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::parse_error& e) {
    r.fail("", std::string("malformed JSON: ") + e.what());
  }
  if (!doc.is_object()) r.fail("", "expected a JSON object");
  if (r.text(r.field(doc, "format", ""), "format") != kFormat)
    r.fail("format", std::string("not an Afford trajectory (expected \"") + kFormat + "\")");
  if (const int v = r.integer<int>(r.field(doc, "version", ""), "version"); v != kVersion)
    r.fail("version", "version " + std::to_string(v) + " is not supported (this Afford reads " +
                          std::to_string(kVersion) + ")");
  TrajectoryExport d;
  const json& m = r.field(doc, "metadata", "");
  d.metadata.cell = r.text(r.field(m, "cell", "metadata"), "metadata.cell");
  d.metadata.planner = r.text(r.field(m, "planner", "metadata"), "metadata.planner");
  d.metadata.optimizer = r.text(r.field(m, "optimizer", "metadata"), "metadata.optimizer");
  d.metadata.seed = r.integer<std::uint64_t>(r.field(m, "seed", "metadata"), "metadata.seed");
  d.metadata.affordVersion =
      r.text(r.field(m, "afford_version", "metadata"), "metadata.afford_version");
  const json& names = r.array(r.field(doc, "coordinates", ""), "coordinates");
  for (std::size_t i = 0; i < names.size(); ++i)
    d.coordinateNames.push_back(r.text(names[i], "coordinates[" + std::to_string(i) + "]"));
  d.duration = r.number(r.field(doc, "duration", ""), "duration");
  const json& samples = r.array(r.field(doc, "samples", ""), "samples");
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const std::string p = "samples[" + std::to_string(k) + "]";
    const json& s = samples[k];
    const double t = r.number(r.field(s, "time", p), p + ".time");
    if (!d.times.empty() && t < d.times.back()) r.fail(p + ".time", "time goes back");
    d.times.push_back(t);
    d.segments.push_back(r.integer<int>(r.field(s, "segment", p), p + ".segment"));
    d.transitions.push_back(r.text(r.field(s, "transition", p), p + ".transition"));
    const json& q = r.array(r.field(s, "q", p), p + ".q");
    if (q.size() != d.coordinateNames.size())
      r.fail(p + ".q", std::to_string(q.size()) + " values for " +
                           std::to_string(d.coordinateNames.size()) + " coordinates");
    std::vector<double>& row = d.configurations.emplace_back();
    for (std::size_t i = 0; i < q.size(); ++i)
      row.push_back(r.number(q[i], p + ".q[" + std::to_string(i) + "]"));
  }
  const json& events = r.array(r.field(doc, "events", ""), "events");
  for (std::size_t k = 0; k < events.size(); ++k) {
    const std::string p = "events[" + std::to_string(k) + "]";
    const json& e = events[k];
    TrajectoryEventExport ev;
    ev.time = r.number(r.field(e, "time", p), p + ".time");
    ev.duration = r.number(r.field(e, "duration", p), p + ".duration");
    const std::string kind = r.text(r.field(e, "kind", p), p + ".kind");
    if (kind != "close" && kind != "open")
      r.fail(p + ".kind", "kind '" + kind + "' is neither \"close\" nor \"open\"");
    ev.kind = kind == "close" ? GripperEvent::Kind::Close : GripperEvent::Kind::Open;
    ev.gripper = r.text(r.field(e, "gripper", p), p + ".gripper");
    ev.handle = r.text(r.field(e, "handle", p), p + ".handle");
    d.events.push_back(std::move(ev));
  }
  return d;
}

void writeTrajectoryCsv(std::ostream& out, const TrajectoryExport& d) {
  checkInvariants(d);
  out << "time,segment,transition";
  for (const std::string& name : d.coordinateNames) out << ',' << csvField(name);
  out << '\n';
  for (std::size_t k = 0; k < d.size(); ++k) {
    out << number(d.times[k]) << ',' << d.segments[k] << ',' << csvField(d.transitions[k]);
    for (double v : d.configurations[k]) out << ',' << number(v);
    out << '\n';
  }
}

namespace {
void writeEvents(std::ostream& out, const TrajectoryExport& d,
                 const std::vector<std::string>* steps) {
  out << "time,duration,kind,gripper,handle" << (steps ? ",step" : "") << '\n';
  for (std::size_t k = 0; k < d.events.size(); ++k) {
    const TrajectoryEventExport& e = d.events[k];
    out << number(e.time) << ',' << number(e.duration) << ',' << toString(e.kind) << ','
        << csvField(e.gripper) << ',' << csvField(e.handle);
    if (steps) out << ',' << csvField((*steps)[k]);
    out << '\n';
  }
}
}  // namespace

void writeGripperEventsCsv(std::ostream& out, const TrajectoryExport& d) {
  writeEvents(out, d, nullptr);
}

void writeGripperEventsCsv(std::ostream& out, const TrajectoryExport& d,
                           const std::vector<std::string>& steps) {
  if (steps.size() != d.events.size())
    throw std::invalid_argument("writeGripperEventsCsv: " + std::to_string(steps.size()) +
                                " steps for " + std::to_string(d.events.size()) + " events");
  writeEvents(out, d, &steps);
}

}  // namespace afford
