// `quakerail study` end to end: the same table on 1 thread, 2 threads and 2
// MPI ranks (all columns but wall_time_s; only the MPI comparisons are
// skipped without mpirun); a study killed half-way resumes
// from its table without redoing finished runs and ends with the same table; a
// failing run is recorded and the study completes; bad input stops before any
// run with file:line and exit code 2.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "study/table.hpp"
#include "support/cli.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSource = QUAKERAIL_SOURCE_DIR;
const std::string kStudies = kSource + "/tests/data/study/";

using quakerail::testing::CommandResult;
using quakerail::testing::run_command;

std::string study(const std::string& file, const fs::path& out, const std::string& extra = "") {
  return std::string(QUAKERAIL_BINARY) + " study " + kStudies + file + " --quiet --out " + out.string() + " " + extra;
}

fs::path fresh(const std::string& name) {
  // The process id keeps test runs of several build directories apart.
  const fs::path dir = fs::temp_directory_path() / ("quakerail-study-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(dir);
  return dir;
}

/// The table's rows without the wall_time_s column (the only one allowed to differ).
std::vector<std::vector<std::string>> rows_without_wall_time(const fs::path& table) {
  std::ifstream in(table);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  size_t wall = std::string::npos;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    EXPECT_TRUE(quakerail::study::parse_csv_line(line, fields)) << line;
    if (rows.empty())
      for (size_t i = 0; i < fields.size(); ++i)
        if (fields[i] == "wall_time_s") wall = i;
    if (wall < fields.size()) fields.erase(fields.begin() + static_cast<long>(wall));
    rows.push_back(fields);
  }
  EXPECT_NE(wall, std::string::npos) << "no wall_time_s column in " << table;
  return rows;
}

std::string text_of(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool have_mpirun() { return run_command("command -v mpirun").exit_code == 0; }

std::string mpirun(int ranks) {
  // OpenMPI refuses to start as root unless told; containers and CI often run as root.
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  // OpenMPI keeps its start-up allocations until exit and unloads its plugins
  // first, so LeakSanitizer (the asan preset) reports them from frames no
  // suppression can name. The ranks keep AddressSanitizer and UBSan but skip
  // the leak check at exit; without sanitizers the variable does nothing.
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string options = std::string(asan && *asan ? std::string(asan) + ":" : "") + "detect_leaks=0";
  return "mpirun -n " + std::to_string(ranks) + " --oversubscribe -x ASAN_OPTIONS=" + options + " ";
}

}  // namespace

TEST(StudyRegression, SweepTableIsTheSameOnOneAndTwoThreads) {
  const fs::path one = fresh("sweep-1"), two = fresh("sweep-2");
  const CommandResult r1 = run_command(study("tiny-sweep.xml", one, "--jobs 1"));
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  const CommandResult r2 = run_command(study("tiny-sweep.xml", two, "--jobs 2"));
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const auto reference = rows_without_wall_time(one / "table.csv");
  ASSERT_EQ(reference.size(), 7u);  // header + 3 amplitudes × 2 frequencies
  EXPECT_EQ(rows_without_wall_time(two / "table.csv"), reference);
  // Not everything the same: the sweep must contain both outcomes.
  int derailed = 0;
  for (size_t r = 1; r < reference.size(); ++r) derailed += reference[r][4] == "1";
  EXPECT_GT(derailed, 0);
  EXPECT_LT(derailed, 6);
  // A table made with other settings is not resumed.
  const CommandResult other = run_command(study("tiny-sweep.xml", one, "--set solver.duration=1s"));
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("plan.json: error: this directory holds a study made with other settings (fixed)"),
            std::string::npos)
      << other.output;
  for (const auto& d : {one, two}) fs::remove_all(d);
}

TEST(StudyRegression, SweepTableIsTheSameOnThreadsAndMpiRanks) {
  if (!have_mpirun()) GTEST_SKIP() << "mpirun not found (Debian: openmpi-bin)";
  const fs::path local = fresh("sweep-local"), mpi = fresh("sweep-mpi");
  const CommandResult rl = run_command(study("tiny-sweep.xml", local, "--jobs 2"));
  ASSERT_EQ(rl.exit_code, 0) << rl.output;
  const auto reference = rows_without_wall_time(local / "table.csv");
  ASSERT_EQ(reference.size(), 7u);
  const CommandResult rm = run_command(mpirun(2) + study("tiny-sweep.xml", mpi));
  ASSERT_EQ(rm.exit_code, 0) << rm.output;
  EXPECT_EQ(rows_without_wall_time(mpi / "table.csv"), reference);
  const auto summary = nlohmann::json::parse(text_of(mpi / "summary.json"));
  EXPECT_EQ(summary["mode"], "mpi");
  EXPECT_EQ(summary["workers"], 2);
  for (const auto& d : {local, mpi}) fs::remove_all(d);
}

TEST(StudyRegression, SearchBracketsEveryLimitWithinItsTolerance) {
  const fs::path local = fresh("search-threads");
  const CommandResult rl = run_command(study("tiny-search.xml", local, "--jobs 2"));
  ASSERT_EQ(rl.exit_code, 0) << rl.output;
  // Both grid points found, each bracket no wider than the tolerance.
  std::ifstream in(local / "limits.csv");
  std::string line;
  std::getline(in, line);
  int found = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    quakerail::study::parse_csv_line(line, f);
    ASSERT_GE(f.size(), 6u);
    EXPECT_EQ(f[5], "found") << line;
    EXPECT_LE(std::stod(f[2]) - std::stod(f[1]), 1.5 + 1e-9) << line;
    ++found;
  }
  EXPECT_EQ(found, 2);
  fs::remove_all(local);
}

TEST(StudyRegression, SearchIsTheSameOnThreadsAndMpiRanks) {
  if (!have_mpirun()) GTEST_SKIP() << "mpirun not found (Debian: openmpi-bin)";
  const fs::path local = fresh("search-local"), mpi = fresh("search-mpi");
  const CommandResult rl = run_command(study("tiny-search.xml", local, "--jobs 2"));
  ASSERT_EQ(rl.exit_code, 0) << rl.output;
  const CommandResult rm = run_command(mpirun(2) + study("tiny-search.xml", mpi));
  ASSERT_EQ(rm.exit_code, 0) << rm.output;
  EXPECT_EQ(rows_without_wall_time(mpi / "table.csv"), rows_without_wall_time(local / "table.csv"));
  EXPECT_EQ(text_of(mpi / "limits.csv"), text_of(local / "limits.csv"));
  EXPECT_NE(text_of(local / "limits.csv").find("found"), std::string::npos);
  for (const auto& d : {local, mpi}) fs::remove_all(d);
}

TEST(StudyRegression, KilledStudyResumesWithoutRedoingRunsAndEndsWithTheSameTable) {
  const fs::path reference = fresh("resume-reference"), killed = fresh("resume-killed");
  const CommandResult r = run_command(study("tiny-search.xml", reference, "--jobs 2"));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // Start the study as a child, wait for three finished rows, then SIGKILL it.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string file = kStudies + "tiny-search.xml";
    const std::string out = killed.string();
    execl(QUAKERAIL_BINARY, QUAKERAIL_BINARY, "study", file.c_str(), "--quiet", "--jobs", "1", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  long rows_at_kill = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(killed / "table.csv");
    std::string line;
    long rows = -1;
    while (std::getline(in, line)) ++rows;
    if (rows >= 3) {
      rows_at_kill = rows;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the study finished before it could be killed";
  ASSERT_GE(rows_at_kill, 3);
  EXPECT_FALSE(fs::exists(killed / "limits.csv"));

  const CommandResult resumed = run_command(study("tiny-search.xml", killed, "--jobs 2"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(rows_without_wall_time(killed / "table.csv"), rows_without_wall_time(reference / "table.csv"));
  EXPECT_EQ(text_of(killed / "limits.csv"), text_of(reference / "limits.csv"));
  const auto summary = nlohmann::json::parse(text_of(killed / "summary.json"));
  EXPECT_GE(summary["runs"]["reused"].get<long>(), rows_at_kill);
  EXPECT_EQ(summary["runs"]["reused"].get<long>() + summary["runs"]["executed"].get<long>(),
            summary["runs"]["total"].get<long>());
  // A finished study run again redoes nothing.
  const CommandResult again = run_command(study("tiny-search.xml", killed));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(nlohmann::json::parse(text_of(killed / "summary.json"))["runs"]["executed"], 0);
  for (const auto& d : {reference, killed}) fs::remove_all(d);
}

TEST(StudyRegression, FailingRunIsRecordedAndTheStudyCompletes) {
  const fs::path out = fresh("failing");
  const CommandResult r = run_command(study("failing-run.xml", out, "--jobs 2"));
  EXPECT_EQ(r.exit_code, 1) << "a study with a failed run exits 1: " << r.output;
  const auto rows = rows_without_wall_time(out / "table.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][2], "failed");
  EXPECT_NE(rows[1].back().find("did not converge"), std::string::npos) << rows[1].back();
  EXPECT_EQ(rows[2][2], "completed");
  EXPECT_EQ(rows[2].back(), "");
  const auto summary = nlohmann::json::parse(text_of(out / "summary.json"));
  EXPECT_EQ(summary["runs"]["failed"], 1);
  EXPECT_EQ(summary["runs"]["total"], 2);
  fs::remove_all(out);
}

TEST(StudyRegression, BadInputStopsBeforeAnyRunWithFileLineAndExitCode2) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bad-unknown-path.xml", "bad-unknown-path.xml:5: error: parameter 'excitation.vertical.sine.amplitude'"},
      {"bad-empty-range.xml", "bad-empty-range.xml:5: error: <parameter> attribute 'step': empty range"},
      {"bad-unit.xml", "bad-unit.xml:4: error: <parameter> attribute 'values': expected an acceleration"},
      {"bad-metric.xml", "bad-metric.xml:5: error: <metrics> attribute 'list': unknown metric 'peak-speed'"},
  };
  for (const auto& [file, expected] : cases) {
    const fs::path out = fresh("bad");
    const CommandResult r = run_command(study(file, out));
    EXPECT_EQ(r.exit_code, 2) << file << ": " << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << file << ": " << r.output;
    EXPECT_FALSE(fs::exists(out / "table.csv")) << file << ": no run may start";
  }
  // The bracket is known only after its two runs: both are run, nothing else.
  const fs::path out = fresh("bad-bracket");
  const CommandResult r = run_command(study("bad-not-bracketed.xml", out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad-not-bracketed.xml:10: error: <search> attribute 'upper': the bracket does not bracket"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(rows_without_wall_time(out / "table.csv").size(), 3u);
  EXPECT_FALSE(fs::exists(out / "limits.csv"));
  fs::remove_all(out);
}
