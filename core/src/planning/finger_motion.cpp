#include "finger_motion.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace afford::detail {

namespace {

// Quintic s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ from 0 to 1: zero velocity and acceleration at both ends;
// peak ds/dτ = 15/8 at τ = 1/2 and peak |d²s/dτ²| = 10/√3.
double quintic(double tau) {
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}
double quinticRate(double tau) {
  return 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
}
constexpr double kPeakRate = 15.0 / 8.0;
const double kPeakAcceleration = 10.0 / std::sqrt(3.0);

bool bounds(double limit) {
  return std::isfinite(limit) && limit > 0.0;
}

}  // namespace

double fingerMotionDuration(const Model& model, int gripper, const Vector& vmax,
                            const Vector& amax) {
  double duration = 0.0;
  for (const FingerJoint& f : model.grippers[gripper].fingers) {
    const Joint& j = model.joints[model.jointIndex(f.joint)];
    const double distance = std::abs(f.closed - f.open);
    if (bounds(vmax[j.idxV])) duration = std::max(duration, kPeakRate * distance / vmax[j.idxV]);
    if (bounds(amax[j.idxV]))
      duration = std::max(duration, std::sqrt(kPeakAcceleration * distance / amax[j.idxV]));
  }
  return duration;
}

void driveFingers(const Model& model, const std::vector<std::vector<int>>& held,
                  const std::vector<std::size_t>& eventSample, int samplesPerMotion,
                  Trajectory& t) {
  assert(held.size() == t.size() && eventSample.size() == t.events.size());
  assert(samplesPerMotion >= 1);
  const auto setFingers = [&](int g, bool closed, Vector& q, Vector& v) {
    for (const FingerJoint& f : model.grippers[g].fingers) {
      const Joint& j = model.joints[model.jointIndex(f.joint)];
      q[j.idxQ] = closed ? f.closed : f.open;
      v[j.idxV] = 0.0;
    }
  };
  const int ng = static_cast<int>(model.grippers.size());
  for (std::size_t k = 0; k < t.size(); ++k)
    for (int g = 0; g < ng && !held[k].empty(); ++g)
      setFingers(g, g < static_cast<int>(held[k].size()) && held[k][g] >= 0, t.configurations[k],
                 t.velocities[k]);
  if (samplesPerMotion == 1 || t.events.empty()) return;

  Trajectory out;
  out.events = t.events;
  out.duration = t.duration;
  out.slowdown = t.slowdown;
  std::vector<std::size_t> newIndex(t.size());
  const auto copy = [&](std::size_t k) {
    newIndex[k] = out.times.size();
    out.times.push_back(t.times[k]);
    out.configurations.push_back(t.configurations[k]);
    out.velocities.push_back(t.velocities[k]);
    out.parameters.push_back(t.parameters[k]);
    out.segments.push_back(t.segments[k]);
    out.transitions.push_back(t.transitions[k]);
  };
  std::size_t m = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    copy(k);
    // The dwell after sample k: its events in order, each moving its gripper's fingers from
    // their value before it to their value after the dwell.
    std::size_t last = m;
    while (last < eventSample.size() && eventSample[last] == k) ++last;
    if (last == m) continue;
    assert(k + 1 < t.size());
    Vector q = t.configurations[k];
    // Only the events of grippers with fingers add samples; the others hold q meanwhile.
    for (; m < last; ++m) {
      const GripperEvent& e = t.events[m];
      if (model.grippers[e.gripper].fingers.empty()) continue;
      const bool closing = e.kind == GripperEvent::Kind::Close;
      const bool finalEvent = m + 1 == last;
      for (int i = 1; i <= samplesPerMotion; ++i) {
        if (i == samplesPerMotion && finalEvent) break;  // sample k + 1 ends the dwell
        const double tau = static_cast<double>(i) / samplesPerMotion;
        Vector v = Vector::Zero(model.nv);
        for (const FingerJoint& f : model.grippers[e.gripper].fingers) {
          const Joint& j = model.joints[model.jointIndex(f.joint)];
          const double from = closing ? f.open : f.closed, to = closing ? f.closed : f.open;
          q[j.idxQ] = from + (to - from) * quintic(tau);
          v[j.idxV] = e.duration > 0.0 ? (to - from) * quinticRate(tau) / e.duration : 0.0;
        }
        out.times.push_back(e.time + e.duration * tau);
        out.configurations.push_back(q);
        out.velocities.push_back(std::move(v));
        out.parameters.push_back(t.parameters[k]);
        out.segments.push_back(t.segments[k]);
        out.transitions.push_back(t.transitions[k]);
      }
    }
  }
  for (std::size_t s : t.stops) out.stops.push_back(newIndex[s]);
  t = std::move(out);
}

}  // namespace afford::detail
