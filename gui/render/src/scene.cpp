#include "afford/render/scene.hpp"

#include <osg/BlendFunc>
#include <osg/ComputeBoundsVisitor>
#include <osg/Depth>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Light>
#include <osg/LightSource>
#include <osg/LineWidth>
#include <osg/Material>
#include <osg/PolygonOffset>
#include <osg/Shape>
#include <osg/ShapeDrawable>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "afford/model/kinematics.hpp"

namespace afford::render {
namespace {

osg::Vec3 toOsg(const Vector3& v) {
  return osg::Vec3(float(v.x()), float(v.y()), float(v.z()));
}
osg::Vec4 toOsg(const Colour& c) {
  return osg::Vec4(float(c[0]), float(c[1]), float(c[2]), float(c[3]));
}

// OSG multiplies row vectors (v * M): the transpose of our column-vector convention.
osg::Matrixd toOsg(const SE3& m) {
  osg::Matrixd out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(c, r) = m.R(r, c);
  for (int r = 0; r < 3; ++r) out(3, r) = m.t[r];
  out(0, 3) = out(1, 3) = out(2, 3) = 0.0;
  out(3, 3) = 1.0;
  return out;
}

void checkColour(const Colour& c, const char* what) {
  for (int i = 0; i < 4; ++i)
    if (!(c[i] >= 0.0 && c[i] <= 1.0)) {
      std::ostringstream os;
      os << what << ": component " << i << " is " << c[i] << ", expected a value in [0, 1]";
      throw std::invalid_argument(os.str());
    }
}

osg::ref_ptr<osg::Drawable> primitive(osg::Shape* shape, const osg::Vec4& colour) {
  osg::ref_ptr<osg::TessellationHints> hints = new osg::TessellationHints;
  hints->setDetailRatio(1.5f);
  osg::ref_ptr<osg::ShapeDrawable> d = new osg::ShapeDrawable(shape, hints.get());
  d->setColor(colour);
  return d;
}

// Flat shading: every triangle gets its own three vertices with the face normal, so that
// faceted CAD meshes look faceted and no vertex normals need to be guessed. The file's
// material colours (Mesh::colours) colour their triangles; `colour` the others.
osg::ref_ptr<osg::Drawable> meshGeometry(const Mesh& mesh, const osg::Vec4& colour,
                                         bool materialColours) {
  osg::ref_ptr<osg::Vec3Array> vertices = new osg::Vec3Array;
  osg::ref_ptr<osg::Vec3Array> normals = new osg::Vec3Array;
  osg::ref_ptr<osg::Vec4Array> colours = new osg::Vec4Array;
  vertices->reserve(3 * mesh.triangles.size());
  normals->reserve(3 * mesh.triangles.size());
  const bool perVertex = materialColours && !mesh.colours.empty();
  if (perVertex) colours->reserve(3 * mesh.triangles.size());
  std::size_t range = 0;
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const Eigen::Vector3i& t = mesh.triangles[k];
    const Vector3& a = mesh.vertices.at(t[0]);
    const Vector3& b = mesh.vertices.at(t[1]);
    const Vector3& c = mesh.vertices.at(t[2]);
    Vector3 n = (b - a).cross(c - a);
    const double area2 = n.norm();
    if (!(area2 > 0.0)) continue;  // degenerate: nothing to see, no normal
    n /= area2;
    for (const Vector3* p : {&a, &b, &c}) {
      vertices->push_back(toOsg(*p));
      normals->push_back(toOsg(n));
    }
    if (!perVertex) continue;
    while (range < mesh.colours.size() &&
           int(k) >= mesh.colours[range].firstTriangle + mesh.colours[range].triangleCount)
      ++range;
    const bool coloured =
        range < mesh.colours.size() && int(k) >= mesh.colours[range].firstTriangle;
    const osg::Vec4 rgba = coloured ? toOsg(Colour(mesh.colours[range].rgba)) : colour;
    colours->insert(colours->end(), 3, rgba);
  }
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setVertexArray(vertices.get());
  g->setNormalArray(normals.get(), osg::Array::BIND_PER_VERTEX);
  if (!perVertex) {
    colours->push_back(colour);
    g->setColorArray(colours.get(), osg::Array::BIND_OVERALL);
  } else {
    g->setColorArray(colours.get(), osg::Array::BIND_PER_VERTEX);
  }
  g->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLES, 0, GLsizei(vertices->size())));
  return g;
}

// Overlays are drawn unlit so that their colours read the same from every side.
void makeUnlit(osg::StateSet* s) {
  s->setMode(GL_LIGHTING, osg::StateAttribute::OFF | osg::StateAttribute::PROTECTED);
}

void makeTranslucent(osg::StateSet* s) {
  s->setMode(GL_BLEND, osg::StateAttribute::ON);
  // Colour: source over destination. Alpha: "over" as well (1 over an opaque background stays
  // 1). The plain (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) for alpha too would leave a^2 + (1 - a)
  // behind a translucent surface, and a QOpenGLWidget's framebuffer is read and composited as
  // premultiplied alpha: colours above that alpha overflow when un-premultiplied (a yellow
  // clearance sphere came out blue, green contacts magenta, the ghost red and cyan).
  s->setAttributeAndModes(
      new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA));
  // Translucent surfaces do not hide what is behind them: no depth writes, drawn last.
  s->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false));
  s->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
}

osg::ref_ptr<osg::Geode> axisTriad(const SE3& bodyMframe, double length) {
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
  const Vector3 o = bodyMframe.t;
  const osg::Vec4 axisColours[3] = {
      {0.9f, 0.1f, 0.1f, 1}, {0.1f, 0.75f, 0.1f, 1}, {0.1f, 0.2f, 0.95f, 1}};
  for (int k = 0; k < 3; ++k) {
    v->push_back(toOsg(o));
    v->push_back(toOsg(Vector3(o + length * bodyMframe.R.col(k))));
    c->push_back(axisColours[k]);
    c->push_back(axisColours[k]);
  }
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setVertexArray(v.get());
  g->setColorArray(c.get(), osg::Array::BIND_PER_VERTEX);
  g->addPrimitiveSet(new osg::DrawArrays(GL_LINES, 0, GLsizei(v->size())));
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(g.get());
  makeUnlit(geode->getOrCreateStateSet());
  geode->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(2.5f));
  return geode;
}

// A convex contact polygon (link frame), filled and outlined; degenerate ones are skipped as
// in worldContactPolygons.
void addContactPolygon(osg::Geode& geode, const std::vector<Vector3>& points,
                       const Colour& colour) {
  if (points.size() < 3) return;
  Vector3 normal = Vector3::Zero();
  for (std::size_t k = 0; k < points.size(); ++k)
    normal += points[k].cross(points[(k + 1) % points.size()]);  // Newell
  if (normal.norm() == 0.0) return;
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  for (const Vector3& p : points) v->push_back(toOsg(p));
  osg::ref_ptr<osg::Geometry> fill = new osg::Geometry;
  fill->setVertexArray(v.get());
  const osg::Vec4 translucent = toOsg(colour);
  osg::ref_ptr<osg::Vec4Array> fillColour = new osg::Vec4Array(1, &translucent);
  fill->setColorArray(fillColour.get(), osg::Array::BIND_OVERALL);
  fill->addPrimitiveSet(new osg::DrawArrays(GL_POLYGON, 0, GLsizei(v->size())));
  makeTranslucent(fill->getOrCreateStateSet());
  // Contact pads usually lie on a face of the body: pull them towards the eye.
  fill->getOrCreateStateSet()->setAttributeAndModes(new osg::PolygonOffset(-1.0f, -2.0f));
  geode.addDrawable(fill.get());

  osg::ref_ptr<osg::Geometry> outline = new osg::Geometry;
  outline->setVertexArray(v.get());
  osg::Vec4 solid = toOsg(colour);
  solid.a() = 1.0f;
  osg::ref_ptr<osg::Vec4Array> lineColour = new osg::Vec4Array(1, &solid);
  outline->setColorArray(lineColour.get(), osg::Array::BIND_OVERALL);
  outline->addPrimitiveSet(new osg::DrawArrays(GL_LINE_LOOP, 0, GLsizei(v->size())));
  outline->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(2.0f));
  geode.addDrawable(outline.get());
}

// What selection adds to a body's material: a warm glow, whatever its colour.
const osg::Vec4 kSelectionGlow(0.32f, 0.26f, 0.04f, 1.0f);

// A geometry (visual or collision) as a transform, body_M_geometry, over one drawable; null
// for a mesh that was not loaded. `materialColours`: a mesh's own colours where it has them.
osg::ref_ptr<osg::MatrixTransform> shapeNode(const Model& m, const GeometryObject& g,
                                             const osg::Vec4& c, bool materialColours) {
  const Frame& body = m.frames.at(g.body);
  osg::ref_ptr<osg::Drawable> drawable;
  if (const auto* box = std::get_if<Box>(&g.shape)) {
    drawable = primitive(
        new osg::Box(osg::Vec3(), float(box->size.x()), float(box->size.y()), float(box->size.z())),
        c);
  } else if (const auto* cyl = std::get_if<Cylinder>(&g.shape)) {
    drawable = primitive(new osg::Cylinder(osg::Vec3(), float(cyl->radius), float(cyl->length)), c);
  } else if (const auto* sphere = std::get_if<Sphere>(&g.shape)) {
    drawable = primitive(new osg::Sphere(osg::Vec3(), float(sphere->radius)), c);
  } else if (const auto* mesh = std::get_if<MeshShape>(&g.shape)) {
    if (!mesh->mesh) return nullptr;
    drawable = meshGeometry(*mesh->mesh, c, materialColours);
  }
  assert(drawable);
  osg::ref_ptr<osg::MatrixTransform> placed = new osg::MatrixTransform;
  placed->setName(g.name);
  // body_M_geometry: both placements are relative to the same parent joint.
  placed->setMatrix(toOsg(body.placement.inverse() * g.placement));
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(drawable.get());
  placed->addChild(geode.get());
  return placed;
}

// The approach axis through the frame origin, `reach` on each side (body frame).
osg::ref_ptr<osg::Geode> approachLine(const SE3& bodyMframe, const Vector3& approach, double reach,
                                      const Colour& colour) {
  const Vector3 a = bodyMframe.R * approach.normalized();
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  v->push_back(toOsg(Vector3(bodyMframe.t - reach * a)));
  v->push_back(toOsg(Vector3(bodyMframe.t + reach * a)));
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setVertexArray(v.get());
  const osg::Vec4 c = toOsg(colour);
  osg::ref_ptr<osg::Vec4Array> colours = new osg::Vec4Array(1, &c);
  g->setColorArray(colours.get(), osg::Array::BIND_OVERALL);
  g->addPrimitiveSet(new osg::DrawArrays(GL_LINES, 0, 2));
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->setName("approach");
  geode->addDrawable(g.get());
  makeUnlit(geode->getOrCreateStateSet());
  geode->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(1.5f));
  return geode;
}

osg::ref_ptr<osg::Geode> clearanceSphere(const Vector3& centre, double radius,
                                         const Colour& colour) {
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->setName("clearance");
  geode->addDrawable(primitive(new osg::Sphere(toOsg(centre), float(radius)), toOsg(colour)));
  makeUnlit(geode->getOrCreateStateSet());
  makeTranslucent(geode->getOrCreateStateSet());
  return geode;
}

}  // namespace

void checkConfiguration(const Model& model, const Vector& q, const char* what) {
  if (q.size() != model.nq) {
    std::ostringstream os;
    os << what << " has " << q.size() << " values, the model has nq = " << model.nq;
    throw std::invalid_argument(os.str());
  }
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) {
      std::ostringstream os;
      os << what << "[" << i << "] (" << model.describeQIndex(i) << ") is " << q[i]
         << ", expected a finite value";
      throw std::invalid_argument(os.str());
    }
}

Scene::Scene(std::shared_ptr<const Model> model, const Vector& q, const SceneOptions& options)
    : model_(model ? std::move(model) : throw std::invalid_argument("Scene: the model is null")),
      options_(options),
      data_(*model_) {
  checkConfiguration(*model_, q);
  if (options.ghostConfiguration)
    checkConfiguration(*model_, *options.ghostConfiguration, "ghost configuration");
  checkColour(options.robotColour, "robot colour");
  checkColour(options.objectColour, "object colour");
  checkColour(options.environmentColour, "environment colour");
  checkColour(options.contactColour, "contact colour");
  checkColour(options.ghostColour, "ghost colour");
  checkColour(options.approachColour, "approach colour");
  checkColour(options.clearanceColour, "clearance colour");
  checkColour(options.collisionColour, "collision colour");
  if (!(options.frameAxisLength > 0.0) || !std::isfinite(options.frameAxisLength))
    throw std::invalid_argument("frame axis length is " + std::to_string(options.frameAxisLength) +
                                ", expected a positive length");
  const Model& m = *model_;
  nodeOfFrame_.assign(m.frames.size(), -1);
  q_ = q;
  framesForwardKinematics(m, data_, q_);

  root_ = new osg::Group;
  root_->setName("afford scene");
  // Geometry carries its colour as a vertex colour; lighting takes it through colour material.
  osg::ref_ptr<osg::Material> material = new osg::Material;
  material->setColorMode(osg::Material::AMBIENT_AND_DIFFUSE);
  material->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.15f, 0.15f, 0.15f, 1));
  material->setShininess(osg::Material::FRONT_AND_BACK, 24.0f);
  root_->getOrCreateStateSet()->setAttributeAndModes(material.get());

  for (const GeometryObject& g : m.visualGeometries) {
    const Frame& body = m.frames.at(g.body);
    assert(body.parentJoint == g.parentJoint);
    Colour colour = options.robotColour;
    if (g.rgba) {
      checkColour(*g.rgba, ("URDF colour of " + g.name).c_str());
      colour = *g.rgba;
    } else if (body.part >= 0) {
      switch (m.parts.at(body.part).kind) {
        case PartKind::Robot:
          colour = options.robotColour;
          break;
        case PartKind::Object:
          colour = options.objectColour;
          break;
        case PartKind::Environment:
          colour = options.environmentColour;
          break;
      }
    }
    osg::ref_ptr<osg::MatrixTransform> placed = shapeNode(m, g, toOsg(colour), true);
    if (!placed) {
      ++skippedGeometries_;
      continue;
    }
    bool translucent = colour[3] < 1.0;
    if (const auto* mesh = std::get_if<MeshShape>(&g.shape); mesh && mesh->mesh)
      for (const MeshColour& c : mesh->mesh->colours) translucent = translucent || c.rgba[3] < 1.0;
    if (translucent) makeTranslucent(placed->getChild(0)->getOrCreateStateSet());
    nodeFor(g.body).visuals->addChild(placed.get());
  }

  if (options.showFrames) {
    const auto annotate = [&](const std::string& link, const SE3& position, double length,
                              const Vector3& approach, double clearance) {
      BodyNode& node = nodeFor(m.frameIndex(link));
      overlaysOf(node).addChild(axisTriad(position, length).get());
      if (!options.showApproach) return;
      overlaysOf(node).addChild(
          approachLine(position, approach, 2.0 * length + clearance, options.approachColour).get());
      if (clearance > 0.0)
        overlaysOf(node).addChild(
            clearanceSphere(position.t, clearance, options.clearanceColour).get());
    };
    for (const GripperAnnotation& a : m.grippers)
      annotate(a.link, a.position, options.frameAxisLength, Vector3::UnitX(), a.clearance);
    for (const HandleAnnotation& a : m.handles)
      annotate(a.link, a.position, 0.7 * options.frameAxisLength, a.approachingDirection,
               a.clearance);
  }
  if (options.showContacts) {
    for (const ContactAnnotation& c : m.contacts) {
      osg::Geode& geode = overlaysOf(nodeFor(m.frameIndex(c.link)));
      makeUnlit(geode.getOrCreateStateSet());
      for (const auto& polygon : c.polygons) {
        std::vector<Vector3> points;
        for (int i : polygon) points.push_back(c.points.at(i));
        addContactPolygon(geode, points, options.contactColour);
      }
    }
  }

  if (options.ghostConfiguration) {
    ghostRoot_ = new osg::Group;
    ghostRoot_->setName("ghost");
    osg::StateSet* s = ghostRoot_->getOrCreateStateSet();
    // One translucent colour for the whole ghost: the material overrides the geometry's
    // colours (colour material off) and the ghost's own state.
    osg::ref_ptr<osg::Material> ghostMaterial = new osg::Material;
    ghostMaterial->setColorMode(osg::Material::OFF);
    const osg::Vec4 gc = toOsg(options.ghostColour);
    ghostMaterial->setDiffuse(osg::Material::FRONT_AND_BACK, gc);
    ghostMaterial->setAmbient(osg::Material::FRONT_AND_BACK, gc * 0.6f);
    s->setAttributeAndModes(ghostMaterial.get(),
                            osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE);
    makeTranslucent(s);
    for (BodyNode& b : bodies_) {
      b.ghostTransform = new osg::MatrixTransform;
      b.ghostTransform->addChild(b.visuals.get());
      ghostRoot_->addChild(b.ghostTransform.get());
    }
    root_->addChild(ghostRoot_.get());
    Data ghostData(m);
    place(m, ghostData, *options.ghostConfiguration, bodies_, true);
  }
  if (options.showCollision) setCollisionVisible(true);
}

Scene::BodyNode& Scene::nodeFor(FrameIndex frame) {
  const Model& m = *model_;
  assert(frame >= 0 && frame < int(m.frames.size()));
  if (nodeOfFrame_[std::size_t(frame)] >= 0) return bodies_[std::size_t(nodeOfFrame_[frame])];
  BodyNode b;
  b.frame = frame;
  b.transform = new osg::MatrixTransform;
  b.transform->setName(m.frames[frame].name);
  b.transform->setMatrix(toOsg(data_.oMf[frame]));
  b.highlight = new osg::Group;
  b.highlight->setName("visual");
  b.visuals = new osg::Group;
  b.highlight->addChild(b.visuals.get());
  b.transform->addChild(b.highlight.get());
  root_->addChild(b.transform.get());
  nodeOfFrame_[std::size_t(frame)] = int(bodies_.size());
  bodies_.push_back(b);
  return bodies_.back();
}

osg::Geode& Scene::overlaysOf(BodyNode& node) {
  if (!node.overlays) {
    node.overlays = new osg::Geode;
    node.overlays->setName("overlays");
    node.transform->addChild(node.overlays.get());
  }
  return *node.overlays;
}

void Scene::buildCollision() {
  const Model& m = *model_;
  const osg::Vec4 colour = toOsg(options_.collisionColour);
  for (const GeometryObject& g : m.collisionGeometries) {
    osg::ref_ptr<osg::MatrixTransform> placed = shapeNode(m, g, colour, false);
    if (!placed) continue;  // the builder requires collision meshes: never happens
    BodyNode& node = nodeFor(g.body);
    if (!node.collision) {
      node.collision = new osg::Group;
      node.collision->setName("collision");
      makeTranslucent(node.collision->getOrCreateStateSet());
      // Drawn over the visual geometry that usually coincides with it.
      node.collision->getOrCreateStateSet()->setAttributeAndModes(
          new osg::PolygonOffset(-1.0f, -1.0f));
      node.transform->addChild(node.collision.get());
    }
    node.collision->addChild(placed.get());
  }
  collisionBuilt_ = true;
  for (BodyNode& node : bodies_) applyHighlight(node);
}

void Scene::setCollisionVisible(bool visible) {
  if (visible && !collisionBuilt_) buildCollision();
  collisionVisible_ = visible;
  for (BodyNode& node : bodies_)
    if (node.collision) node.collision->setNodeMask(visible ? ~0u : 0u);
}

void Scene::applyHighlight(BodyNode& node) const {
  const bool on = std::binary_search(highlighted_.begin(), highlighted_.end(), node.frame);
  const bool selected = std::binary_search(selected_.begin(), selected_.end(), node.frame);
  const auto set = [&](osg::Group* group, double alpha) {
    if (!group) return;
    osg::StateSet* s = group->getOrCreateStateSet();
    if (osg::StateAttribute* old = s->getAttribute(osg::StateAttribute::MATERIAL))
      s->removeAttribute(old);
    if (!on && !selected) return;
    osg::ref_ptr<osg::Material> material = new osg::Material;
    material->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.15f, 0.15f, 0.15f, 1));
    material->setShininess(osg::Material::FRONT_AND_BACK, 24.0f);
    if (on) {
      // Colour material off: the highlight replaces the geometry's vertex colours.
      material->setColorMode(osg::Material::OFF);
      osg::Vec4 c = toOsg(highlightColour_);
      c.a() = float(alpha);
      material->setDiffuse(osg::Material::FRONT_AND_BACK, c);
      material->setAmbient(osg::Material::FRONT_AND_BACK, c * 0.6f);
    } else {
      material->setColorMode(osg::Material::AMBIENT_AND_DIFFUSE);  // the geometry's colours
    }
    if (selected) material->setEmission(osg::Material::FRONT_AND_BACK, kSelectionGlow);
    s->setAttributeAndModes(material.get(), osg::StateAttribute::ON);
  };
  set(node.highlight.get(), highlightColour_[3]);
  set(node.collision.get(), options_.collisionColour[3]);
}

namespace {
std::vector<FrameIndex> checkedBodies(const Model& model, const std::vector<FrameIndex>& bodies,
                                      const char* what) {
  for (FrameIndex f : bodies)
    if (f < 0 || f >= int(model.frames.size()))
      throw std::invalid_argument(std::string(what) + ": frame index " + std::to_string(f) +
                                  " is out of range (the model has " +
                                  std::to_string(model.frames.size()) + " frames)");
  std::vector<FrameIndex> out = bodies;
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}
}  // namespace

void Scene::setHighlightedBodies(const std::vector<FrameIndex>& bodies, const Colour& colour) {
  checkColour(colour, "highlight colour");
  highlighted_ = checkedBodies(*model_, bodies, "setHighlightedBodies");
  highlightColour_ = colour;
  for (BodyNode& node : bodies_) applyHighlight(node);
}

void Scene::setSelectedBodies(const std::vector<FrameIndex>& bodies) {
  selected_ = checkedBodies(*model_, bodies, "setSelectedBodies");
  for (BodyNode& node : bodies_) applyHighlight(node);
}

osg::MatrixTransform* Scene::bodyNode(FrameIndex body) const {
  if (body < 0 || body >= int(nodeOfFrame_.size()) || nodeOfFrame_[std::size_t(body)] < 0)
    return nullptr;
  return bodies_[std::size_t(nodeOfFrame_[std::size_t(body)])].transform.get();
}

std::optional<PickHit> Scene::pick(const Ray& ray, double maxDistance,
                                   const PartFilter& accept) const {
  return pickCollision(*model_, data_, ray, maxDistance, accept);
}

void Scene::place(const Model& model, Data& data, const Vector& q, std::vector<BodyNode>& bodies,
                  bool ghost) {
  framesForwardKinematics(model, data, q);
  for (BodyNode& b : bodies) {
    osg::MatrixTransform* t = ghost ? b.ghostTransform.get() : b.transform.get();
    if (!t) continue;  // a body node made after the ghost (collision geometry only)
    t->setMatrix(toOsg(data.oMf[b.frame]));
  }
}

void Scene::setConfiguration(const Vector& q) {
  checkConfiguration(*model_, q);
  place(*model_, data_, q, bodies_, false);
  q_ = q;
}

void Scene::setGhostConfiguration(const Vector& q) {
  if (!hasGhost())
    throw std::invalid_argument(
        "setGhostConfiguration: the scene was built without a ghost configuration");
  checkConfiguration(*model_, q, "ghost configuration");
  Data ghostData(*model_);
  place(*model_, ghostData, q, bodies_, true);
}

AxisAlignedBox Scene::bounds(const Matrix3& axes) const {
  osg::ComputeBoundsVisitor visitor;
  // Each drawable's own box, carried through the transforms and then into `axes`.
  SE3 axesMworld;
  axesMworld.R = axes.transpose();
  osg::Matrix start = toOsg(axesMworld);
  visitor.pushMatrix(start);
  root_->accept(visitor);
  const osg::BoundingBox& b = visitor.getBoundingBox();
  AxisAlignedBox out;
  if (!b.valid()) return out;
  out.min = Vector3(b.xMin(), b.yMin(), b.zMin());
  out.max = Vector3(b.xMax(), b.yMax(), b.zMax());
  return out;
}

void addKeyLight(osg::Group& root) {
  osg::ref_ptr<osg::Light> key = new osg::Light(1);
  // Directional (w = 0), from above, front (-y) and left (-x), in world coordinates.
  key->setPosition(osg::Vec4(-0.5f, -0.7f, 1.0f, 0.0f));
  key->setAmbient(osg::Vec4(0, 0, 0, 1));
  key->setDiffuse(osg::Vec4(0.45f, 0.45f, 0.43f, 1));
  key->setSpecular(osg::Vec4(0.25f, 0.25f, 0.25f, 1));
  osg::ref_ptr<osg::LightSource> source = new osg::LightSource;
  source->setLight(key.get());
  source->setStateSetModes(*root.getOrCreateStateSet(), osg::StateAttribute::ON);
  // Relative reference frame (the default): fixed in the world; ABSOLUTE_RF would fix it to
  // the camera, a second headlight.
  root.addChild(source.get());
}

}  // namespace afford::render
