/// @file scene.hpp
/// The OpenSceneGraph scene of a cell's Model: one osg::MatrixTransform per body that has
/// something to draw, so that a new configuration only rewrites transforms (the geometry is
/// built once). Optional overlays: gripper and handle frames as axis triads (with their
/// approach axis and clearance), contact polygons, the collision geometry, bodies highlighted
/// in a colour (colliding pairs: collisions.hpp), selected bodies, and a translucent "ghost" of a
/// second configuration (e.g. the goal). Scene::pick casts a ray on the collision geometry
/// (picking.hpp).
///
/// Node layout (names in quotes), for callers that inspect the graph: root "afford scene" ->
/// one MatrixTransform per body, named after its body frame -> "visual" (a Group carrying the
/// highlight state) -> the visual geometry (shared with the ghost); beside it the overlays
/// (Geodes) and "collision" (the collision geometry, built on first show). The ghost is the
/// Group "ghost" under the root.
///
/// No GL context is needed to build or update a scene; the offscreen renderer and the studio
/// viewport both draw `Scene::root()`.
///
/// Thread safety: a Scene is not thread-safe; update it from one thread and never while a
/// renderer draws it. The Model is shared read-only.
#pragma once

#include <osg/Geode>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/ref_ptr>

#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "afford/model/model.hpp"
#include "afford/render/box.hpp"
#include "afford/render/picking.hpp"

namespace afford::render {

using Colour = Eigen::Vector4d;  ///< RGBA, each in [0, 1]

struct SceneOptions {
  /// Colour of visual geometry, by the kind of its part, where neither the mesh file's
  /// materials (Mesh::colours) nor the URDF give one. A mesh's material colours win over
  /// the URDF `<material>` colour, which colours primitives and the triangles the file does not.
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
  /// With showFrames: each gripper's and handle's approach axis (x of a gripper frame,
  /// HandleAnnotation::approachingDirection of a handle) as a line through the frame origin,
  /// reaching 2 frameAxisLength (grippers; 1.4 for handles) plus the clearance on each side,
  /// and its clearance as a translucent sphere of that radius (none for a zero clearance).
  bool showApproach = false;
  Colour approachColour{0.95, 0.7, 0.05, 1.0};
  Colour clearanceColour{0.95, 0.7, 0.05, 0.18};
  /// The collision geometry (Model::collisionGeometries) drawn translucent over the visual
  /// geometry; switch it later with Scene::setCollisionVisible.
  bool showCollision = false;
  Colour collisionColour{1.0, 0.45, 0.1, 0.35};
};

/// The default colour of Scene::setHighlightedBodies: colliding bodies in red.
inline const Colour kCollidingColour{0.9, 0.08, 0.08, 1.0};

/// Throws std::invalid_argument naming `what` and the offending coordinate when q does not
/// have model.nq values or holds a NaN or infinity.
void checkConfiguration(const Model& model, const Vector& q, const char* what = "configuration");

/// Adds the key light shared by the offscreen renderer and the studio viewport (GL light 1,
/// directional from above, front and left, fixed in the world: a relative-frame light source
/// under `root`, placed by the view matrix) and switches it on for `root`'s subgraph.
void addKeyLight(osg::Group& root);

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

  /// The nearest hit of `ray` on the collision geometry at configuration() (not the ghost):
  /// pickCollision(model(), data(), ray, maxDistance, accept). Throws as pickCollision does.
  std::optional<PickHit> pick(const Ray& ray,
                              double maxDistance = std::numeric_limits<double>::infinity(),
                              const PartFilter& accept = {}) const;

  /// Shows or hides the collision geometry (SceneOptions::showCollision), building its nodes
  /// on first show. Collision meshes are drawn as loaded; bodies with collision geometry but
  /// no visual geometry get a body node then.
  void setCollisionVisible(bool visible);
  bool collisionVisible() const { return collisionVisible_; }

  /// Draws the visual geometry of exactly `bodies` (body frames) in `colour`, lit, replacing
  /// the previous highlight (an empty list clears it); their collision geometry, when shown,
  /// takes the colour too, with the collision colour's alpha. Bodies that draw nothing are
  /// remembered but show nothing. The ghost keeps its own colour.
  /// Throws std::invalid_argument for a frame index out of range or a colour component
  /// outside [0, 1].
  void setHighlightedBodies(const std::vector<FrameIndex>& bodies,
                            const Colour& colour = kCollidingColour);
  /// Sorted, each once.
  const std::vector<FrameIndex>& highlightedBodies() const { return highlighted_; }

  /// Marks the selection (e.g. the body picked or chosen in the tree): those bodies glow (a
  /// warm emissive term added to their material), keeping their colour or their highlight
  /// colour, so a selected colliding body stays red. Replaces the previous selection; empty
  /// clears it. Throws std::invalid_argument for a frame index out of range.
  void setSelectedBodies(const std::vector<FrameIndex>& bodies);
  /// Sorted, each once.
  const std::vector<FrameIndex>& selectedBodies() const { return selected_; }

  /// The transform of a body frame's node (named after the frame), or null when the body
  /// draws nothing.
  osg::MatrixTransform* bodyNode(FrameIndex body) const;
  /// Forward kinematics at configuration().
  const Data& data() const { return data_; }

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
    osg::ref_ptr<osg::Group> highlight;  ///< "visual": transform -> highlight -> visuals
    osg::ref_ptr<osg::Group> visuals;    ///< shared with the ghost
    osg::ref_ptr<osg::Geode> overlays;   ///< null without overlays
    osg::ref_ptr<osg::Group> collision;  ///< null until the collision geometry is first shown
    osg::ref_ptr<osg::MatrixTransform> ghostTransform;  ///< null without a ghost
  };
  /// The node of `frame`, created (and placed at the current configuration) on first use.
  BodyNode& nodeFor(FrameIndex frame);
  osg::Geode& overlaysOf(BodyNode& node);
  void buildCollision();
  void applyHighlight(BodyNode& node) const;
  static void place(const Model& model, Data& data, const Vector& q, std::vector<BodyNode>& bodies,
                    bool ghost);

  std::shared_ptr<const Model> model_;
  SceneOptions options_;
  Data data_;  ///< always at q_
  Vector q_;
  std::vector<BodyNode> bodies_;
  std::vector<int> nodeOfFrame_;  ///< index into bodies_, -1 when none
  bool collisionVisible_ = false;
  bool collisionBuilt_ = false;
  std::vector<FrameIndex> highlighted_;
  std::vector<FrameIndex> selected_;
  Colour highlightColour_ = kCollidingColour;
  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Group> ghostRoot_;
  int skippedGeometries_ = 0;
};

}  // namespace afford::render
