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

/// Immutable per-geometry constants (radii, ancestor chains) of a Model. Thread-safe.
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

 private:
  std::shared_ptr<const Model> model_;
  std::vector<double> radius_;
};

}  // namespace afford
