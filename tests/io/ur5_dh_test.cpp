// UR5 forward kinematics from the imported URDF against Universal Robots' published DH table.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "afford/io/urdf.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

// Standard DH: T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
std::vector<SE3> dhFrames(const Eigen::Matrix<double, 6, 1>& q) {
  const double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  std::vector<SE3> out;
  SE3 T;
  for (int i = 0; i < 6; ++i) {
    T = T * SE3(exp3(q[i] * Vector3::UnitZ()), Vector3::Zero()) *
        SE3::translation(Vector3(a[i], 0, d[i])) *
        SE3(exp3(alpha[i] * Vector3::UnitX()), Vector3::Zero());
    out.push_back(T);
  }
  return out;
}

// DH frame 0 is the UR controller's base frame: the URDF's `base` link (base_link turned by pi
// about z). DH frame 6 is the flange: `tool0`. DH frame 5's origin is `wrist_3_link`'s.
void compare(const RobotDescription& robot, double tol) {
  ModelBuilder b;
  b.add("ur5", robot);
  const auto model = b.build();
  const Model& m = *model;
  ASSERT_EQ(m.nq, 6);
  Data data(m);
  std::mt19937_64 rng(5);
  const FrameIndex base = m.frameIndex("ur5/base"), tool0 = m.frameIndex("ur5/tool0"),
                   wrist3 = m.frameIndex("ur5/wrist_3_link");
  for (int k = 0; k < 50; ++k) {
    const Vector q = randomConfiguration(m, rng);
    framesForwardKinematics(m, data, q);
    const SE3 baseInv = data.oMf[base].inverse();
    const auto dh = dhFrames(q.head<6>());
    EXPECT_LT(((baseInv * data.oMf[tool0]).t - dh[5].t).norm(), tol) << q.transpose();
    EXPECT_LT(((baseInv * data.oMf[wrist3]).t - dh[4].t).norm(), tol) << q.transpose();
  }
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Ur5Dh, ForwardKinematicsMatchesPublishedDhParameters) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const auto path = data / "example-robot-data/robots/ur_description/urdf/ur5_robot.urdf";
  ImportOptions o;
  o.packageRoots = {data};
  o.useRosPackagePath = false;
  o.loadVisualMeshes = false;
  // The file writes pi/2 and pi to 9 digits (1.570796325, 3.14159265): up to ~3e-9 m at the
  // tool. With those constants written at full precision the match is exact to rounding.
  std::string text = readFile(path);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"1.570796325", "1.5707963267948966"},
        {"3.14159265", "3.141592653589793"}}) {
    for (std::size_t at = text.find(from); at != std::string::npos;
         at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  }
  const RobotDescription exact =
      parseUrdfString(text, path.string() + " (full-precision pi)", path.parent_path(), o);
  compare(exact, 1e-9);
  compare(loadUrdfFile(path, o), 1e-8);
}

}  // namespace
}  // namespace afford
