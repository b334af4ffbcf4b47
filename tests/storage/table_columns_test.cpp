// The column declarations the project file's tables are written and read through: a row of
// every field type round-trips through a real SQLite table made from the declaration's own
// INSERT and SELECT, NULL stands for an absent optional, results are read by name whatever
// their position, and a name the statement does not have is refused with the statement.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sqlite.hpp"
#include "table_columns.hpp"

namespace afford::storage::detail {
namespace {

struct Row {
  std::string name;
  double value = 0.0;
  bool flag = false;
  int count = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> names;
  std::vector<double> numbers;
  std::vector<int> indices;
  SE3 pose;
  Vector3 bounds = Vector3::Zero();
  DofMask mask{};
  std::optional<DofMask> complement;
  std::optional<double> threshold;
  JointType joint = JointType::Fixed;
  Bytes bytes;
};

const Columns<Row> kRowColumns{
    column<Row>("name", &Row::name),
    column<Row>("value", &Row::value),
    column<Row>("flag", &Row::flag),
    column<Row>("count", &Row::count),
    column<Row>("seed", &Row::seed),
    column<Row>("names", &Row::names),
    column<Row>("numbers", &Row::numbers),
    column<Row>("indices", &Row::indices),
    column<Row>("pose", &Row::pose),
    column<Row>(
        "bounds_y", [](auto& r) -> auto& { return r.bounds[1]; }),
    column<Row>("mask", &Row::mask),
    column<Row>("complement", &Row::complement),
    column<Row>("threshold", &Row::threshold),
    column<Row>("joint", &Row::joint),
    column<Row>("bytes", &Row::bytes),
};

class TableColumns : public ::testing::Test {
 protected:
  TableColumns() : db(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_MEMORY, 0) {
    // The columns in another order than the declaration's, and one it does not name.
    db.execute(
        "CREATE TABLE rows (id INTEGER PRIMARY KEY, position INTEGER, bytes BLOB, joint TEXT, "
        "threshold REAL, complement INTEGER, mask INTEGER, bounds_y REAL, pose BLOB, "
        "indices BLOB, numbers BLOB, names TEXT, seed INTEGER, count INTEGER, flag INTEGER, "
        "value REAL, name TEXT, unrelated TEXT)",
        "test");
  }
  Connection db;
};

TEST_F(TableColumns, EveryFieldTypeRoundTripsByName) {
  Row full;
  full.name = "arm/gripper";
  full.value = -0.125;
  full.flag = true;
  full.count = -7;
  full.seed = 0xfedcba9876543210ull;  // above 2^63: the bits as SQLite's signed integer
  full.names = {"a", "b \"quoted\""};
  full.numbers = {1.5, -2.25, std::numeric_limits<double>::infinity()};
  full.indices = {0, -1, 2147483647};
  full.pose = SE3(Eigen::AngleAxisd(0.3, Vector3::UnitZ()).toRotationMatrix(), Vector3(1, 2, 3));
  full.bounds = Vector3(0, 4.5, 0);
  full.mask = {true, false, true, false, false, true};
  full.complement = DofMask{false, true, false, true, true, false};
  full.threshold = 1e-6;
  full.joint = JointType::Planar;
  full.bytes = {std::string("\0binary\xff", 8)};
  Row empty;  // optionals absent: NULL
  EXPECT_EQ(kRowColumns.insertInto("rows", {"position"}),
            "INSERT INTO rows (position, name, value, flag, count, seed, names, numbers, "
            "indices, pose, bounds_y, mask, complement, threshold, joint, bytes) VALUES "
            "(:position, :name, :value, :flag, :count, :seed, :names, :numbers, :indices, "
            ":pose, :bounds_y, :mask, :complement, :threshold, :joint, :bytes)");
  {
    Statement insert(db, kRowColumns.insertInto("rows", {"position"}), "test");
    for (int k : {0, 1}) {
      insert.bind(":position", k);
      kRowColumns.bind(insert, k == 0 ? full : empty);
      insert.run();
    }
  }
  {
    Statement nulls(db,
                    "SELECT complement IS NULL AS c, threshold IS NULL AS t FROM rows "
                    "WHERE position = 1",
                    "test");
    ASSERT_TRUE(nulls.step());
    EXPECT_EQ(nulls.integer("c"), 1);
    EXPECT_EQ(nulls.integer("t"), 1);
  }
  Statement select(db, kRowColumns.selectFrom("rows", "ORDER BY position", {"id"}), "test");
  std::vector<Row> rows;
  while (select.step()) rows.push_back(kRowColumns.read(select));
  ASSERT_EQ(rows.size(), 2u);
  const Row& r = rows[0];
  EXPECT_EQ(r.name, full.name);
  EXPECT_EQ(r.value, full.value);
  EXPECT_EQ(r.flag, full.flag);
  EXPECT_EQ(r.count, full.count);
  EXPECT_EQ(r.seed, full.seed);
  EXPECT_EQ(r.names, full.names);
  EXPECT_EQ(r.numbers, full.numbers);
  EXPECT_EQ(r.indices, full.indices);
  EXPECT_TRUE(r.pose.R == full.pose.R && r.pose.t == full.pose.t);
  EXPECT_EQ(r.bounds[1], 4.5);
  EXPECT_EQ(r.mask, full.mask);
  EXPECT_EQ(r.complement, full.complement);
  EXPECT_EQ(r.threshold, full.threshold);
  EXPECT_EQ(r.joint, full.joint);
  EXPECT_EQ(r.bytes, full.bytes);
  EXPECT_FALSE(rows[1].complement.has_value());
  EXPECT_FALSE(rows[1].threshold.has_value());
  EXPECT_EQ(rows[1].joint, JointType::Fixed);
}

TEST_F(TableColumns, UpdatesAssignEveryColumnByName) {
  const Columns<Row> two{column<Row>("name", &Row::name), column<Row>("count", &Row::count)};
  EXPECT_EQ(two.assignments(), "name = :name, count = :count");
  db.execute("INSERT INTO rows (id, name, count) VALUES (1, 'old', 1)", "test");
  {
    Statement update(db, "UPDATE rows SET " + two.assignments() + " WHERE id = :id", "test");
    Row r;
    r.name = "new";
    r.count = 9;
    two.bind(update, r);
    update.bind(":id", 1);
    update.run();
  }
  Statement select(db, two.selectFrom("rows"), "test");
  ASSERT_TRUE(select.step());
  const Row r = two.read(select);
  EXPECT_EQ(r.name, "new");
  EXPECT_EQ(r.count, 9);
}

TEST_F(TableColumns, ValuesOfTheWrongTypeAndUnknownNamesAreRefused) {
  db.execute("INSERT INTO rows (id, names, joint) VALUES (1, 'not json', 'sideways')", "test");
  Statement names(db, "SELECT names FROM rows", "test");
  ASSERT_TRUE(names.step());
  std::vector<std::string> list;
  EXPECT_THROW(readValue(names, "names", list), std::invalid_argument);
  Statement joint(db, "SELECT joint FROM rows", "test");
  ASSERT_TRUE(joint.step());
  JointType type{};
  EXPECT_THROW(readValue(joint, "joint", type), std::invalid_argument);
  try {
    (void)joint.text("position");
    FAIL() << "read a column the statement does not select";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("SELECT joint FROM rows"), std::string::npos) << e.what();
  }
  Statement insert(db, "INSERT INTO rows (name) VALUES (:name)", "test");
  EXPECT_THROW(insert.bind(":nome", std::string("x")), std::logic_error);
}

}  // namespace
}  // namespace afford::storage::detail
