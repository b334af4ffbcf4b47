#include "afford/planning/segment_labels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "afford/model/kinematics.hpp"
#include "afford/planning/trajectory_sampling.hpp"

namespace afford {
namespace {

// The prefix of the part owning a frame ("box" for "box/base_link").
const std::string& partOfFrame(const Model& model, const std::string& frame) {
  const int part = model.frames.at(std::size_t(model.frameIndex(frame))).part;
  return model.parts.at(std::size_t(part)).prefix;
}

// The grasp a grasp or release transition makes or undoes: its chain's, or (a level-set or
// chain-less edge) the one gripper whose handle differs between the two grasp states.
std::optional<GraspPair> graspOf(const Graph& graph, const Transition& t) {
  if (t.chain >= 0) return graph.chain(t.chain).grasp;
  const State& from = graph.state(t.from);
  const State& to = graph.state(t.to);
  if (from.isWaypoint()) return from.waypointGrasp;
  if (to.isWaypoint()) return to.waypointGrasp;
  for (std::size_t g = 0; g < from.assignment.size() && g < to.assignment.size(); ++g)
    if (from.assignment[g] != to.assignment[g])
      return GraspPair{int(g), std::max(from.assignment[g], to.assignment[g])};
  return std::nullopt;
}

std::string objectOf(const Model& model, const GraspPair& grasp) {
  return partOfFrame(model, model.handles.at(std::size_t(grasp.handle)).link);
}

std::string shortName(const std::string& name) {
  const auto slash = name.rfind('/');
  return plainName(slash == std::string::npos ? name : name.substr(slash + 1));
}

// The world points of a contact's polygons, one list per polygon.
std::vector<std::vector<Vector3>> worldPolygons(const Model& model, const Data& data,
                                                const ContactAnnotation& contact) {
  const SE3& oMl = data.oMf.at(std::size_t(model.frameIndex(contact.link)));
  std::vector<std::vector<Vector3>> out;
  for (const auto& polygon : contact.polygons) {
    std::vector<Vector3> points;
    for (int i : polygon) points.push_back(oMl.act(contact.points.at(std::size_t(i))));
    if (points.size() >= 3) out.push_back(std::move(points));
  }
  return out;
}

double distanceToSegment(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 ab = b - a;
  const double n2 = ab.squaredNorm();
  const double s = n2 > 0.0 ? std::clamp((p - a).dot(ab) / n2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

// Distance from p to a planar convex polygon (its interior included).
double distanceToPolygon(const Vector3& p, const std::vector<Vector3>& polygon) {
  Vector3 normal = Vector3::Zero();
  for (std::size_t k = 0; k < polygon.size(); ++k)
    normal += polygon[k].cross(polygon[(k + 1) % polygon.size()]);  // Newell
  double best = std::numeric_limits<double>::infinity();
  if (normal.norm() > 0.0) {
    normal.normalize();
    const double height = (p - polygon[0]).dot(normal);
    const Vector3 projected = p - height * normal;
    bool inside = true;
    for (std::size_t k = 0; k < polygon.size() && inside; ++k) {
      const Vector3& a = polygon[k];
      const Vector3& b = polygon[(k + 1) % polygon.size()];
      inside = (b - a).cross(projected - a).dot(normal) >= 0.0;
    }
    if (inside) best = std::abs(height);
  }
  for (std::size_t k = 0; k < polygon.size(); ++k)
    best = std::min(best, distanceToSegment(p, polygon[k], polygon[(k + 1) % polygon.size()]));
  return best;
}

// The contacts an object can be placed on: those of non-robot parts other than the object
// (as the graph factory takes them).
std::vector<const ContactAnnotation*> supportsOf(const Model& model, const std::string& object) {
  std::vector<const ContactAnnotation*> out;
  for (const ContactAnnotation& c : model.contacts) {
    const int part = model.frames.at(std::size_t(model.frameIndex(c.link))).part;
    const Part& p = model.parts.at(std::size_t(part));
    if (p.prefix != object && p.kind != PartKind::Robot) out.push_back(&c);
  }
  return out;
}

// The support nearest to the object's own contact surfaces at q (the vertices of its polygons).
const ContactAnnotation* supportUnder(const Model& model, const std::string& object,
                                      const Vector* q) {
  const std::vector<const ContactAnnotation*> supports = supportsOf(model, object);
  if (supports.size() == 1) return supports.front();
  if (supports.empty() || !q) return nullptr;
  Data data(model);
  framesForwardKinematics(model, data, *q);
  std::vector<Vector3> own;
  for (const ContactAnnotation& c : model.contacts)
    if (partOfFrame(model, c.link) == object)
      for (const auto& polygon : worldPolygons(model, data, c))
        own.insert(own.end(), polygon.begin(), polygon.end());
  if (own.empty()) return nullptr;
  const ContactAnnotation* best = nullptr;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (const ContactAnnotation* s : supports)
    for (const auto& polygon : worldPolygons(model, data, *s))
      for (const Vector3& p : own) {
        const double d = distanceToPolygon(p, polygon);
        if (d < bestDistance) bestDistance = d, best = s;
      }
  return best;
}

std::string heldObjects(const Model& model, const State& state) {
  std::vector<std::string> objects;
  for (int h : state.assignment) {
    if (h < 0) continue;
    const std::string o = partOfFrame(model, model.handles.at(std::size_t(h)).link);
    if (std::find(objects.begin(), objects.end(), o) == objects.end()) objects.push_back(o);
  }
  std::string out;
  for (std::size_t k = 0; k < objects.size(); ++k)
    out += (k == 0 ? "" : k + 1 == objects.size() ? " and " : ", ") + plainName(objects[k]);
  return out;
}

}  // namespace

std::string plainName(const std::string& name) {
  std::string out = name;
  std::replace(out.begin(), out.end(), '/', ' ');
  std::replace(out.begin(), out.end(), '_', ' ');
  return out;
}

std::vector<std::string> segmentLabels(const Graph& graph,
                                       const std::vector<TransitionIndex>& transitions,
                                       const std::vector<Vector>& ends) {
  const Model& model = graph.model();
  if (!ends.empty() && ends.size() != transitions.size())
    throw std::invalid_argument("segmentLabels: " + std::to_string(ends.size()) +
                                " end configurations for " + std::to_string(transitions.size()) +
                                " segments (expected as many, or none)");
  for (std::size_t k = 0; k < transitions.size(); ++k) {
    const TransitionIndex t = transitions[k];
    if (t < -1 || t >= int(graph.transitions().size()))
      throw std::invalid_argument("segmentLabels: segment " + std::to_string(k) +
                                  " follows transition " + std::to_string(t) + ", the graph has " +
                                  std::to_string(graph.transitions().size()));
    if (!ends.empty() && ends[k].size() != model.nq)
      throw std::invalid_argument("segmentLabels: the end configuration of segment " +
                                  std::to_string(k) + " has " + std::to_string(ends[k].size()) +
                                  " values, the model has nq = " + std::to_string(model.nq));
  }

  std::vector<std::string> labels(transitions.size());
  bool released = false;
  for (std::size_t k = 0; k < transitions.size(); ++k) {
    if (transitions[k] < 0) {
      labels[k] = "move";
      continue;
    }
    const Transition& t = graph.transition(transitions[k]);
    const State& from = graph.state(t.from);
    switch (t.kind) {
      case TransitionKind::Transit: {
        std::optional<GraspPair> next;
        for (std::size_t j = k + 1; j < transitions.size() && !next; ++j)
          if (transitions[j] >= 0 && graph.transition(transitions[j]).kind == TransitionKind::Grasp)
            next = graspOf(graph, graph.transition(transitions[j]));
        labels[k] = next       ? "approach " + plainName(objectOf(model, *next))
                    : released ? std::string("retreat")
                               : std::string("move");
        break;
      }
      case TransitionKind::Transfer: {
        const std::string held = heldObjects(model, from);
        labels[k] = held.empty() ? std::string("move") : "carry " + held;
        break;
      }
      case TransitionKind::Grasp: {
        const std::optional<GraspPair> g = graspOf(graph, t);
        const std::string object = g ? plainName(objectOf(model, *g)) : std::string("object");
        const bool closed = from.waypoint == WaypointKind::GraspWhilePlaced ||
                            from.waypoint == WaypointKind::Preplace;
        labels[k] = closed ? "lift " + object
                    : g    ? "grasp " + object + " by " +
                              shortName(model.handles.at(std::size_t(g->handle)).name)
                        : "grasp " + object;
        break;
      }
      case TransitionKind::Release: {
        released = true;
        const std::optional<GraspPair> g = graspOf(graph, t);
        const std::string objectPrefix = g ? objectOf(model, *g) : std::string();
        const std::string object = g ? plainName(objectPrefix) : std::string("object");
        if (from.waypoint == WaypointKind::Pregrasp) {
          labels[k] = "retreat from " + object;
        } else if (from.waypoint == WaypointKind::GraspWhilePlaced) {
          labels[k] = "release " + object;
        } else {
          const ContactAnnotation* support =
              g ? supportUnder(model, objectPrefix, ends.empty() ? nullptr : &ends[k]) : nullptr;
          labels[k] = "place " + object + (support ? " on " + plainName(support->name) : "");
        }
        break;
      }
    }
  }
  return labels;
}

std::vector<std::string> segmentLabels(const Graph& graph,
                                       const std::vector<std::string>& transitionNames,
                                       const std::vector<Vector>& ends) {
  std::vector<TransitionIndex> indices;
  indices.reserve(transitionNames.size());
  for (const std::string& name : transitionNames) {
    const std::optional<TransitionIndex> t =
        name.empty() ? std::nullopt : graph.findTransition(name);
    indices.push_back(t ? *t : -1);
  }
  return segmentLabels(graph, indices, ends);
}

namespace {

// The first sample of each segment of `data`, in order, and the end (one past the last).
std::vector<std::size_t> segmentStarts(const TrajectoryExport& data) {
  if (data.segments.size() != data.size() || data.transitions.size() != data.size() ||
      data.configurations.size() != data.size())
    throw std::invalid_argument("segment labels: the trajectory has " +
                                std::to_string(data.size()) + " times but " +
                                std::to_string(data.segments.size()) + " segments, " +
                                std::to_string(data.transitions.size()) + " transitions and " +
                                std::to_string(data.configurations.size()) + " configurations");
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < data.size(); ++i)
    if (i == 0 || data.segments[i] != data.segments[i - 1]) starts.push_back(i);
  starts.push_back(data.size());
  return starts;
}

}  // namespace

std::vector<std::string> sampleLabels(const Graph& graph, const TrajectoryExport& data) {
  const std::vector<std::size_t> starts = segmentStarts(data);
  std::vector<std::string> names;
  std::vector<Vector> ends;
  for (std::size_t k = 0; k + 1 < starts.size(); ++k) {
    names.push_back(data.transitions[starts[k]]);
    const std::vector<double>& q = data.configurations[starts[k + 1] - 1];
    ends.push_back(Eigen::Map<const Vector>(q.data(), Eigen::Index(q.size())));
  }
  const std::vector<std::string> labels = segmentLabels(graph, names, ends);
  std::vector<std::string> out(data.size());
  for (std::size_t k = 0; k + 1 < starts.size(); ++k)
    for (std::size_t i = starts[k]; i < starts[k + 1]; ++i) out[i] = labels[k];
  return out;
}

std::vector<std::string> eventSteps(const Graph& graph, const TrajectoryExport& data) {
  const std::vector<std::string> labels = sampleLabels(graph, data);
  std::vector<std::string> out;
  constexpr double kEps = 1e-9;
  for (const TrajectoryEventExport& e : data.events) {
    std::optional<std::size_t> sample;
    if (e.kind == GripperEvent::Kind::Close) {
      for (std::size_t i = 0; i < data.size() && data.times[i] < e.time - kEps; ++i) sample = i;
    } else {
      for (std::size_t i = data.size(); i-- > 0 && data.times[i] > e.time + e.duration + kEps;)
        sample = i;
    }
    // An event at the very start or end: the sample nearest to it.
    if (!sample && data.size() > 0)
      sample = e.kind == GripperEvent::Kind::Close ? 0 : data.size() - 1;
    out.push_back(sample ? labels[*sample] : std::string());
  }
  return out;
}

std::size_t sampleAt(const TrajectoryExport& data, double time) {
  return sampleIndexAt(data.times, time);
}

std::vector<std::string> distinctSteps(const std::vector<std::string>& labels) {
  std::vector<std::string> out;
  for (const std::string& l : labels)
    if (out.empty() || out.back() != l) out.push_back(l);
  return out;
}

}  // namespace afford
