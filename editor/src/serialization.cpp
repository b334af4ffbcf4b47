#include "afford/editor/serialization.hpp"

#include "afford/storage/sha256.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace afford::editor {

using nlohmann::json;

namespace {

const json& field(const json& j, const char* name) {
  if (!j.is_object() || !j.contains(name))
    throw std::invalid_argument(std::string("command log: missing field '") + name + "' in " +
                                j.dump().substr(0, 200));
  return j.at(name);
}

// JSON has no infinity or NaN: bounds of free-flying roots are infinite by default, so
// non-finite doubles are written as the strings "inf", "-inf" and "nan".
json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

double numberFrom(const json& j, const char* what) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  throw std::invalid_argument(std::string("command log: '") + what +
                              "' is not a number: " + j.dump());
}

double numberField(const json& j, const char* name) {
  return numberFrom(field(j, name), name);
}

std::string textField(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_string())
    throw std::invalid_argument(std::string("command log: '") + name + "' is not a string");
  return v.get<std::string>();
}

json vector3(const Vector3& v) {
  return json::array({number(v.x()), number(v.y()), number(v.z())});
}

Vector3 vector3From(const json& j, const char* what) {
  if (!j.is_array() || j.size() != 3)
    throw std::invalid_argument(std::string("command log: '") + what +
                                "' is not 3 numbers: " + j.dump());
  return Vector3(numberFrom(j[0], what), numberFrom(j[1], what), numberFrom(j[2], what));
}

json mask(const DofMask& m) {
  json out = json::array();
  for (bool b : m) out.push_back(b);
  return out;
}

DofMask maskFrom(const json& j, const char* what) {
  if (!j.is_array() || j.size() != 6)
    throw std::invalid_argument(std::string("command log: '") + what +
                                "' is not 6 booleans: " + j.dump());
  DofMask m;
  for (int i = 0; i < 6; ++i) m[i] = j[i].get<bool>();
  return m;
}

const char* const kJointTypes[] = {"fixed",     "revolute", "continuous",
                                   "prismatic", "planar",   "floating"};

JointType jointTypeFrom(const std::string& text) {
  for (int i = 0; i < 6; ++i)
    if (text == kJointTypes[i]) return JointType(i);
  throw std::invalid_argument("command log: root joint type '" + text + "'");
}

PartKind partKindFrom(const std::string& text) {
  for (PartKind k : {PartKind::Robot, PartKind::Object, PartKind::Environment})
    if (text == toString(k)) return k;
  throw std::invalid_argument("command log: part kind '" + text + "'");
}

json valueMap(const std::map<std::string, std::vector<double>>& values) {
  json out = json::object();
  for (const auto& [joint, v] : values) {
    json list = json::array();
    for (double x : v) list.push_back(number(x));
    out[joint] = list;
  }
  return out;
}

std::map<std::string, std::vector<double>> valueMapFrom(const json& j, const char* what) {
  std::map<std::string, std::vector<double>> out;
  for (const auto& [joint, list] : j.items()) {
    std::vector<double> v;
    for (const json& x : list) v.push_back(numberFrom(x, what));
    out[joint] = v;
  }
  return out;
}

}  // namespace

json toJson(const SE3& pose) {
  json rotation = json::array();
  for (int r = 0; r < 3; ++r)
    rotation.push_back(json::array({pose.R(r, 0), pose.R(r, 1), pose.R(r, 2)}));
  return {{"rotation", rotation}, {"translation", vector3(pose.t)}};
}

SE3 poseFromJson(const json& j) {
  const json& rotation = field(j, "rotation");
  if (!rotation.is_array() || rotation.size() != 3)
    throw std::invalid_argument("command log: 'rotation' is not 3 rows: " + rotation.dump());
  SE3 pose;
  for (int r = 0; r < 3; ++r) pose.R.row(r) = vector3From(rotation[r], "rotation").transpose();
  pose.t = vector3From(field(j, "translation"), "translation");
  return pose;
}

json toJson(const GripperAnnotation& g) {
  json out = {{"name", g.name},
              {"link", g.link},
              {"position", toJson(g.position)},
              {"clearance", number(g.clearance)},
              {"disabledCollisionLinks", g.disabledCollisionLinks}};
  // Written only when present: logs written before fingers existed read the same.
  if (!g.fingers.empty()) {
    json fingers = json::array();
    for (const FingerJoint& f : g.fingers)
      fingers.push_back(
          {{"joint", f.joint}, {"open", number(f.open)}, {"closed", number(f.closed)}});
    out["fingers"] = fingers;
  }
  return out;
}

GripperAnnotation gripperFromJson(const json& j) {
  GripperAnnotation g;
  g.name = textField(j, "name");
  g.link = textField(j, "link");
  g.position = poseFromJson(field(j, "position"));
  g.clearance = numberField(j, "clearance");
  g.disabledCollisionLinks = field(j, "disabledCollisionLinks").get<std::vector<std::string>>();
  if (j.contains("fingers"))
    for (const json& f : field(j, "fingers"))
      g.fingers.push_back(
          {textField(f, "joint"), numberField(f, "open"), numberField(f, "closed")});
  return g;
}

json toJson(const HandleAnnotation& h) {
  json out = {{"name", h.name},
              {"link", h.link},
              {"position", toJson(h.position)},
              {"clearance", number(h.clearance)},
              {"mask", mask(h.mask)},
              {"approachingDirection", vector3(h.approachingDirection)}};
  out["maskComplement"] = h.maskComplement ? mask(*h.maskComplement) : json();
  return out;
}

HandleAnnotation handleFromJson(const json& j) {
  HandleAnnotation h;
  h.name = textField(j, "name");
  h.link = textField(j, "link");
  h.position = poseFromJson(field(j, "position"));
  h.clearance = numberField(j, "clearance");
  h.mask = maskFrom(field(j, "mask"), "mask");
  if (j.contains("maskComplement") && !j.at("maskComplement").is_null())
    h.maskComplement = maskFrom(j.at("maskComplement"), "maskComplement");
  h.approachingDirection = vector3From(field(j, "approachingDirection"), "approachingDirection");
  return h;
}

json toJson(const ContactAnnotation& c) {
  json points = json::array();
  for (const Vector3& p : c.points) points.push_back(vector3(p));
  return {{"name", c.name}, {"link", c.link}, {"points", points}, {"polygons", c.polygons}};
}

ContactAnnotation contactFromJson(const json& j) {
  ContactAnnotation c;
  c.name = textField(j, "name");
  c.link = textField(j, "link");
  for (const json& p : field(j, "points")) c.points.push_back(vector3From(p, "points"));
  c.polygons = field(j, "polygons").get<std::vector<std::vector<int>>>();
  return c;
}

json toJson(const CellPart& part) {
  json meshes = json::object();
  for (const auto& [uri, bytes] : part.source.meshes) meshes[uri] = base64Encode(bytes);
  json out = {{"prefix", part.prefix},
              {"kind", toString(part.kind)},
              {"rootJoint", kJointTypes[int(part.rootJoint)]},
              {"basePose", toJson(part.basePose)},
              {"rootLower", vector3(part.rootLower)},
              {"rootUpper", vector3(part.rootUpper)},
              {"source",
               {{"urdfName", part.source.urdfName},
                {"urdf", part.source.urdf},
                {"srdfName", part.source.srdfName},
                {"srdf", part.source.srdf},
                {"baseDirectory", part.source.baseDirectory},
                {"meshes", meshes}}}};
  if (part.annotations) {
    json grippers = json::array(), handles = json::array(), contacts = json::array();
    for (const auto& g : part.annotations->grippers) grippers.push_back(toJson(g));
    for (const auto& h : part.annotations->handles) handles.push_back(toJson(h));
    for (const auto& c : part.annotations->contacts) contacts.push_back(toJson(c));
    out["annotations"] = {{"grippers", grippers}, {"handles", handles}, {"contacts", contacts}};
  } else {
    out["annotations"] = nullptr;
  }
  return out;
}

namespace {

std::string meshBytesOf(const std::string& uri, const json& value, const MeshStore* meshes) {
  if (value.is_string()) return base64Decode(value.get<std::string>());
  if (!value.is_object() || !value.contains("sha256") || !value.at("sha256").is_string())
    throw std::invalid_argument("mesh '" + uri +
                                "' is neither base64 bytes nor {\"sha256\": HASH}");
  const std::string hash = value.at("sha256").get<std::string>();
  if (!meshes)
    throw std::invalid_argument("mesh '" + uri + "' is given by its hash " + hash +
                                " without the bytes (replay a log printed by `afford edit FILE "
                                "log --json`, which carries them)");
  const auto it = meshes->find(hash);
  if (it == meshes->end())
    throw std::invalid_argument("mesh '" + uri + "' refers to bytes " + hash +
                                " that the project does not hold");
  return it->second;
}

// The JSON objects of the parts an entry or a state carries: an import's part, the parts of a
// base snapshot or of a state. Only these paths: the walk never recurses into other values.
template <class Json>
std::vector<Json*> partsIn(Json& value) {
  std::vector<Json*> out;
  if (!value.is_object()) return out;
  Json* state = &value;
  if (value.contains("command") && value.at("command").is_string()) {
    const std::string type = value.at("command").template get<std::string>();
    if (!value.contains("parameters") || !value.at("parameters").is_object()) return out;
    Json& p = value.at("parameters");
    if (type.starts_with("import-")) {
      if (p.contains("part")) out.push_back(&p.at("part"));
      return out;
    }
    if (type != "base") return out;
    state = &p;
  }
  if (!state->contains("cell") || !state->at("cell").is_object()) return out;
  Json& cell = state->at("cell");
  if (!cell.contains("parts") || !cell.at("parts").is_array()) return out;
  for (Json& part : cell.at("parts")) out.push_back(&part);
  return out;
}

template <class Json>
Json* meshesOf(Json& part) {
  if (!part.is_object() || !part.contains("source") || !part.at("source").is_object())
    return nullptr;
  Json& source = part.at("source");
  if (!source.contains("meshes") || !source.at("meshes").is_object()) return nullptr;
  return &source.at("meshes");
}

}  // namespace

void storeMeshesByHash(json& entryOrState, MeshStore& store) {
  for (json* part : partsIn(entryOrState))
    if (json* meshes = meshesOf(*part))
      for (auto& [uri, value] : meshes->items()) {
        if (!value.is_string()) continue;
        std::string bytes = base64Decode(value.get<std::string>());
        const std::string hash = storage::sha256Hex(bytes);
        store.try_emplace(hash, std::move(bytes));
        value = json{{"sha256", hash}};
      }
}

void inlineMeshes(json& entryOrState, const MeshStore& store) {
  for (json* part : partsIn(entryOrState))
    if (json* meshes = meshesOf(*part))
      for (auto& [uri, value] : meshes->items())
        if (!value.is_string()) value = base64Encode(meshBytesOf(uri, value, &store));
}

void addMeshHashes(const json& entryOrState, std::map<std::string, bool>& hashes) {
  for (const json* part : partsIn(entryOrState))
    if (const json* meshes = meshesOf(*part))
      for (const auto& [uri, value] : meshes->items())
        if (value.is_object() && value.contains("sha256") && value.at("sha256").is_string())
          hashes[value.at("sha256").get<std::string>()] = true;
}

CellPart partFromJson(const json& j, const MeshStore* meshStore) {
  CellPart p;
  p.prefix = textField(j, "prefix");
  p.kind = partKindFrom(textField(j, "kind"));
  p.rootJoint = jointTypeFrom(textField(j, "rootJoint"));
  p.basePose = poseFromJson(field(j, "basePose"));
  p.rootLower = vector3From(field(j, "rootLower"), "rootLower");
  p.rootUpper = vector3From(field(j, "rootUpper"), "rootUpper");
  const json& s = field(j, "source");
  p.source.urdfName = textField(s, "urdfName");
  p.source.urdf = textField(s, "urdf");
  p.source.srdfName = textField(s, "srdfName");
  p.source.srdf = textField(s, "srdf");
  p.source.baseDirectory = textField(s, "baseDirectory");
  for (const auto& [uri, value] : field(s, "meshes").items())
    p.source.meshes[uri] = meshBytesOf(uri, value, meshStore);
  const json& a = field(j, "annotations");
  if (!a.is_null()) {
    PartAnnotations annotations;
    for (const json& g : field(a, "grippers")) annotations.grippers.push_back(gripperFromJson(g));
    for (const json& h : field(a, "handles")) annotations.handles.push_back(handleFromJson(h));
    for (const json& c : field(a, "contacts")) annotations.contacts.push_back(contactFromJson(c));
    p.annotations = std::move(annotations);
  }
  return p;
}

json toJson(const GraphRule& rule) {
  return {{"grippers", rule.grippers}, {"handles", rule.handles}, {"allow", rule.allow}};
}

GraphRule ruleFromJson(const json& j) {
  GraphRule r;
  r.grippers = textField(j, "grippers");
  r.handles = textField(j, "handles");
  const json& allow = field(j, "allow");
  if (!allow.is_boolean())
    throw std::invalid_argument("command log: 'allow' is not a boolean: " + allow.dump());
  r.allow = allow.get<bool>();
  return r;
}

json toJson(const SolveSettings& s) {
  return {{"planner", s.planner},
          {"plannerParameters", s.plannerParameters},
          {"optimizer", s.optimizer},
          {"optimizerParameters", s.optimizerParameters},
          {"seed", s.seed},
          {"timeLimit", number(s.timeLimit)},
          {"maxIterations", s.maxIterations},
          {"threads", s.threads}};
}

SolveSettings settingsFromJson(const json& j) {
  SolveSettings s;
  s.planner = textField(j, "planner");
  s.plannerParameters = field(j, "plannerParameters").get<std::vector<std::string>>();
  s.optimizer = textField(j, "optimizer");
  s.optimizerParameters = field(j, "optimizerParameters").get<std::vector<std::string>>();
  s.seed = field(j, "seed").get<std::uint64_t>();
  s.timeLimit = numberField(j, "timeLimit");
  s.maxIterations = field(j, "maxIterations").get<std::int64_t>();
  s.threads = field(j, "threads").get<int>();
  return s;
}

namespace {

json taskToJson(const TaskModel& t) {
  json grasps[2];
  for (int k = 0; k < 2; ++k) {
    grasps[k] = json::array();
    for (const HeldHandle& g : k == 0 ? t.initialGrasps : t.goalGrasps)
      grasps[k].push_back({{"gripper", g.gripper}, {"handle", g.handle}});
  }
  json locks = json::array();
  for (const LockedJoint& l : t.lockedJoints)
    locks.push_back({{"joint", l.joint}, {"values", l.values}, {"states", l.states}});
  json stateRules = json::array();
  for (const StateRule& r : t.stateRules)
    stateRules.push_back({{"grippers", r.grippers}, {"handles", r.handles}, {"allow", r.allow}});
  json balance = json::array();
  for (const BalanceConstraint& b : t.balance)
    balance.push_back({{"robot", b.robot},
                       {"leftFoot", b.leftFoot},
                       {"rightFoot", b.rightFoot},
                       {"comOf", b.comOf},
                       {"comMask", b.comMask}});
  json limits = json::array();
  for (const JointLimitOverride& l : t.jointLimits)
    limits.push_back({{"joint", l.joint},
                      {"lower", l.lower},
                      {"upper", l.upper},
                      {"velocity", l.velocity},
                      {"acceleration", l.acceleration}});
  json pairTypeMargins = json::object();
  for (PairType type : kPairTypes)
    pairTypeMargins[toString(type)] = number(t.pairTypeMargins.of(type));
  json margins = json::array();
  for (const MarginOverride& m : t.marginOverrides)
    margins.push_back({{"first", m.first}, {"second", m.second}, {"margin", number(m.margin)}});
  json disabledPairs = json::array();
  for (const DisabledPair& d : t.disabledPairs)
    disabledPairs.push_back({{"link1", d.link1}, {"link2", d.link2}});
  json preplacement = json::array();
  for (const PreplacementDistance& d : t.preplacementDistances)
    preplacement.push_back(
        {{"object", d.object}, {"contact", d.contact}, {"distance", number(d.distance)}});
  return {{"initialGrasps", grasps[0]},
          {"stateRules", stateRules},
          {"jointLimits", limits},
          {"velocityScaling", number(t.velocityScaling)},
          {"accelerationScaling", number(t.accelerationScaling)},
          {"pairTypeMargins", pairTypeMargins},
          {"marginOverrides", margins},
          {"disabledPairs", disabledPairs},
          {"preplacementDistances", preplacement},
          {"balance", balance},
          {"goalGrasps", grasps[1]},
          {"goalConfiguration", valueMap(t.goalConfiguration)},
          {"lockedJoints", locks},
          {"projectionTolerance", number(t.projectionTolerance)},
          {"errorThreshold", t.errorThreshold ? json(*t.errorThreshold) : json()},
          {"maxProjectionIterations",
           t.maxProjectionIterations ? json(*t.maxProjectionIterations) : json()}};
}

TaskModel taskFromJson(const json& j) {
  TaskModel t;
  for (int k = 0; k < 2; ++k)
    for (const json& g : field(j, k == 0 ? "initialGrasps" : "goalGrasps"))
      (k == 0 ? t.initialGrasps : t.goalGrasps)
          .push_back({textField(g, "gripper"), textField(g, "handle")});
  t.goalConfiguration = valueMapFrom(field(j, "goalConfiguration"), "goalConfiguration");
  for (const json& l : field(j, "lockedJoints"))
    t.lockedJoints.push_back({textField(l, "joint"), field(l, "values").get<std::vector<double>>(),
                              field(l, "states").get<std::vector<std::string>>()});
  for (const json& r : field(j, "stateRules"))
    t.stateRules.push_back({field(r, "grippers").get<std::vector<std::string>>(),
                            field(r, "handles").get<std::vector<std::string>>(),
                            field(r, "allow").get<bool>()});
  // Absent from documents written before balance existed: no robot is balanced.
  if (j.contains("balance"))
    for (const json& b : j.at("balance"))
      t.balance.push_back({textField(b, "robot"), textField(b, "leftFoot"),
                           textField(b, "rightFoot"),
                           field(b, "comOf").get<std::vector<std::string>>(),
                           field(b, "comMask").get<std::array<bool, 3>>()});
  // Absent from documents written before joint limit overrides: none, full speed.
  if (j.contains("jointLimits"))
    for (const json& l : j.at("jointLimits"))
      t.jointLimits.push_back({textField(l, "joint"), field(l, "lower").get<std::vector<double>>(),
                               field(l, "upper").get<std::vector<double>>(),
                               field(l, "velocity").get<std::vector<double>>(),
                               field(l, "acceleration").get<std::vector<double>>()});
  if (j.contains("velocityScaling")) t.velocityScaling = numberField(j, "velocityScaling");
  if (j.contains("accelerationScaling"))
    t.accelerationScaling = numberField(j, "accelerationScaling");
  // Absent from documents written before the task's collision statements: margins 0, no pair
  // disabled, the default preplacement distances.
  if (j.contains("pairTypeMargins"))
    for (const auto& [type, margin] : j.at("pairTypeMargins").items())
      t.pairTypeMargins.of(pairTypeFromString(type)) = numberFrom(margin, "pairTypeMargins");
  if (j.contains("marginOverrides"))
    for (const json& m : j.at("marginOverrides"))
      t.marginOverrides.push_back(
          {textField(m, "first"), textField(m, "second"), numberField(m, "margin")});
  if (j.contains("disabledPairs"))
    for (const json& d : j.at("disabledPairs"))
      t.disabledPairs.push_back({textField(d, "link1"), textField(d, "link2")});
  if (j.contains("preplacementDistances"))
    for (const json& d : j.at("preplacementDistances"))
      t.preplacementDistances.push_back(
          {textField(d, "object"), textField(d, "contact"), numberField(d, "distance")});
  t.projectionTolerance = numberField(j, "projectionTolerance");
  if (const json& v = field(j, "errorThreshold"); !v.is_null()) t.errorThreshold = v.get<double>();
  if (const json& v = field(j, "maxProjectionIterations"); !v.is_null())
    t.maxProjectionIterations = v.get<int>();
  return t;
}

}  // namespace

json toJson(const ProjectState& state) {
  const CellDescription& c = state.cell;
  json parts = json::array(), rules = json::array(), weights = json::object();
  for (const CellPart& p : c.parts) parts.push_back(toJson(p));
  for (const GraphRule& r : c.graphRules) rules.push_back(toJson(r));
  for (const auto& [name, w] : c.graphWeights) weights[name] = number(w);
  return {{"cell",
           {{"name", c.name},
            {"summary", c.summary},
            {"parts", parts},
            {"initialJointValues", valueMap(c.initialJointValues)},
            {"goalJointValues", valueMap(c.goalJointValues)},
            {"graphRules", rules},
            {"graphWeights", weights},
            {"task", taskToJson(c.task)}}},
          {"settings", toJson(state.settings)}};
}

ProjectState stateFromJson(const json& j, const MeshStore* meshes) {
  ProjectState state;
  const json& c = field(j, "cell");
  state.cell.name = textField(c, "name");
  state.cell.summary = textField(c, "summary");
  for (const json& p : field(c, "parts")) state.cell.parts.push_back(partFromJson(p, meshes));
  state.cell.initialJointValues =
      valueMapFrom(field(c, "initialJointValues"), "initialJointValues");
  state.cell.goalJointValues = valueMapFrom(field(c, "goalJointValues"), "goalJointValues");
  for (const json& r : field(c, "graphRules")) state.cell.graphRules.push_back(ruleFromJson(r));
  for (const auto& [name, w] : field(c, "graphWeights").items())
    state.cell.graphWeights[name] = numberFrom(w, "graphWeights");
  // States written before the task model have no "task": the default task.
  if (c.contains("task")) state.cell.task = taskFromJson(c.at("task"));
  state.settings = settingsFromJson(field(j, "settings"));
  return state;
}

namespace {
const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}

std::string base64Encode(const std::string& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t n = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                            std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 |
                            std::uint8_t(bytes[i + 2]);
    for (int s : {18, 12, 6, 0}) out += kAlphabet[(n >> s) & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    std::uint32_t n = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (rest == 2) n |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += rest == 2 ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string base64Decode(const std::string& text) {
  std::string out;
  std::uint32_t buffer = 0;
  int bits = 0;
  for (char ch : text) {
    if (ch == '=') break;
    const char* at = std::char_traits<char>::find(kAlphabet, 64, ch);
    if (!at)
      throw std::invalid_argument(std::string("base64: character '") + ch +
                                  "' is not in the alphabet");
    buffer = (buffer << 6) | std::uint32_t(at - kAlphabet);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += char((buffer >> bits) & 0xff);
    }
  }
  return out;
}

}  // namespace afford::editor
