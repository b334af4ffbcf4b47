#include "column_codecs.hpp"

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "schema.hpp"

namespace afford::storage::detail {

const char* const kJointTypes[6] = {"fixed",     "revolute", "continuous",
                                    "prismatic", "planar",   "floating"};
namespace {
const JointType kJointTypeValues[] = {JointType::Fixed,      JointType::Revolute,
                                      JointType::Continuous, JointType::Prismatic,
                                      JointType::Planar,     JointType::Floating};
}  // namespace

JointType jointTypeFromString(const std::string& text) {
  for (int i = 0; i < 6; ++i)
    if (text == kJointTypes[i]) return kJointTypeValues[i];
  throw std::invalid_argument("root joint type '" + text + "'");
}

PartKind partKindFromString(const std::string& text) {
  for (PartKind k : {PartKind::Robot, PartKind::Object, PartKind::Environment})
    if (text == toString(k)) return k;
  throw std::invalid_argument("part kind '" + text + "'");
}

std::string jsonStrings(const std::vector<std::string>& values) {
  return nlohmann::json(values).dump();
}

std::vector<std::string> stringsFromJson(const std::string& text) {
  const auto parsed = nlohmann::json::parse(text, nullptr, false);
  if (!parsed.is_array()) throw std::invalid_argument("a JSON list of strings '" + text + "'");
  std::vector<std::string> out;
  for (const auto& v : parsed) {
    if (!v.is_string()) throw std::invalid_argument("a JSON list of strings '" + text + "'");
    out.push_back(v.get<std::string>());
  }
  return out;
}

std::string encodeSamples(const std::vector<Vector>& samples) {
  std::string out;
  for (const Vector& v : samples) out += encodeDoubles(v.data(), std::size_t(v.size()));
  return out;
}

std::vector<Vector> decodeSamples(std::string_view bytes, std::size_t count, std::size_t width,
                                  const char* what) {
  const std::vector<double> flat = decodeDoubles(bytes);
  if (flat.size() != count * width)
    throw std::invalid_argument(std::string(what) + " hold " + std::to_string(flat.size()) +
                                " values, not " + std::to_string(count) + " x " +
                                std::to_string(width));
  std::vector<Vector> out(count);
  for (std::size_t k = 0; k < count; ++k)
    out[k] = Eigen::Map<const Vector>(flat.data() + k * width, Eigen::Index(width));
  return out;
}

void bindValue(Statement& s, std::string_view parameter, const std::string& value) {
  s.bind(parameter, value);
}
void readValue(const Statement& s, std::string_view column, std::string& value) {
  value = s.text(column);
}

void bindValue(Statement& s, std::string_view parameter, double value) {
  s.bind(parameter, value);
}
void readValue(const Statement& s, std::string_view column, double& value) {
  value = s.real(column);
}

void bindValue(Statement& s, std::string_view parameter, bool value) {
  s.bind(parameter, std::int64_t(value ? 1 : 0));
}
void readValue(const Statement& s, std::string_view column, bool& value) {
  value = s.integer(column) != 0;
}

void bindValue(Statement& s, std::string_view parameter, int value) {
  s.bind(parameter, std::int64_t(value));
}
void readValue(const Statement& s, std::string_view column, int& value) {
  value = int(std::clamp<std::int64_t>(s.integer(column), std::numeric_limits<int>::min(),
                                       std::numeric_limits<int>::max()));
}

void bindValue(Statement& s, std::string_view parameter, std::int64_t value) {
  s.bind(parameter, value);
}
void readValue(const Statement& s, std::string_view column, std::int64_t& value) {
  value = s.integer(column);
}

void bindValue(Statement& s, std::string_view parameter, std::uint64_t value) {
  s.bind(parameter, std::int64_t(value));
}
void readValue(const Statement& s, std::string_view column, std::uint64_t& value) {
  value = std::uint64_t(s.integer(column));
}

void bindValue(Statement& s, std::string_view parameter, const std::vector<std::string>& value) {
  s.bind(parameter, jsonStrings(value));
}
void readValue(const Statement& s, std::string_view column, std::vector<std::string>& value) {
  value = stringsFromJson(s.text(column));
}

void bindValue(Statement& s, std::string_view parameter, const std::vector<double>& value) {
  const std::string bytes = encodeDoubles(value);
  s.bind(parameter, BlobView{bytes});
}
void readValue(const Statement& s, std::string_view column, std::vector<double>& value) {
  value = decodeDoubles(s.blob(column));
}

void bindValue(Statement& s, std::string_view parameter, const std::vector<int>& value) {
  const std::string bytes = encodeInt32s(value);
  s.bind(parameter, BlobView{bytes});
}
void readValue(const Statement& s, std::string_view column, std::vector<int>& value) {
  value = decodeInt32s(s.blob(column));
}

void bindValue(Statement& s, std::string_view parameter, const SE3& value) {
  const std::string bytes = encodePose(value);
  s.bind(parameter, BlobView{bytes});
}
void readValue(const Statement& s, std::string_view column, SE3& value) {
  value = decodePose(s.blob(column));
}

void bindValue(Statement& s, std::string_view parameter, const Vector3& value) {
  const std::string bytes = encodeVector3(value);
  s.bind(parameter, BlobView{bytes});
}
void readValue(const Statement& s, std::string_view column, Vector3& value) {
  value = decodeVector3(s.blob(column));
}

void bindValue(Statement& s, std::string_view parameter, PartKind value) {
  s.bind(parameter, toString(value));
}
void readValue(const Statement& s, std::string_view column, PartKind& value) {
  value = partKindFromString(s.text(column));
}

void bindValue(Statement& s, std::string_view parameter, JointType value) {
  s.bind(parameter, toString(value));
}
void readValue(const Statement& s, std::string_view column, JointType& value) {
  value = jointTypeFromString(s.text(column));
}

void bindValue(Statement& s, std::string_view parameter, RunStatus value) {
  s.bind(parameter, toString(value));
}
void readValue(const Statement& s, std::string_view column, RunStatus& value) {
  const std::string text = s.text(column);
  const auto status = runStatusFromString(text);
  if (!status) throw std::invalid_argument("status '" + text + "'");
  value = *status;
}

void bindValue(Statement& s, std::string_view parameter, GripperEvent::Kind value) {
  s.bind(parameter, toString(value));
}
void readValue(const Statement& s, std::string_view column, GripperEvent::Kind& value) {
  value = s.text(column) == "open" ? GripperEvent::Kind::Open : GripperEvent::Kind::Close;
}

void bindValue(Statement& s, std::string_view parameter, const Bytes& value) {
  s.bind(parameter, BlobView{value.bytes});
}
void readValue(const Statement& s, std::string_view column, Bytes& value) {
  value.bytes = s.blob(column);
}

}  // namespace afford::storage::detail
