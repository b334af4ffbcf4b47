// Scene overlays: approach axes and clearances, collision geometry on demand, highlighted
// (colliding) bodies, and render/collisions.hpp's colliding pairs of an example.
#include <gtest/gtest.h>

#include <osg/Material>

#include <functional>

#include "afford/cell/examples.hpp"
#include "afford/collision/collision.hpp"
#include "afford/io/urdf.hpp"
#include "afford/render/camera.hpp"
#include "afford/render/collisions.hpp"
#include "afford/render/offscreen_renderer.hpp"
#include "afford/render/picking.hpp"
#include "afford/render/scene.hpp"

namespace afford::render {
namespace {

const Cell& pickPlace() {
  static const Cell cell = buildCell(exampleCell("pick-place"), ImportOptions());
  return cell;
}

/// Nodes named `name` under `node` (node included), depth first.
std::vector<osg::Node*> named(osg::Node* node, const std::string& name) {
  std::vector<osg::Node*> out;
  std::function<void(osg::Node*)> visit = [&](osg::Node* n) {
    if (n->getName() == name) out.push_back(n);
    if (osg::Group* g = n->asGroup())
      for (unsigned i = 0; i < g->getNumChildren(); ++i) visit(g->getChild(i));
  };
  visit(node);
  return out;
}

osg::Node* child(osg::Node* node, const std::string& name) {
  osg::Group* g = node ? node->asGroup() : nullptr;
  if (!g) return nullptr;
  for (unsigned i = 0; i < g->getNumChildren(); ++i)
    if (g->getChild(i)->getName() == name) return g->getChild(i);
  return nullptr;
}

/// The material set on the body's "visual" group, if any.
const osg::Material* materialOf(const Scene& scene, FrameIndex body) {
  osg::Node* visual = child(scene.bodyNode(body), "visual");
  if (!visual || !visual->getStateSet()) return nullptr;
  return dynamic_cast<const osg::Material*>(
      visual->getStateSet()->getAttribute(osg::StateAttribute::MATERIAL));
}

/// The highlight colour of a body: the diffuse colour of a material that replaces the vertex
/// colours (colour mode off), if any.
std::optional<osg::Vec4> highlightOf(const Scene& scene, FrameIndex body) {
  const osg::Material* m = materialOf(scene, body);
  if (!m || m->getColorMode() != osg::Material::OFF) return std::nullopt;
  return m->getDiffuse(osg::Material::FRONT);
}

bool glows(const Scene& scene, FrameIndex body) {
  const osg::Material* m = materialOf(scene, body);
  if (!m) return false;
  const osg::Vec4& e = m->getEmission(osg::Material::FRONT);
  return e.r() + e.g() + e.b() > 0.1f;
}

long differingPixels(const Image& a, const Image& b) {
  long n = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4)
    n += a.rgba[i] != b.rgba[i] || a.rgba[i + 1] != b.rgba[i + 1] || a.rgba[i + 2] != b.rgba[i + 2];
  return n;
}

TEST(SceneOverlays, DefaultsAddNoOverlayNodes) {
  Scene scene(pickPlace().model, pickPlace().initialConfiguration);
  EXPECT_TRUE(named(scene.root().get(), "collision").empty());
  EXPECT_TRUE(named(scene.root().get(), "overlays").empty());
  EXPECT_TRUE(named(scene.root().get(), "approach").empty());
  EXPECT_FALSE(scene.collisionVisible());
  EXPECT_TRUE(scene.highlightedBodies().empty());
  // Every body node: a "visual" group holding the visual geometry, no highlight material.
  for (const Frame& f : pickPlace().model->frames) {
    const FrameIndex i = pickPlace().model->frameIndex(f.name);
    if (osg::MatrixTransform* node = scene.bodyNode(i)) {
      EXPECT_EQ(node->getName(), f.name);
      ASSERT_NE(child(node, "visual"), nullptr) << f.name;
      EXPECT_FALSE(highlightOf(scene, i)) << f.name;
    }
  }
}

TEST(SceneOverlays, ApproachAxesAndClearancesComeWithTheFrames) {
  const Model& model = *pickPlace().model;
  SceneOptions options;
  options.showFrames = true;
  {
    Scene framesOnly(pickPlace().model, pickPlace().initialConfiguration, options);
    EXPECT_TRUE(named(framesOnly.root().get(), "approach").empty());
    EXPECT_TRUE(named(framesOnly.root().get(), "clearance").empty());
  }
  options.showApproach = true;
  Scene scene(pickPlace().model, pickPlace().initialConfiguration, options);
  const std::size_t annotations = model.grippers.size() + model.handles.size();
  ASSERT_GT(annotations, 1u);
  EXPECT_EQ(named(scene.root().get(), "approach").size(), annotations);
  std::size_t withClearance = 0;
  for (const auto& g : model.grippers) withClearance += g.clearance > 0.0;
  for (const auto& h : model.handles) withClearance += h.clearance > 0.0;
  ASSERT_GT(withClearance, 0u);
  EXPECT_EQ(named(scene.root().get(), "clearance").size(), withClearance);
  // Without showFrames, showApproach alone draws nothing.
  options.showFrames = false;
  Scene none(pickPlace().model, pickPlace().initialConfiguration, options);
  EXPECT_TRUE(named(none.root().get(), "approach").empty());
  // And the picture changes with them.
  OffscreenRenderer renderer(RenderOptions{160, 120});
  const Camera camera = fitCamera(scene.bounds(), 160.0 / 120.0);
  SceneOptions frames;
  frames.showFrames = true;
  Scene plain(pickPlace().model, pickPlace().initialConfiguration, frames);
  EXPECT_GT(differingPixels(renderer.render(*plain.root(), camera),
                            renderer.render(*scene.root(), camera)),
            20);
}

TEST(SceneOverlays, CollisionGeometryOnDemand) {
  const Cell& cell = pickPlace();
  Scene scene(cell.model, cell.initialConfiguration);
  OffscreenRenderer renderer(RenderOptions{200, 150});
  const Camera camera = fitCamera(scene.bounds(), 200.0 / 150.0);
  const Image before = renderer.render(*scene.root(), camera);
  scene.setCollisionVisible(true);
  EXPECT_TRUE(scene.collisionVisible());
  // One node per collision geometry, under its body, named after it.
  std::size_t count = 0;
  for (osg::Node* group : named(scene.root().get(), "collision")) {
    EXPECT_NE(group->getNodeMask(), 0u);
    count += group->asGroup()->getNumChildren();
  }
  EXPECT_EQ(count, cell.model->collisionGeometries.size());
  for (const GeometryObject& g : cell.model->collisionGeometries)
    EXPECT_EQ(named(scene.bodyNode(g.body), g.name).size(), 1u) << g.name;
  const Image shown = renderer.render(*scene.root(), camera);
  EXPECT_GT(differingPixels(before, shown), 200) << "the collision geometry changed no pixel";
  // Hidden again: the same picture as before, nodes kept but masked.
  scene.setCollisionVisible(false);
  for (osg::Node* group : named(scene.root().get(), "collision"))
    EXPECT_EQ(group->getNodeMask(), 0u);
  EXPECT_EQ(renderer.render(*scene.root(), camera).rgba, before.rgba);
  // The option builds them at once.
  SceneOptions options;
  options.showCollision = true;
  Scene direct(cell.model, cell.initialConfiguration, options);
  EXPECT_TRUE(direct.collisionVisible());
  EXPECT_EQ(renderer.render(*direct.root(), camera).rgba, shown.rgba);
}

TEST(SceneOverlays, HighlightColoursExactlyThoseBodies) {
  const Cell& cell = pickPlace();
  const Model& model = *cell.model;
  Scene scene(cell.model, cell.initialConfiguration);
  OffscreenRenderer renderer(RenderOptions{200, 150});
  const Camera camera = fitCamera(scene.bounds(), 200.0 / 150.0);
  const Image before = renderer.render(*scene.root(), camera);
  const FrameIndex box = model.frameIndex("box/base_link");
  const FrameIndex wrist = model.frameIndex("arm/forearm_link");
  scene.setHighlightedBodies({wrist, box, box});
  EXPECT_EQ(scene.highlightedBodies(),
            (std::vector<FrameIndex>{std::min(box, wrist), std::max(box, wrist)}));
  for (std::size_t i = 0; i < model.frames.size(); ++i) {
    if (!scene.bodyNode(FrameIndex(i))) continue;
    const auto colour = highlightOf(scene, FrameIndex(i));
    if (FrameIndex(i) == box || FrameIndex(i) == wrist) {
      ASSERT_TRUE(colour) << model.frames[i].name;
      EXPECT_NEAR(colour->r(), kCollidingColour[0], 1e-6);
      EXPECT_NEAR(colour->g(), kCollidingColour[1], 1e-6);
      EXPECT_NEAR(colour->b(), kCollidingColour[2], 1e-6);
    } else {
      EXPECT_FALSE(colour) << model.frames[i].name;
    }
  }
  // The box's pixels turn red: at the pixel of its centre, red dominates.
  const Image red = renderer.render(*scene.root(), camera);
  const Vector3 boxCentre = scene.data().oMf[box].t;
  const Vector2 px = *projectToPixel(camera, 200, 150, boxCentre);
  const std::uint8_t* before_p = before.pixel(int(px.x()), int(px.y()));
  const std::uint8_t* p = red.pixel(int(px.x()), int(px.y()));
  EXPECT_GT(before_p[2], before_p[0]);  // the object colour is blue
  EXPECT_GT(int(p[0]), 2 * int(p[2]) + 20) << int(p[0]) << " " << int(p[1]) << " " << int(p[2]);
  // Another colour, then cleared: back to the original picture.
  scene.setHighlightedBodies({box}, Colour(0.1, 0.9, 0.1, 1.0));
  EXPECT_NEAR(highlightOf(scene, box)->g(), 0.9, 1e-6);
  EXPECT_FALSE(highlightOf(scene, wrist));
  scene.setHighlightedBodies({});
  EXPECT_FALSE(highlightOf(scene, box));
  EXPECT_EQ(renderer.render(*scene.root(), camera).rgba, before.rgba);
  EXPECT_THROW(scene.setHighlightedBodies({FrameIndex(model.frames.size())}),
               std::invalid_argument);
  EXPECT_THROW(scene.setHighlightedBodies({box}, Colour(1.5, 0, 0, 1)), std::invalid_argument);
}

TEST(SceneOverlays, SelectionGlowsAndKeepsTheHighlight) {
  const Cell& cell = pickPlace();
  const Model& model = *cell.model;
  Scene scene(cell.model, cell.initialConfiguration);
  OffscreenRenderer renderer(RenderOptions{200, 150});
  const Camera camera = fitCamera(scene.bounds(), 200.0 / 150.0);
  const Image before = renderer.render(*scene.root(), camera);
  const FrameIndex box = model.frameIndex("box/base_link");
  const FrameIndex table = model.frameIndex("table/table_link");
  scene.setSelectedBodies({box});
  EXPECT_EQ(scene.selectedBodies(), std::vector<FrameIndex>{box});
  EXPECT_TRUE(glows(scene, box));
  EXPECT_FALSE(highlightOf(scene, box));  // its own colours, brighter
  EXPECT_EQ(materialOf(scene, box)->getColorMode(), osg::Material::AMBIENT_AND_DIFFUSE);
  EXPECT_FALSE(glows(scene, table));
  // Brighter at the box's centre pixel.
  const Vector2 px = *projectToPixel(camera, 200, 150, scene.data().oMf[box].t);
  const Image selected = renderer.render(*scene.root(), camera);
  const std::uint8_t* a = before.pixel(int(px.x()), int(px.y()));
  const std::uint8_t* b = selected.pixel(int(px.x()), int(px.y()));
  EXPECT_GT(int(b[0]) + b[1] + b[2], int(a[0]) + a[1] + a[2] + 30);
  // Selected and colliding: red and glowing; the selection survives a new highlight.
  scene.setHighlightedBodies({box, table});
  EXPECT_TRUE(highlightOf(scene, box));
  EXPECT_TRUE(glows(scene, box));
  EXPECT_TRUE(highlightOf(scene, table));
  EXPECT_FALSE(glows(scene, table));
  scene.setHighlightedBodies({});
  EXPECT_TRUE(glows(scene, box));
  scene.setSelectedBodies({});
  EXPECT_EQ(materialOf(scene, box), nullptr);
  EXPECT_EQ(renderer.render(*scene.root(), camera).rgba, before.rgba);
  EXPECT_THROW(scene.setSelectedBodies({-1}), std::invalid_argument);
}

TEST(CollidingPairs, TheExampleBoxPushedIntoTheTable) {
  const Cell& cell = pickPlace();
  const Model& model = *cell.model;
  const CollisionModel cmodel(cell.model);
  CollisionData cdata(cmodel);
  Data data(model);
  const FrameIndex box = model.frameIndex("box/base_link");
  const FrameIndex table = model.frameIndex("table/table_link");
  // At rest, standing on the table top: FCL reports the touching pair; with a touch
  // tolerance it is not colliding, and nothing else is.
  const auto resting = collidingPairs(cmodel, cdata, data, cell.initialConfiguration);
  ASSERT_EQ(resting.size(), 1u);
  EXPECT_EQ(collidingBodies(resting),
            (std::vector<FrameIndex>{std::min(box, table), std::max(box, table)}));
  CollidingPairsOptions touching;
  touching.touchTolerance = 1e-6;
  EXPECT_TRUE(collidingPairs(cmodel, cdata, data, cell.initialConfiguration, touching).empty());
  // 3 cm down into the table top.
  Vector q = cell.initialConfiguration;
  const Joint& root = model.joints[model.jointIndex("box/root_joint")];
  q[root.idxQ + 2] -= 0.03;
  const auto pairs = collidingPairs(cmodel, cdata, data, q, touching);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(collidingPairs(cmodel, cdata, data, q).size(), 1u);
  EXPECT_EQ(pairs[0].body1, std::min(box, table));
  EXPECT_EQ(pairs[0].body2, std::max(box, table));
  EXPECT_EQ(pairs[0].type, PairType::ObjectEnvironment);
  EXPECT_FALSE(pairs[0].withinMarginOnly);
  EXPECT_EQ(pairs[0].name1, model.frames[pairs[0].body1].name);
  EXPECT_EQ(collidingBodies(pairs),
            (std::vector<FrameIndex>{std::min(box, table), std::max(box, table)}));
  // As the studio uses it: the two bodies in red.
  Scene scene(cell.model, q);
  scene.setHighlightedBodies(collidingBodies(pairs));
  EXPECT_TRUE(highlightOf(scene, box));
  EXPECT_TRUE(highlightOf(scene, table));
  // A margin: 1 cm above the table with a 2 cm object-environment margin is margin-only.
  CollisionOptions withMargin;
  withMargin.margins.objectEnvironment = 0.02;
  const CollisionModel marginModel(cell.model, withMargin);
  CollisionData marginData(marginModel);
  q[root.idxQ + 2] = cell.initialConfiguration[root.idxQ + 2] + 0.01;
  const auto near = collidingPairs(marginModel, marginData, data, q, touching);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_TRUE(near[0].withinMarginOnly);
  touching.touchTolerance = -1.0;
  EXPECT_THROW(collidingPairs(cmodel, cdata, data, q, touching), std::invalid_argument);
  EXPECT_THROW(collidingPairs(cmodel, cdata, data, Vector::Zero(2)), std::invalid_argument);
}

}  // namespace
}  // namespace afford::render
