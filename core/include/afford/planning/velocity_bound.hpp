/// @file velocity_bound.hpp
/// Upper bounds on how fast any point of a collision geometry moves along a straight path in
/// configuration space, derived from the kinematic tree (docs/paths-and-validation.md).
///
/// Along q(s) = qa ⊕ s v, s ∈ [0, 1], every joint k moves with the constant body velocity
/// v_k = (linear ν_k, angular ω_k) in its own frame, so a point p of geometry g (on joint J_g)
/// has velocity ṗ = Σ_{k supports J_g} R_k (ν_k + ω_k × (p − o_k)) and
///   |ṗ| ≤ V_g = Σ_k ( |ν_k| + |ω_k| · ρ_{k,g} ),   ρ_{k,g} ≥ max_{s, p ∈ g} |p − o_k|.
/// ρ is built from the joint at the geometry up: ρ_{J_g,g} = r_g (the radius of g's bounding
/// sphere about its joint origin: corners of boxes and of the local AABB of cylinders, centre
/// plus radius of spheres, mesh vertices) and ρ_{parent(m),g} = ρ_{m,g} + |placement_m.t| +
/// τ_m, where τ_m bounds the joint's own translation over the segment: 0 for rotations,
/// max(|x_a|, |x_b|) for prismatic joints, |t_a| + |ν| for planar and floating joints (capped
/// by their position bounds when finite). Mimic joints move with multiplier · master's
/// velocity. Hence |p(s') − p(s)| ≤ V_g |s' − s| for every point of g.
#pragma once

#include <memory>
#include <vector>

#include "afford/model/model.hpp"

namespace afford {

/// Per-segment bounds: V_g per geometry, and partial sums along each geometry's chain for
/// relative (pair) bounds. Filled by BodyVelocityBounds::compute.
struct SegmentVelocityBounds {
  Vector perGeometry;
  /// partial[offset_g + i]: the contributions of the first i joints of g's chain (from g's
  /// joint up), partial[offset_g] = 0.
  std::vector<double> partial;
};

/// Immutable per-geometry constants (radii, ancestor chains) of a Model. Thread-safe.
///
/// Relative bound of a pair: joints that support both geometries (the common ancestor c and
/// above) move them as one rigid body, which leaves their distance unchanged; so only the
/// joints below c count: V_{g1,g2} = Σ_{k below c on g1's chain} (|ν_k| + |ω_k| ρ_{k,g1}) +
/// the same for g2 (ρ measured about each joint as before). For two bodies of one arm this
/// drops the shoulder's large lever arm.
class BodyVelocityBounds {
 public:
  /// Throws std::invalid_argument for a null model or a mesh geometry without vertices.
  explicit BodyVelocityBounds(std::shared_ptr<const Model> model);

  const Model& model() const { return *model_; }
  /// r_g: largest distance from geometry g's joint origin to a point of g.
  double geometryRadius(int geometry) const { return radius_.at(geometry); }

  /// bounds[g] = V_g for the straight segment qa ⊕ s v, s ∈ [0, 1] (0 for geometry on the
  /// universe joint and for geometry none of whose supporting joints moves). Sizes are
  /// checked (std::invalid_argument).
  void compute(const Vector& qa, const Vector& v, Vector& bounds) const;
  void compute(const Vector& qa, const Vector& v, SegmentVelocityBounds& out) const;
  /// Number of joints on g's chain strictly below the deepest joint supporting both g and
  /// `other` (all of g's chain when they share only the universe).
  int jointsBelowCommonAncestor(int g, int other) const;
  /// Upper bound on |d(s') − d(s)| / |s' − s| for the distance d between g1 and g2 (the
  /// relative bound above), from counts given by jointsBelowCommonAncestor.
  double pairBound(const SegmentVelocityBounds& b, int g1, int n1, int g2, int n2) const {
    return b.partial[offset_[g1] + n1] + b.partial[offset_[g2] + n2];
  }

 private:
  std::shared_ptr<const Model> model_;
  std::vector<double> radius_;
  std::vector<std::vector<JointIndex>> chain_;  ///< per geometry: its joint, its parent, ... (> 0)
  std::vector<int> offset_;                     ///< per geometry: index in partial
  int partialSize_ = 0;
};

}  // namespace afford
