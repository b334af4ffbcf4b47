#include "test_support.hpp"

#include "afford/io/urdf.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <vector>

#include "afford/cell/examples.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford::test {

CommandRun runCommand(const std::string& command) {
  CommandRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

std::optional<std::filesystem::path> sharedDataDir() {
  if (const char* env = std::getenv("AFFORD_SHARED_DATA"); env && *env) {
    std::filesystem::path p(env);
    if (std::filesystem::is_directory(p)) return p;
    return std::nullopt;
  }
  const std::filesystem::path p =
      std::filesystem::path(AFFORD_SOURCE_DIR) / ".." / "shared" / "data";
  if (std::filesystem::is_directory(p)) return std::filesystem::canonical(p);
  return std::nullopt;
}

LinkDescription boxLink(const std::string& name, const Vector3& size, const SE3& origin) {
  LinkDescription l;
  l.name = name;
  GeometryDescription g;
  g.name = name + "_box";
  g.origin = origin;
  g.shape = Box{size};
  l.collisions.push_back(g);
  l.visuals.push_back(g);
  return l;
}

RobotDescription serialChain(const std::string& name, const std::vector<JointType>& types,
                             const std::vector<SE3>& origins, const std::vector<Vector3>& axes) {
  RobotDescription r;
  r.name = name;
  for (std::size_t k = 0; k <= types.size(); ++k)
    r.links.push_back(boxLink("link" + std::to_string(k), Vector3(0.1, 0.1, 0.1)));
  for (std::size_t k = 0; k < types.size(); ++k) {
    JointDescription j;
    j.name = "joint" + std::to_string(k + 1);
    j.type = types[k];
    j.parentLink = "link" + std::to_string(k);
    j.childLink = "link" + std::to_string(k + 1);
    j.origin = origins[k];
    j.axis = axes[k];
    if (types[k] == JointType::Revolute) {
      j.limits.lower = {-3.0};
      j.limits.upper = {3.0};
    } else if (types[k] == JointType::Prismatic) {
      j.limits.lower = {-0.5};
      j.limits.upper = {0.5};
    } else if (types[k] == JointType::Planar || types[k] == JointType::Floating) {
      j.limits.lower = {-2.0, -2.0, -2.0};
      j.limits.upper = {2.0, 2.0, 2.0};
    }
    r.joints.push_back(j);
  }
  return r;
}

std::shared_ptr<const Model> allJointTypesModel() {
  const std::vector<JointType> types{JointType::Revolute,  JointType::Continuous,
                                     JointType::Prismatic, JointType::Revolute,
                                     JointType::Fixed,     JointType::Revolute};
  const std::vector<SE3> origins{SE3::fromRpy(Vector3(0.1, 0.0, 0.3), Vector3(0.0, 0.0, 0.2)),
                                 SE3::fromRpy(Vector3(0.0, 0.2, 0.1), Vector3(0.3, -0.2, 0.0)),
                                 SE3::fromRpy(Vector3(0.3, 0.0, 0.0), Vector3(0.0, 0.5, 0.0)),
                                 SE3::fromRpy(Vector3(0.0, 0.0, 0.25), Vector3(0.1, 0.0, -0.4)),
                                 SE3::fromRpy(Vector3(0.05, 0.0, 0.1), Vector3(0.0, 0.0, 1.0)),
                                 SE3::fromRpy(Vector3(0.0, 0.1, 0.0), Vector3(0.0, 0.3, 0.0))};
  const std::vector<Vector3> axes{Vector3(0, 0, 1), Vector3(1, 1, 0).normalized(),
                                  Vector3(1, 0, 0), Vector3(0, 1, 0),
                                  Vector3(1, 0, 0), Vector3(0.2, 0.3, 1).normalized()};
  RobotDescription arm = serialChain("arm", types, origins, axes);
  MimicDescription mimic;
  mimic.joint = "joint4";
  mimic.multiplier = -0.7;
  mimic.offset = 0.1;
  arm.joints[5].mimic = mimic;
  // Masses with off-origin centres, for the centre-of-mass tests.
  for (std::size_t k = 0; k < arm.links.size(); ++k) {
    arm.links[k].mass = 0.5 + 0.25 * static_cast<double>(k);
    arm.links[k].centerOfMass = Vector3(0.05 * double(k), -0.03, 0.02 * double(k % 3));
  }

  PartOptions armOptions;
  armOptions.rootJoint = JointType::Planar;
  armOptions.basePose = SE3::fromRpy(Vector3(0.2, -0.1, 0.05), Vector3(0, 0, 0.3));
  armOptions.rootLower = Vector3(-1, -1, 0);
  armOptions.rootUpper = Vector3(1, 1, 0);

  RobotDescription box;
  box.name = "box";
  box.links.push_back(boxLink("base_link", Vector3(0.1, 0.2, 0.05)));
  box.links.back().mass = 0.3;
  box.links.back().centerOfMass = Vector3(0.01, 0.02, -0.01);
  PartOptions boxOptions;
  boxOptions.kind = PartKind::Object;
  boxOptions.rootJoint = JointType::Floating;
  boxOptions.rootLower = Vector3(-1, -1, 0);
  boxOptions.rootUpper = Vector3(1, 1, 1);

  ModelBuilder b;
  b.add("arm", arm, nullptr, armOptions);
  b.add("box", box, nullptr, boxOptions);
  b.addOperationalFrame("arm/tool", "arm/link6",
                        SE3::fromRpy(Vector3(0.0, 0.0, 0.1), Vector3(0.3, 0.2, 0.1)));
  return b.build();
}

std::shared_ptr<const Model> romeoModel(const std::filesystem::path& data,
                                        RobotDescription* description) {
  ImportOptions o;
  o.packageRoots = {data};
  o.useRosPackagePath = false;
  o.loadVisualMeshes = false;
  const RobotDescription romeo =
      loadUrdfFile(data / "example-robot-data/robots/romeo_description/urdf/romeo.urdf", o);
  if (description) *description = romeo;
  PartOptions po;
  po.rootJoint = JointType::Floating;
  po.rootLower = Vector3(-1, -1, 0);
  po.rootUpper = Vector3(1, 1, 2);
  ModelBuilder b;
  b.add("romeo", romeo, nullptr, po);
  return b.build();
}

Matrix6X finiteDifferenceLocalJacobian(const Model& model, FrameIndex frame, const Vector& q,
                                       double h) {
  Data data(model);
  Matrix6X J(6, model.nv);
  forwardKinematics(model, data, q);
  const SE3 M0 = framePlacement(model, data, frame);
  for (int k = 0; k < model.nv; ++k) {
    Vector v = Vector::Zero(model.nv);
    v[k] = h;
    forwardKinematics(model, data, integrate(model, q, v));
    const SE3 Mp = framePlacement(model, data, frame);
    forwardKinematics(model, data, integrate(model, q, -v));
    const SE3 Mm = framePlacement(model, data, frame);
    J.col(k) = (log6(M0.inverse() * Mp) - log6(M0.inverse() * Mm)) / (2 * h);
  }
  return J;
}

void writeBoxStl(const std::filesystem::path& file, const Vector3& size) {
  const Vector3 h = size / 2;
  std::vector<std::array<Vector3, 3>> triangles;
  for (int axis = 0; axis < 3; ++axis)
    for (const double sign : {1.0, -1.0}) {
      const Vector3 n = sign * Vector3::Unit(axis);
      const Vector3 u = Vector3::Unit((axis + 1) % 3), v = n.cross(u);
      const Vector3 c = n.cwiseProduct(h);
      const double hu = u.cwiseAbs().dot(h), hv = v.cwiseAbs().dot(h);
      const Vector3 p[4] = {c + hu * u + hv * v, c - hu * u + hv * v, c - hu * u - hv * v,
                            c + hu * u - hv * v};
      triangles.push_back({p[0], p[1], p[2]});
      triangles.push_back({p[0], p[2], p[3]});
    }
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  const char header[80] = "afford test box";
  out.write(header, 80);
  const std::uint32_t count = static_cast<std::uint32_t>(triangles.size());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : triangles) {
    const Vector3 n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    const float normal[3] = {float(n.x()), float(n.y()), float(n.z())};
    out.write(reinterpret_cast<const char*>(normal), 12);
    for (const Vector3& p : t) {
      const float f[3] = {float(p.x()), float(p.y()), float(p.z())};
      out.write(reinterpret_cast<const char*>(f), 12);
    }
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  }
}

std::shared_ptr<const Problem> cachedExampleProblem(const std::string& name, int acmSamples) {
  static std::map<std::pair<std::string, int>, std::shared_ptr<const Problem>> cache;
  auto& p = cache[{name, acmSamples}];
  if (!p) {
    ProblemOptions o;
    o.acm.samples = acmSamples;
    p = buildProblem(exampleCell(name), ImportOptions(), o);
  }
  return p;
}

}  // namespace afford::test
