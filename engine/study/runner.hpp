#pragma once
// Running a study: the plan (which runs, in which order; the bisection's next
// midpoint once the previous run is known), the coordinator that hands runs to
// workers and records their results, and the local runner (threads). The MPI
// runner (tools/study_mpi.cpp) uses the same coordinator on rank 0.
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "study/run.hpp"
#include "study/table.hpp"

namespace quakerail::study {

/// The critical value of one grid point's search.
struct Limit {
  std::vector<std::string> values;  ///< the grid point's parameter columns
  double lower = 0.0, upper = 0.0;  ///< final bracket (SI): lower does not derail, upper does
  int runs = 0;
  std::string status;  ///< found | failed | not-bracketed
  std::string message;
};

/// Which runs a study consists of. Not thread-safe (the coordinator locks).
/// Run indices are fixed by the study alone: a sweep numbers its grid points;
/// a search gives grid point g the indices g·stride … g·stride + stride − 1
/// (upper bound, lower bound, the scanned values, then the midpoints in order).
class Plan {
 public:
  explicit Plan(const Study& study);
  /// A run that may start now, or nothing (all started, or waiting for results).
  std::optional<RunSpec> next();
  void complete(const RunRecord& record);
  /// Every run the study needs has completed (or the study stopped on an error).
  bool done() const;
  /// A bracket that does not bracket: set once every bracket run is known.
  const std::optional<InputError>& error() const { return error_; }
  long planned() const;  ///< runs known so far (a search's total is an upper bound)
  std::vector<Limit> limits() const;

 private:
  struct Point {
    enum class Phase { Bracket, Scan, Bisect, Done } phase = Phase::Bracket;
    double lower = 0.0, upper = 0.0;
    int started = 0, completed = 0, step = 0, scan_started = 0, scan_completed = 0;
    std::vector<double> scan_values;  ///< as run (formatted and read back)
    std::vector<int> scan_derailed;   ///< 1 derailed, 0 not, −1 not known yet
    bool upper_derails = false, lower_derails = false, waiting = false;
    std::string status, message;
  };
  RunSpec make(long g, int step, double value) const;

  const Study& study_;
  long grid_ = 1, stride_ = 1;
  long next_sweep_ = 0, completed_ = 0, outstanding_ = 0;
  std::vector<Point> points_;
  long brackets_pending_ = 0;
  std::optional<InputError> error_;
};

struct RunnerOptions {
  int jobs = 1;                                        ///< local worker threads
  std::function<void(const RunRecord&, long done, long planned)> on_record;  ///< progress, under the lock
};

struct StudyOutcome {
  std::vector<RunRecord> records;  ///< every run of the study, by index
  std::vector<Limit> limits;
  long executed = 0, reused = 0, failed = 0, derailed = 0;
  double wall_time = 0.0;
  int workers = 0;
};

/// Hands out runs and collects results; thread-safe. Runs found in the table
/// are fed to the plan without running them again (resume).
class Coordinator {
 public:
  Coordinator(const Study& study, Table& table);
  /// Blocks until a run is available; nothing when the study is over.
  std::optional<RunSpec> acquire();
  /// Non-blocking: a run, or nothing now; `over` says whether the study is over.
  std::optional<RunSpec> try_acquire(bool& over);
  void finish(const RunRecord& record);
  /// Wakes blocked acquire() calls (e.g. to stop on an error).
  void stop(const std::string& reason);
  StudyOutcome outcome() const;
  /// The table is from another study (resume) or a bracket does not bracket.
  std::optional<InputError> error() const;
  std::function<void(const RunRecord&, long, long)> on_record;

 private:
  std::optional<RunSpec> take_locked(bool& over);
  void record_locked(const RunRecord& record);

  const Study& study_;
  Table& table_;
  Plan plan_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<long, RunRecord> records_;
  long executed_ = 0, reused_ = 0;
  std::string stopped_;
  std::optional<InputError> resume_error_;
};

/// Writes DIR/plan.json (base scene, fixed overrides, columns, search) or, when
/// it exists, checks that it matches: a table is resumed only by the study
/// and settings that made it. Throws InputError otherwise.
void check_plan(const Study& study, const std::string& directory);

/// Runs the study on `options.jobs` threads and writes table.csv (finished),
/// limits.csv and summary.json into `directory`. Throws InputError for a
/// bracket that does not bracket (after writing what was run).
StudyOutcome run_local(const Study& study, const std::string& directory, const RunnerOptions& options);

/// The files of a finished study (the MPI runner's rank 0 uses them too).
void write_results(const Study& study, const std::string& directory, Table& table, const StudyOutcome& outcome,
                   const std::string& mode);

}  // namespace quakerail::study
