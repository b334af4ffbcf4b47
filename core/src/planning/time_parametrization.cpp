#include "afford/planning/time_parametrization.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/path.hpp"
#include "finger_motion.hpp"

// TOPP-lite (see docs/post-processing.md). Per run of samples between two stops, with path
// parameter s, sample spacing Δs_k, tangent q'_k and curvature q''_k by finite differences on
// the Lie group, and x = ṡ²:
//   maximum velocity curve  x_k ≤ min( ṡcap², min_j (vmax_j / |q'_kj|)², ½ min_j amax_j / |q''_kj|
//   ) admissible ṡ̈             u_k(x) = min( s̈cap, min_j (amax_j − |q''_kj| x) / |q'_kj| ) forward
//   x_{k+1} = min(xmax_{k+1}, x_k + 2 u_k(x_k) Δs_k),   x_0 = 0 backward                 x_k =
//   min(x_k, x_{k+1} + 2 u_{k+1}(x_{k+1}) Δs_k), x_m = 0 time                     Δt_k = 2 Δs_k /
//   (ṡ_k + ṡ_{k+1})   (exact for constant s̈)
// then the sampled profile is checked (v_k = q'_k ṡ_k, finite-difference accelerations) and
// repaired by lowering the caps where it exceeds a limit; a final uniform slow-down enforces
// the guarantee if repairs did not converge.

namespace afford {

const char* toString(GripperEvent::Kind kind) {
  return kind == GripperEvent::Kind::Close ? "close" : "open";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinSpacing = 1e-12;

struct Sample {
  Vector q;
  double s = 0.0;  // global path parameter
  int segment = -1;
  int transition = -1;
};

// Grasps held along a motion labelled t: its containing state's assignment (waypoint states
// that hold the grasp being made or released add it).
std::vector<int> heldGrasps(const Graph& graph, int t) {
  const State& s = graph.state(graph.transition(t).containingState);
  std::vector<int> a = s.assignment;
  if ((s.waypoint == WaypointKind::GraspWhilePlaced || s.waypoint == WaypointKind::Preplace) &&
      s.waypointGrasp.gripper >= 0) {
    if (static_cast<int>(a.size()) <= s.waypointGrasp.gripper)
      a.resize(s.waypointGrasp.gripper + 1, -1);
    a[s.waypointGrasp.gripper] = s.waypointGrasp.handle;
  }
  return a;
}

class RunProfile {
 public:
  RunProfile(const Model& model, const std::vector<Sample>& samples, std::size_t begin,
             std::size_t end, const Vector& vmax, const Vector& amax,
             const TimeParametrizationOptions& o)
      : vmax_(vmax), amax_(amax), o_(o) {
    const std::size_t n = end - begin;
    ds_.resize(n > 0 ? n - 1 : 0);
    for (std::size_t k = 0; k + 1 < n; ++k)
      ds_[k] = samples[begin + k + 1].s - samples[begin + k].s;
    // Chord derivatives d_k = (q_{k+1} ⊖ q_k) / Δs_k.
    std::vector<Vector> chord(ds_.size());
    for (std::size_t k = 0; k < ds_.size(); ++k)
      chord[k] = difference(model, samples[begin + k].q, samples[begin + k + 1].q) / ds_[k];
    d1_.assign(n, Vector::Zero(model.nv));
    d2_.assign(n, Vector::Zero(model.nv));
    for (std::size_t k = 0; k < n; ++k) {
      if (ds_.empty()) break;
      if (k == 0) {
        d1_[k] = chord.front();
      } else if (k + 1 == n) {
        d1_[k] = chord.back();
      } else {
        d1_[k] = difference(model, samples[begin + k - 1].q, samples[begin + k + 1].q) /
                 (ds_[k - 1] + ds_[k]);
        d2_[k] = (chord[k] - chord[k - 1]) / (0.5 * (ds_[k - 1] + ds_[k]));
      }
    }
    if (n >= 3) {
      d2_.front() = d2_[1];
      d2_.back() = d2_[n - 2];
    }
    xmax_.assign(n, o.maxParameterVelocity * o.maxParameterVelocity);
    for (std::size_t k = 0; k < n; ++k)
      for (int j = 0; j < model.nv; ++j) {
        const double a1 = std::abs(d1_[k][j]), a2 = std::abs(d2_[k][j]);
        if (a1 > 0 && std::isfinite(vmax_[j]))
          xmax_[k] = std::min(xmax_[k], (vmax_[j] / a1) * (vmax_[j] / a1));
        if (a2 > 0 && std::isfinite(amax_[j])) xmax_[k] = std::min(xmax_[k], 0.5 * amax_[j] / a2);
      }
    if (n > 0) xmax_.front() = xmax_.back() = 0.0;
  }

  // Forward / backward passes under the current caps; then check-and-repair.
  void solve() {
    for (int it = 0;; ++it) {
      passes();
      if (!repair() || it >= o_.repairIterations) break;
    }
  }

  std::size_t size() const { return d1_.size(); }
  double sdot(std::size_t k) const { return std::sqrt(std::max(0.0, x_[k])); }
  double dt(std::size_t k) const {
    const double sum = sdot(k) + sdot(k + 1);
    return sum > 0 ? 2.0 * ds_[k] / sum : 0.0;
  }
  Vector velocity(std::size_t k) const { return d1_[k] * sdot(k); }

 private:
  double umax(std::size_t k, double x) const {
    double u = o_.maxParameterAcceleration;
    for (int j = 0; j < d1_[k].size(); ++j) {
      if (!std::isfinite(amax_[j])) continue;
      const double a1 = std::abs(d1_[k][j]);
      if (a1 <= 0) continue;
      u = std::min(u, (amax_[j] - std::abs(d2_[k][j]) * x) / a1);
    }
    return std::max(u, 0.0);
  }

  void passes() {
    const std::size_t n = size();
    x_.assign(n, 0.0);
    if (n == 0) return;
    for (std::size_t k = 0; k + 1 < n; ++k)
      x_[k + 1] = std::min(xmax_[k + 1], x_[k] + 2.0 * umax(k, x_[k]) * ds_[k]);
    x_.back() = 0.0;
    for (std::size_t k = n - 1; k-- > 0;)
      x_[k] = std::min(x_[k], x_[k + 1] + 2.0 * umax(k + 1, x_[k + 1]) * ds_[k]);
  }

  // Lowers the caps of both ends of every interval whose finite-difference acceleration
  // exceeds a limit by r (scaling x by 1/r divides that acceleration by r). True when any did.
  bool repair() {
    bool changed = false;
    for (std::size_t k = 0; k + 1 < size(); ++k) {
      const double h = dt(k);
      if (h <= 0) continue;
      const Vector v0 = velocity(k), v1 = velocity(k + 1);
      double r = 0.0;
      for (int j = 0; j < v0.size(); ++j)
        if (std::isfinite(amax_[j])) r = std::max(r, std::abs(v1[j] - v0[j]) / (amax_[j] * h));
      if (r > 1.0 + 1e-12) {
        const double f = 1.0 / (r * (1.0 + 1e-9));
        xmax_[k] = std::min(xmax_[k], x_[k] * f);
        xmax_[k + 1] = std::min(xmax_[k + 1], x_[k + 1] * f);
        changed = true;
      }
    }
    return changed;
  }

  const Vector& vmax_;
  const Vector& amax_;
  const TimeParametrizationOptions& o_;
  std::vector<double> ds_;
  std::vector<Vector> d1_, d2_;
  std::vector<double> xmax_, x_;
};

void checkOptions(const TimeParametrizationOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("time parametrization: ") + name +
                                  " must be positive and finite, got " + std::to_string(v));
  };
  positive(o.step, "step");
  positive(o.defaultAcceleration, "defaultAcceleration");
  positive(o.velocityScale, "velocityScale");
  positive(o.accelerationScale, "accelerationScale");
  positive(o.maxParameterVelocity, "maxParameterVelocity");
  positive(o.maxParameterAcceleration, "maxParameterAcceleration");
  if (!(o.gripperCloseDuration >= 0) || !(o.gripperOpenDuration >= 0))
    throw std::invalid_argument("time parametrization: gripper durations must be >= 0");
  if (o.fingerSamples < 1)
    throw std::invalid_argument("time parametrization: finger samples " +
                                std::to_string(o.fingerSamples) + " (must be >= 1)");
}

}  // namespace

void effectiveLimits(const Model& model, const TimeParametrizationOptions& o, Vector& velocity,
                     Vector& acceleration) {
  velocity = Vector::Constant(model.nv, kInf);
  acceleration = Vector::Constant(model.nv, kInf);
  for (int j = 0; j < model.nv; ++j) {
    const double v = j < model.velocityLimit.size() ? model.velocityLimit[j] : kInf;
    const double a = j < model.accelerationLimit.size() ? model.accelerationLimit[j] : kInf;
    // URDF files often write velocity="0" for "unspecified": non-positive means no limit.
    if (v > 0 && std::isfinite(v)) {
      velocity[j] = v * o.velocityScale;
      acceleration[j] =
          (a > 0 && std::isfinite(a) ? a : o.defaultAcceleration) * o.accelerationScale;
    } else if (a > 0 && std::isfinite(a)) {
      acceleration[j] = a * o.accelerationScale;
    }
  }
}

Trajectory timeParametrize(const PathVector& input, const Graph* graph,
                           const TimeParametrizationOptions& o) {
  checkOptions(o);
  const PathVector::Ptr path = input.flatten();
  const Model& model = path->model();
  Vector vmax, amax;
  effectiveLimits(model, o, vmax, amax);

  const std::size_t nseg = path->numSegments();
  for (std::size_t i = 0; i < nseg; ++i) {
    const int t = path->segment(i)->transition();
    if (graph && (t < -1 || t >= static_cast<int>(graph->transitions().size())))
      throw std::invalid_argument("time parametrization: segment " + std::to_string(i) +
                                  " has label " + std::to_string(t) +
                                  ", not a transition of the graph");
  }

  // Samples, and the runs between stops with the events at each stop.
  std::vector<Sample> samples;
  std::vector<std::size_t> runBegin{0};
  std::vector<std::vector<GripperEvent>> stopEvents;  // per run boundary
  PathWorkspace workspace;
  for (std::size_t i = 0; i < nseg; ++i) {
    const Path& seg = *path->segment(i);
    const int label = seg.transition();
    bool stop = false;
    std::vector<GripperEvent> events;
    if (i > 0 && graph) {
      const int prev = path->segment(i - 1)->transition();
      if (prev >= 0 && label >= 0) {
        stop = graph->transition(prev).kind != graph->transition(label).kind;
        std::vector<int> a = heldGrasps(*graph, prev), b = heldGrasps(*graph, label);
        const std::size_t ng = std::max(a.size(), b.size());
        a.resize(ng, -1);
        b.resize(ng, -1);
        // A dwell lasts at least as long as the gripper's fingers take within their limits.
        const auto dwell = [&](std::size_t g, double configured) {
          return std::max(configured,
                          detail::fingerMotionDuration(model, static_cast<int>(g), vmax, amax));
        };
        for (std::size_t g = 0; g < ng; ++g)
          if (a[g] != b[g] && a[g] >= 0)
            events.push_back({0.0, dwell(g, o.gripperOpenDuration), static_cast<int>(g), a[g],
                              GripperEvent::Kind::Open});
        for (std::size_t g = 0; g < ng; ++g)
          if (a[g] != b[g] && b[g] >= 0)
            events.push_back({0.0, dwell(g, o.gripperCloseDuration), static_cast<int>(g), b[g],
                              GripperEvent::Kind::Close});
        stop = stop || !events.empty();
      }
    }
    if (stop) {
      runBegin.push_back(samples.size());
      stopEvents.push_back(std::move(events));
    }
    const int n = std::max(1, static_cast<int>(std::ceil(seg.length() / o.step - 1e-9)));
    for (int k = (i == 0 || stop) ? 0 : 1; k <= n; ++k) {
      const double t = k == n ? seg.length() : seg.length() * k / n;
      Sample sm;
      sm.s = path->segmentStart(i) + t;
      sm.segment = static_cast<int>(i);
      sm.transition = label;
      // Merge samples closer than kMinSpacing within a run (zero-length segments).
      if (samples.size() > runBegin.back() && sm.s - samples.back().s < kMinSpacing) continue;
      if (!seg.eval(t, sm.q, &workspace))
        throw std::invalid_argument("time parametrization: segment " + std::to_string(i) +
                                    " cannot be evaluated at t = " + std::to_string(t));
      samples.push_back(std::move(sm));
    }
  }
  runBegin.push_back(samples.size());

  // Time gaps before each output sample (dwell gaps keep their length under a slow-down),
  // and per event the sample its dwell starts at.
  Trajectory out;
  std::vector<double> gaps;
  std::vector<char> isDwell;
  std::vector<std::size_t> eventSample;
  double worstVelocity = 0.0, worstAcceleration = 0.0;
  for (std::size_t r = 0; r + 1 < runBegin.size(); ++r) {
    const std::size_t b = runBegin[r], e = runBegin[r + 1];
    double dwell = 0.0;
    if (r > 0)
      for (const GripperEvent& ev : stopEvents[r - 1]) {
        out.events.push_back(ev);
        eventSample.push_back(out.configurations.size() - 1);
        dwell += ev.duration;
      }
    RunProfile profile(model, samples, b, e, vmax, amax, o);
    profile.solve();
    out.stops.push_back(out.configurations.size());
    Vector previous;
    for (std::size_t k = 0; k < e - b; ++k) {
      const Sample& sm = samples[b + k];
      Vector v = profile.velocity(k);
      for (int j = 0; j < model.nv; ++j)
        if (std::isfinite(vmax[j]))
          worstVelocity = std::max(worstVelocity, std::abs(v[j]) / vmax[j]);
      if (k > 0 && profile.dt(k - 1) > 0)
        for (int j = 0; j < model.nv; ++j)
          if (std::isfinite(amax[j]))
            worstAcceleration = std::max(
                worstAcceleration, std::abs(v[j] - previous[j]) / (amax[j] * profile.dt(k - 1)));
      const bool first = out.configurations.empty();
      gaps.push_back(first ? 0.0 : (k == 0 ? dwell : profile.dt(k - 1)));
      isDwell.push_back(k == 0 && !first);
      out.configurations.push_back(sm.q);
      out.parameters.push_back(sm.s);
      out.segments.push_back(sm.segment);
      out.transitions.push_back(sm.transition);
      out.velocities.push_back(v);
      previous = std::move(v);
    }
    if (e > b) out.stops.push_back(out.configurations.size() - 1);
  }
  out.stops.erase(std::unique(out.stops.begin(), out.stops.end()), out.stops.end());

  // Uniform slow-down t -> c t (v / c, a / c^2) when the repairs left a violation.
  const double c = std::max(worstVelocity, std::sqrt(worstAcceleration));
  // (Round-off of the passes leaves ratios of 1 + 1e-15 or so: within the guarantee.)
  if (std::max(worstVelocity, worstAcceleration) > 1.0 + 1e-10) {
    out.slowdown = c * (1.0 + 1e-9);
    for (Vector& v : out.velocities) v /= out.slowdown;
  }
  out.times.resize(gaps.size());
  for (std::size_t k = 0; k < gaps.size(); ++k)
    out.times[k] =
        (k == 0 ? 0.0 : out.times[k - 1]) + (isDwell[k] ? gaps[k] : gaps[k] * out.slowdown);
  for (std::size_t m = 0; m < out.events.size(); ++m) {
    out.events[m].time = out.times[eventSample[m]];
    for (std::size_t p = m; p-- > 0 && eventSample[p] == eventSample[m];)
      out.events[m].time += out.events[p].duration;
  }
  out.duration = out.times.empty() ? 0.0 : out.times.back();

  std::vector<std::vector<int>> held(out.size());
  if (graph)
    for (std::size_t k = 0; k < out.size(); ++k)
      if (out.transitions[k] >= 0) held[k] = heldGrasps(*graph, out.transitions[k]);
  detail::driveFingers(model, held, eventSample, o.fingerSamples, out);
  return out;
}

}  // namespace afford
