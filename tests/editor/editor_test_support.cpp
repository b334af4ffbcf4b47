#include "editor_test_support.hpp"

#include <fstream>
#include <random>

#include "afford/cell/examples.hpp"

namespace afford::editor::test {

TempFolder::TempFolder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  path_ = std::filesystem::temp_directory_path() /
          (std::string("afford_editor_") + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempFolder::~TempFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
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
  const char header[80] = "afford editor test box";
  out.write(header, 80);
  const std::uint32_t count = std::uint32_t(triangles.size());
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

ProjectState pickPlace() {
  ProjectState s;
  s.cell = exampleCell("pick-place");
  return s;
}

std::string differenceText(const ProjectState& a, const ProjectState& b) {
  std::string out;
  for (const std::string& d : differences(a, b)) out += d + "; ";
  return out;
}

}  // namespace afford::editor::test
