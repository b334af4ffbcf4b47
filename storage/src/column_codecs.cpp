#include "column_codecs.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "schema.hpp"
#include "sqlite.hpp"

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

int maskBits(const DofMask& mask) {
  int bits = 0;
  for (int i = 0; i < 6; ++i)
    if (mask[i]) bits |= 1 << i;
  return bits;
}

DofMask maskFromBits(std::int64_t bits) {
  DofMask mask;
  for (int i = 0; i < 6; ++i) mask[i] = (bits >> i) & 1;
  return mask;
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

/// Splits a flat array of doubles into `count` vectors of `width`.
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

}  // namespace afford::storage::detail
