#include "afford/storage/benchmark_database.hpp"

#include <cstdio>
#include <system_error>

#include "sqlite.hpp"

namespace afford::storage {
namespace fs = std::filesystem;

namespace {

// OMPL's schema as ompl_benchmark_statistics.py creates it (and Planner Arena reads it), then
// Afford's measurements: extra `runs` columns, and two tables Planner Arena ignores. The tables
// keyed by (run, …) are WITHOUT ROWID: the same columns and key for every reader, one b-tree
// instead of a table and its key index, which halves collect's writes.
constexpr const char* kSchema = R"sql(
PRAGMA foreign_keys = ON;
CREATE TABLE experiments
  (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512),
   totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER,
   version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT,
   date DATETIME, seed VARCHAR(24), setup TEXT);
CREATE TABLE plannerConfigs
  (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);
CREATE TABLE enums
  (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
CREATE TABLE runs
  (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
   time REAL, solved BOOLEAN, status ENUM, approximate_solution BOOLEAN,
   solution_length REAL, simplified_solution_length REAL, simplification_time REAL,
   graph_states INTEGER, iterations INTEGER,
   seed INTEGER, connected_components INTEGER, states_reached INTEGER, leaves INTEGER,
   e_distri REAL, e_foliation REAL, path_duration REAL, total_time REAL,
   FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
   FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
CREATE TABLE progress
  (runid INTEGER, time REAL, iterations INTEGER, graph_states INTEGER,
   connected_components INTEGER, PRIMARY KEY (runid, time),
   FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE) WITHOUT ROWID;
CREATE TABLE afford_transitions
  (runid INTEGER, transition TEXT, tries INTEGER, projection_failures INTEGER,
   continuity_failures INTEGER, collision_failures INTEGER, successes INTEGER,
   PRIMARY KEY (runid, transition),
   FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE) WITHOUT ROWID;
CREATE TABLE afford_tasks
  (runid INTEGER PRIMARY KEY, task_hash TEXT UNIQUE NOT NULL, host TEXT, started DATETIME,
   message TEXT, FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
)sql";

}  // namespace

const std::vector<std::string>& benchmarkStatusNames() {
  static const std::vector<std::string> names = {"solved", "time limit", "iteration limit",
                                                 "invalid start", "invalid goal"};
  return names;
}

void writeBenchmarkDatabase(const fs::path& file,
                            const std::vector<BenchmarkExperiment>& experiments,
                            const std::vector<BenchmarkPlanner>& planners,
                            const std::vector<BenchmarkRun>& runs) {
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (runs[i].experiment >= experiments.size() || runs[i].planner >= planners.size() ||
        runs[i].status < 0 || runs[i].status >= int(benchmarkStatusNames().size()))
      throw std::out_of_range("benchmark run " + std::to_string(i) +
                              ": experiment, planner or status index out of range");
  const fs::path temporary = file.string() + ".tmp";
  std::error_code ignored;
  fs::remove(temporary, ignored);
  {
    detail::Connection db(temporary.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, 5000);
    // A scratch file renamed at the end: durability of the journal is not needed.
    db.execute("PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF;", "preparing the file");
    db.execute(kSchema, "creating OMPL's benchmark tables");
    detail::WriteTransaction transaction(db, "writing the benchmark results");
    {
      detail::Statement insert(db, "INSERT INTO enums VALUES ('status', ?, ?)", "status enum");
      for (std::size_t i = 0; i < benchmarkStatusNames().size(); ++i)
        insert.bindAll(std::int64_t(i), benchmarkStatusNames()[i]).run();
    }
    {
      detail::Statement insert(db,
                               "INSERT INTO experiments (id, name, totaltime, timelimit, "
                               "memorylimit, runcount, version, hostname, cpuinfo, date, seed, "
                               "setup) VALUES (?,?,?,?,?,?,?,?,?,?,?,?)",
                               "experiments");
      for (std::size_t i = 0; i < experiments.size(); ++i) {
        const BenchmarkExperiment& e = experiments[i];
        insert
            .bindAll(std::int64_t(i + 1), e.name, e.totalTime, e.timeLimit, e.memoryLimit,
                     e.runCount, e.version, e.hostname, e.cpuInfo, e.date, e.seed, e.setup)
            .run();
      }
    }
    {
      detail::Statement insert(db, "INSERT INTO plannerConfigs VALUES (?,?,?)", "plannerConfigs");
      for (std::size_t i = 0; i < planners.size(); ++i)
        insert.bindAll(std::int64_t(i + 1), planners[i].name, planners[i].settings).run();
    }
    detail::Statement run(
        db,
        "INSERT INTO runs (id, experimentid, plannerid, time, solved, status, "
        "approximate_solution, solution_length, simplified_solution_length, simplification_time, "
        "graph_states, iterations, seed, connected_components, states_reached, leaves, e_distri, "
        "e_foliation, path_duration, total_time) VALUES (?,?,?,?,?,?,0,?,?,?,?,?,?,?,?,?,?,?,?,?)",
        "runs");
    detail::Statement progress(db, "INSERT OR IGNORE INTO progress VALUES (?,?,?,?,?)", "progress");
    detail::Statement transition(db, "INSERT INTO afford_transitions VALUES (?,?,?,?,?,?,?)",
                                 "afford_transitions");
    detail::Statement task(db, "INSERT INTO afford_tasks VALUES (?,?,?,?,?)", "afford_tasks");
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const BenchmarkRun& r = runs[i];
      const PlannerStatistics& s = r.statistics;
      const std::int64_t id = std::int64_t(i + 1);
      run.bindAll(id, std::int64_t(r.experiment + 1), std::int64_t(r.planner + 1), r.time,
                  std::int64_t(r.solved), std::int64_t(r.status), s.pathLength, s.optimizedLength,
                  std::max(0.0, r.totalTime - r.time), std::int64_t(s.nodes), s.iterations,
                  std::int64_t(r.seed), std::int64_t(s.connectedComponents),
                  std::int64_t(s.statesReached), std::int64_t(s.leaves), s.eDistribution,
                  s.eFoliation, s.duration, r.totalTime);
      // OMPL leaves the measurements of an unsolved run's path empty (NULL), and so the
      // simplified length of a path that was not optimized.
      if (!r.solved) run.bindNull(7).bindNull(9).bindNull(18);
      if (!r.solved || s.optimizedLength <= 0) run.bindNull(8);
      run.run();
      for (const BenchmarkProgress& p : r.progress)
        progress
            .bindAll(id, p.time, p.iterations, std::int64_t(p.nodes), std::int64_t(p.components))
            .run();
      for (const TransitionStatistics& t : s.transitions)
        transition
            .bindAll(id, t.name, t.tries, t.projectionFailures, t.continuityFailures,
                     t.collisionFailures, t.successes)
            .run();
      task.bindAll(id, r.taskHash, r.host, r.started, r.message).run();
    }
    transaction.commit();
  }
  std::error_code ec;
  fs::rename(temporary, file, ec);
  if (ec) throw StorageError(file.string(), "cannot be replaced: " + ec.message());
}

}  // namespace afford::storage
