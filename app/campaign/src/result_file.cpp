#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "afford/campaign/result.hpp"

namespace afford::campaign {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kOutcomeNames[] = {
    "solved", "time_limit", "iteration_limit", "invalid_start", "invalid_goal", "error", "crashed"};
constexpr const char* kFormat = "afford-campaign-result";
constexpr int kFormatVersion = 1;

// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so that
// readers (collect, status, another node) never see a partial file.
void writeAtomically(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  const fs::path temporary =
      path.string() + ".tmp." + hostName() + "." + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error("cannot write '" + temporary.string() + "': " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = errno;
      ::close(fd);
      ::unlink(temporary.c_str());
      throw std::runtime_error("cannot write '" + temporary.string() +
                               "': " + std::strerror(error));
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const int syncError = errno;
  ::close(fd);
  if (!synced || ::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = synced ? errno : syncError;
    ::unlink(temporary.c_str());
    throw std::runtime_error("cannot store '" + path.string() + "': " + std::strerror(error));
  }
}

json statisticsJson(const PlannerStatistics& s) {
  json transitions = json::array();
  for (const TransitionStatistics& t : s.transitions)
    transitions.push_back({{"name", t.name},
                           {"tries", t.tries},
                           {"projection_failures", t.projectionFailures},
                           {"continuity_failures", t.continuityFailures},
                           {"collision_failures", t.collisionFailures},
                           {"successes", t.successes}});
  return {{"time", s.time},
          {"iterations", s.iterations},
          {"nodes", s.nodes},
          {"connected_components", s.connectedComponents},
          {"states_reached", s.statesReached},
          {"leaves", s.leaves},
          {"e_distri", s.eDistribution},
          {"e_foliation", s.eFoliation},
          {"path_length", s.pathLength},
          {"optimized_length", s.optimizedLength},
          {"duration", s.duration},
          {"transitions", transitions}};
}

PlannerStatistics statisticsFrom(const json& j) {
  PlannerStatistics s;
  s.time = j.at("time").get<double>();
  s.iterations = j.at("iterations").get<std::int64_t>();
  s.nodes = j.at("nodes").get<std::size_t>();
  s.connectedComponents = j.at("connected_components").get<std::size_t>();
  s.statesReached = j.at("states_reached").get<std::size_t>();
  s.leaves = j.at("leaves").get<std::size_t>();
  s.eDistribution = j.at("e_distri").get<double>();
  s.eFoliation = j.at("e_foliation").get<double>();
  s.pathLength = j.at("path_length").get<double>();
  s.optimizedLength = j.at("optimized_length").get<double>();
  s.duration = j.at("duration").get<double>();
  for (const json& t : j.at("transitions"))
    s.transitions.push_back(TransitionStatistics{
        t.at("name").get<std::string>(), t.at("tries").get<std::int64_t>(),
        t.at("projection_failures").get<std::int64_t>(),
        t.at("continuity_failures").get<std::int64_t>(),
        t.at("collision_failures").get<std::int64_t>(), t.at("successes").get<std::int64_t>()});
  return s;
}

}  // namespace

const char* toString(Outcome outcome) {
  return kOutcomeNames[static_cast<int>(outcome)];
}

Outcome outcomeFromString(const std::string& text) {
  for (int i = 0; i < 7; ++i)
    if (text == kOutcomeNames[i]) return static_cast<Outcome>(i);
  throw std::invalid_argument("unknown task outcome '" + text +
                              "' (solved, time_limit, iteration_limit, invalid_start, "
                              "invalid_goal, error, crashed)");
}

Outcome outcomeOf(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::Solved:
      return Outcome::Solved;
    case PlannerStatus::TimeLimit:
      return Outcome::TimeLimit;
    case PlannerStatus::IterationLimit:
      return Outcome::IterationLimit;
    case PlannerStatus::InvalidStart:
      return Outcome::InvalidStart;
    case PlannerStatus::InvalidGoal:
      return Outcome::InvalidGoal;
    case PlannerStatus::Cancelled:
      break;
  }
  throw std::logic_error("a cancelled solve has no task outcome");
}

const char* toString(TaskState state) {
  switch (state) {
    case TaskState::Pending:
      return "pending";
    case TaskState::Started:
      return "started";
    case TaskState::Finished:
      return "finished";
    case TaskState::Failed:
      return "failed";
  }
  return "?";
}

TaskResult resultSkeleton(const Campaign& c, const Task& t) {
  TaskResult r;
  r.hash = t.hash;
  r.index = t.index;
  r.problem = c.problems.at(t.problem).name;
  r.configuration = configurationName(c, t);
  const SolveSettings s = settingsOf(c, t);
  r.planner = s.planner;
  r.plannerParameters = s.plannerParameters;
  r.optimizer = s.optimizer;
  r.optimizerParameters = s.optimizerParameters;
  r.seed = t.seed;
  r.timeLimit = c.timeLimit;
  r.host = hostName();
  r.started = utcNow();
  r.version = affordVersion();
  return r;
}

std::string toJson(const TaskResult& r) {
  json progress = json::array();
  for (const ProgressSample& p : r.progress)
    progress.push_back({p.time, p.iterations, p.nodes, p.components});
  const json j = {{"format", kFormat},
                  {"format_version", kFormatVersion},
                  {"hash", r.hash},
                  {"index", r.index},
                  {"problem", r.problem},
                  {"configuration", r.configuration},
                  {"planner", r.planner},
                  {"planner_parameters", r.plannerParameters},
                  {"optimizer", r.optimizer},
                  {"optimizer_parameters", r.optimizerParameters},
                  {"seed", r.seed},
                  {"time_limit", r.timeLimit},
                  {"outcome", toString(r.outcome)},
                  {"message", r.message},
                  {"planning_time", r.planningTime},
                  {"total_time", r.totalTime},
                  {"statistics", statisticsJson(r.statistics)},
                  {"progress", progress},
                  {"host", r.host},
                  {"started", r.started},
                  {"version", r.version}};
  return j.dump() + "\n";  // compact: collect parses many thousands of these
}

TaskResult resultFromJson(const std::string& text, const std::string& source) {
  try {
    const json j = json::parse(text);
    if (j.at("format").get<std::string>() != kFormat)
      throw std::invalid_argument("not an Afford campaign result (format '" +
                                  j.at("format").get<std::string>() + "')");
    if (const int v = j.at("format_version").get<int>(); v != kFormatVersion)
      throw std::invalid_argument("result format version " + std::to_string(v) +
                                  ", this build reads version " + std::to_string(kFormatVersion));
    TaskResult r;
    r.hash = j.at("hash").get<std::string>();
    r.index = j.at("index").get<std::size_t>();
    r.problem = j.at("problem").get<std::string>();
    r.configuration = j.at("configuration").get<std::string>();
    r.planner = j.at("planner").get<std::string>();
    r.plannerParameters = j.at("planner_parameters").get<std::vector<std::string>>();
    r.optimizer = j.at("optimizer").get<std::string>();
    r.optimizerParameters = j.at("optimizer_parameters").get<std::vector<std::string>>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.timeLimit = j.at("time_limit").get<double>();
    r.outcome = outcomeFromString(j.at("outcome").get<std::string>());
    r.message = j.at("message").get<std::string>();
    r.planningTime = j.at("planning_time").get<double>();
    r.totalTime = j.at("total_time").get<double>();
    r.statistics = statisticsFrom(j.at("statistics"));
    for (const json& p : j.at("progress"))
      r.progress.push_back(ProgressSample{p.at(0).get<double>(), p.at(1).get<std::int64_t>(),
                                          p.at(2).get<std::size_t>(), p.at(3).get<std::size_t>()});
    r.host = j.at("host").get<std::string>();
    r.started = j.at("started").get<std::string>();
    r.version = j.at("version").get<std::string>();
    return r;
  } catch (const json::exception& e) {
    throw std::invalid_argument(source + ": malformed task result: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

fs::path ResultStore::resultPath(const std::string& hash) const {
  return folder_ / "tasks" / hash.substr(0, 2) / (hash + ".json");
}

fs::path ResultStore::startedPath(const std::string& hash) const {
  return folder_ / "started" / hash;
}

void ResultStore::write(const TaskResult& result) const {
  writeAtomically(resultPath(result.hash), toJson(result));
  std::error_code ignored;  // no marker (a crash reported by the parent) is fine
  fs::remove(startedPath(result.hash), ignored);
}

void ResultStore::markStarted(const std::string& hash) const {
  writeAtomically(startedPath(hash),
                  hostName() + " " + std::to_string(::getpid()) + " " + utcNow() + "\n");
}

std::optional<TaskResult> ResultStore::read(const std::string& hash) const {
  const fs::path path = resultPath(hash);
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return resultFromJson(text.str(), path.string());
  } catch (const std::invalid_argument& e) {
    TaskResult broken;
    broken.hash = hash;
    broken.outcome = Outcome::Error;
    broken.message = e.what();
    return broken;
  }
}

TaskState ResultStore::state(const Task& task) const {
  if (const auto r = read(task.hash))
    return isFinished(r->outcome) ? TaskState::Finished : TaskState::Failed;
  std::error_code ec;
  return fs::exists(startedPath(task.hash), ec) ? TaskState::Started : TaskState::Pending;
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

std::string hostName() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown-host";
  return buf;
}

std::string affordVersion() {
  return std::string("Afford ") + AFFORD_VERSION_STRING;
}

}  // namespace afford::campaign
