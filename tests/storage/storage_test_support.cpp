#include "storage_test_support.hpp"

#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>

namespace afford::storage::test {

TempFolder::TempFolder() {
  std::random_device device;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("afford-storage-") + (info ? info->name() : "test") + "-" +
                     std::to_string(getpid()) + "-" + std::to_string(device());
  for (char& ch : name)
    if (ch == '/') ch = '_';
  path_ = std::filesystem::temp_directory_path() / name;
  std::filesystem::create_directories(path_);
}

TempFolder::~TempFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string storageErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const StorageError& e) {
    return e.what();
  }
  return "";
}

void rawSql(const std::filesystem::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  EXPECT_EQ(rc, SQLITE_OK) << (error ? error : "") << "\n" << sql;
  sqlite3_free(error);
  sqlite3_close(db);
}

std::string dumpContents(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::vector<std::string> tables;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT name FROM sqlite_schema WHERE type = 'table' ORDER BY name", -1,
                     &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW)
    tables.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)));
  sqlite3_finalize(s);
  std::ostringstream out;
  for (const std::string& table : tables) {
    out << "table " << table << "\n";
    const std::string sql = "SELECT * FROM \"" + table + "\" ORDER BY rowid";
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
    while (sqlite3_step(s) == SQLITE_ROW) {
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        if (sqlite3_column_type(s, c) == SQLITE_BLOB) {
          const auto* p = static_cast<const unsigned char*>(sqlite3_column_blob(s, c));
          out << "x'";
          for (int k = 0; k < sqlite3_column_bytes(s, c); ++k)
            out << "0123456789abcdef"[p[k] >> 4] << "0123456789abcdef"[p[k] & 15];
          out << "'|";
        } else if (sqlite3_column_type(s, c) == SQLITE_NULL) {
          out << "NULL|";
        } else {
          out << sqlite3_column_text(s, c) << "|";
        }
      }
      out << "\n";
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return out.str();
}

namespace {

void expectSamePose(const SE3& a, const SE3& b, const std::string& what) {
  EXPECT_TRUE(a.R == b.R && a.t == b.t) << what;
}

}  // namespace

void expectSameCell(const CellDescription& expected, const CellDescription& actual) {
  EXPECT_EQ(expected.name, actual.name);
  EXPECT_EQ(expected.summary, actual.summary);
  ASSERT_EQ(expected.parts.size(), actual.parts.size());
  for (std::size_t k = 0; k < expected.parts.size(); ++k) {
    const CellPart& e = expected.parts[k];
    const CellPart& a = actual.parts[k];
    SCOPED_TRACE("part " + e.prefix);
    EXPECT_EQ(e.prefix, a.prefix);
    EXPECT_EQ(e.kind, a.kind);
    EXPECT_EQ(e.rootJoint, a.rootJoint);
    expectSamePose(e.basePose, a.basePose, "base pose");
    EXPECT_EQ(e.rootLower, a.rootLower);
    EXPECT_EQ(e.rootUpper, a.rootUpper);
    EXPECT_EQ(e.source.urdfName, a.source.urdfName);
    EXPECT_EQ(e.source.urdf, a.source.urdf);
    EXPECT_EQ(e.source.srdfName, a.source.srdfName);
    EXPECT_EQ(e.source.srdf, a.source.srdf);
    EXPECT_EQ(e.source.baseDirectory, a.source.baseDirectory);
    EXPECT_EQ(e.source.meshes, a.source.meshes);
    ASSERT_TRUE(a.annotations.has_value());
    const PartAnnotations ea = annotationsOf(e);
    const PartAnnotations aa = annotationsOf(a);
    ASSERT_EQ(ea.grippers.size(), aa.grippers.size());
    for (std::size_t g = 0; g < ea.grippers.size(); ++g) {
      EXPECT_EQ(ea.grippers[g].name, aa.grippers[g].name);
      EXPECT_EQ(ea.grippers[g].link, aa.grippers[g].link);
      expectSamePose(ea.grippers[g].position, aa.grippers[g].position, ea.grippers[g].name);
      EXPECT_EQ(ea.grippers[g].clearance, aa.grippers[g].clearance);
      EXPECT_EQ(ea.grippers[g].disabledCollisionLinks, aa.grippers[g].disabledCollisionLinks);
    }
    ASSERT_EQ(ea.handles.size(), aa.handles.size());
    for (std::size_t h = 0; h < ea.handles.size(); ++h) {
      const HandleAnnotation &eh = ea.handles[h], &ah = aa.handles[h];
      EXPECT_EQ(eh.name, ah.name);
      EXPECT_EQ(eh.link, ah.link);
      expectSamePose(eh.position, ah.position, eh.name);
      EXPECT_EQ(eh.clearance, ah.clearance);
      EXPECT_EQ(eh.mask, ah.mask);
      EXPECT_EQ(eh.maskComplement, ah.maskComplement);
      EXPECT_EQ(eh.approachingDirection, ah.approachingDirection);
    }
    ASSERT_EQ(ea.contacts.size(), aa.contacts.size());
    for (std::size_t c = 0; c < ea.contacts.size(); ++c) {
      EXPECT_EQ(ea.contacts[c].name, aa.contacts[c].name);
      EXPECT_EQ(ea.contacts[c].link, aa.contacts[c].link);
      EXPECT_EQ(ea.contacts[c].points, aa.contacts[c].points);
      EXPECT_EQ(ea.contacts[c].polygons, aa.contacts[c].polygons);
    }
  }
  EXPECT_EQ(expected.initialJointValues, actual.initialJointValues);
  EXPECT_EQ(expected.goalJointValues, actual.goalJointValues);
  ASSERT_EQ(expected.graphRules.size(), actual.graphRules.size());
  for (std::size_t k = 0; k < expected.graphRules.size(); ++k) {
    EXPECT_EQ(expected.graphRules[k].grippers, actual.graphRules[k].grippers);
    EXPECT_EQ(expected.graphRules[k].handles, actual.graphRules[k].handles);
    EXPECT_EQ(expected.graphRules[k].allow, actual.graphRules[k].allow);
  }
  EXPECT_EQ(expected.graphWeights, actual.graphWeights);
}

void expectSameTrajectory(const RunTrajectory& e, const RunTrajectory& a) {
  EXPECT_EQ(e.coordinateNames, a.coordinateNames);
  EXPECT_EQ(e.velocityNames, a.velocityNames);
  EXPECT_EQ(e.times, a.times);
  EXPECT_EQ(e.configurations, a.configurations);
  EXPECT_EQ(e.velocities, a.velocities);
  EXPECT_EQ(e.parameters, a.parameters);
  EXPECT_EQ(e.segments, a.segments);
  EXPECT_EQ(e.transitionNames, a.transitionNames);
  EXPECT_EQ(e.transitions, a.transitions);
  EXPECT_EQ(e.stops, a.stops);
  EXPECT_EQ(e.events, a.events);
  EXPECT_EQ(e.duration, a.duration);
  EXPECT_EQ(e.slowdown, a.slowdown);
}

void expectSameStatistics(const PlannerStatistics& e, const PlannerStatistics& a) {
  EXPECT_EQ(e.time, a.time);
  EXPECT_EQ(e.iterations, a.iterations);
  EXPECT_EQ(e.nodes, a.nodes);
  EXPECT_EQ(e.connectedComponents, a.connectedComponents);
  EXPECT_EQ(e.statesReached, a.statesReached);
  EXPECT_EQ(e.leaves, a.leaves);
  EXPECT_EQ(e.eDistribution, a.eDistribution);
  EXPECT_EQ(e.eFoliation, a.eFoliation);
  EXPECT_EQ(e.pathLength, a.pathLength);
  EXPECT_EQ(e.optimizedLength, a.optimizedLength);
  EXPECT_EQ(e.duration, a.duration);
  ASSERT_EQ(e.transitions.size(), a.transitions.size());
  for (std::size_t k = 0; k < e.transitions.size(); ++k) {
    EXPECT_EQ(e.transitions[k].name, a.transitions[k].name);
    EXPECT_EQ(e.transitions[k].tries, a.transitions[k].tries);
    EXPECT_EQ(e.transitions[k].projectionFailures, a.transitions[k].projectionFailures);
    EXPECT_EQ(e.transitions[k].continuityFailures, a.transitions[k].continuityFailures);
    EXPECT_EQ(e.transitions[k].collisionFailures, a.transitions[k].collisionFailures);
    EXPECT_EQ(e.transitions[k].successes, a.transitions[k].successes);
  }
}

RunTrajectory syntheticTrajectory(std::size_t samples, double offset) {
  RunTrajectory t;
  t.coordinateNames = {"arm/j1", "base/root cos", "base/root sin"};
  t.velocityNames = {"arm/j1", "base/root"};
  t.transitionNames = {"free > grasp", "grasp > free"};
  for (std::size_t k = 0; k < samples; ++k) {
    const double s = double(k) / double(std::max<std::size_t>(samples - 1, 1));
    t.times.push_back(2.0 * s + offset);
    t.configurations.push_back((Vector(3) << s + offset, std::cos(s), std::sin(s)).finished());
    t.velocities.push_back((Vector(2) << 0.5, -1.0 / 3.0).finished());
    t.parameters.push_back(s);
    t.segments.push_back(k < samples / 2 ? 0 : 1);
    t.transitions.push_back(k == 0 ? -1 : (k < samples / 2 ? 0 : 1));
  }
  t.stops = {0, int(samples / 2), int(samples - 1)};
  t.events = {{1.0 + offset, 0.5, "arm/hand", "box/handle", GripperEvent::Kind::Close}};
  t.duration = t.times.back();
  t.slowdown = 1.25;
  return t;
}

void writeCubeStl(const std::filesystem::path& file, double side) {
  const float h = float(side / 2);
  const float v[8][3] = {{-h, -h, -h}, {h, -h, -h}, {h, h, -h}, {-h, h, -h},
                         {-h, -h, h},  {h, -h, h},  {h, h, h},  {-h, h, h}};
  const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                            {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::ofstream out(file, std::ios::binary);
  char header[80] = "afford storage test cube";
  out.write(header, 80);
  const std::uint32_t count = 12;
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : faces) {
    const float normal[3] = {0, 0, 0};
    out.write(reinterpret_cast<const char*>(normal), 12);
    for (int i : f) out.write(reinterpret_cast<const char*>(v[i]), 12);
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  }
}

std::string meshUrdf(const std::string& robotName, const std::string& meshUri) {
  return "<robot name=\"" + robotName +
         "\"><link name=\"body\"><visual><geometry><mesh filename=\"" + meshUri +
         "\"/></geometry></visual><collision><geometry><mesh filename=\"" + meshUri +
         "\"/></geometry></collision></link></robot>";
}

}  // namespace afford::storage::test
