/// @file scene.hpp
/// The OpenSceneGraph scene of a cell's Model: one osg::MatrixTransform per body that has
/// something to draw, so that a new configuration only rewrites transforms (the geometry is
/// built once). Optional overlays: gripper and handle frames as axis triads, contact polygons,
/// and a translucent "ghost" of a second configuration (e.g. the goal).
///
/// No GL context is needed to build or update a scene; the offscreen renderer and the studio
/// viewport both draw `Scene::root()`.
///
/// Thread safety: a Scene is not thread-safe; update it from one thread and never while a
/// renderer draws it. The Model is shared read-only.
#pragma once

#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/ref_ptr>

#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "afford/model/model.hpp"

namespace afford::render {

using Colour = Eigen::Vector4d;  ///< RGBA, each in [0, 1]

/// An axis-aligned box in world coordinates; empty when min > max on some axis.
struct AxisAlignedBox {
  Vector3 min = Vector3::Constant(std::numeric_limits<double>::infinity());
  Vector3 max = Vector3::Constant(-std::numeric_limits<double>::infinity());
  bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const AxisAlignedBox& other);
};

struct SceneOptions {
  /// Colour of visual geometry without a URDF colour, by the kind of its part.
  Colour robotColour{0.85, 0.55, 0.25, 1.0};
  Colour objectColour{0.25, 0.50, 0.85, 1.0};
  Colour environmentColour{0.62, 0.60, 0.56, 1.0};
  /// Gripper and handle frames as red/green/blue (x/y/z) axis triads.
  bool showFrames = false;
  double frameAxisLength = 0.06;  ///< metres; > 0
  /// Contact polygons as translucent filled polygons with an outline.
  bool showContacts = false;
  Colour contactColour{0.1, 0.8, 0.2, 0.5};
  /// A translucent copy of the model at this configuration (size nq), e.g. the goal pose.
  std::optional<Vector> ghostConfiguration;
  Colour ghostColour{0.35, 0.65, 1.0, 0.35};
};

/// Throws std::invalid_argument naming `what` and the offending coordinate when q does not
/// have model.nq values or holds a NaN or infinity.
void checkConfiguration(const Model& model, const Vector& q, const char* what = "configuration");

class Scene {
 public:
  /// Builds the scene at configuration q. Throws std::invalid_argument for a null model, a
  /// configuration (or ghost configuration) of the wrong size or with a non-finite value, or
  /// an option out of range (a colour component outside [0, 1], a non-positive axis length).
  /// Visual meshes that were not loaded (MeshShape::mesh null) are left out and counted in
  /// skippedGeometries().
  Scene(std::shared_ptr<const Model> model, const Vector& q, const SceneOptions& options = {});

  /// Moves every body to configuration q (forward kinematics); the geometry is untouched.
  /// Throws std::invalid_argument as the constructor does for q.
  void setConfiguration(const Vector& q);
  /// Moves the ghost. Throws std::invalid_argument for a bad q or when the scene was built
  /// without a ghost configuration.
  void setGhostConfiguration(const Vector& q);

  /// The node to draw (bodies, overlays, ghost). Shared: callers may add it to their own graph.
  osg::ref_ptr<osg::Group> root() const { return root_; }
  const Model& model() const { return *model_; }
  const Vector& configuration() const { return q_; }
  bool hasGhost() const { return ghostRoot_.valid(); }
  int skippedGeometries() const { return skippedGeometries_; }
  /// Bounds of everything drawn at the current configurations (ghost included), in the axes
  /// `axes` (world_R_axes; coordinates are axes^T p): world-aligned by default.
  AxisAlignedBox bounds(const Matrix3& axes = Matrix3::Identity()) const;

 private:
  struct BodyNode {
    FrameIndex frame = -1;
    osg::ref_ptr<osg::MatrixTransform> transform;
    osg::ref_ptr<osg::MatrixTransform> ghostTransform;  ///< null without a ghost
  };
  static void place(const Model& model, Data& data, const Vector& q, std::vector<BodyNode>& bodies,
                    bool ghost);

  std::shared_ptr<const Model> model_;
  Data data_;
  Vector q_;
  std::vector<BodyNode> bodies_;
  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Group> ghostRoot_;
  int skippedGeometries_ = 0;
};

}  // namespace afford::render
