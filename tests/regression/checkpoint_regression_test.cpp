// Checkpoint and restart: a run killed with SIGKILL while it writes a
// checkpoint keeps a readable run directory, resumes from the previous
// checkpoint and ends with the same time history, bit for bit, as a run that
// was never interrupted; a checkpoint refuses a model it does not belong to.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "common/error.hpp"
#include "scene/document.hpp"
#include "solver/checkpoint.hpp"
#include "solver/model.hpp"
#include "solver/simulation.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kSource = QUAKERAIL_SOURCE_DIR;
const std::string kBinary = QUAKERAIL_BINARY;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Starts `quakerail run ...` with QUAKERAIL_CHECKPOINT_STALL=stall (0: unset).
pid_t start_run(const std::vector<std::string>& arguments, int stall) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (stall > 0) setenv("QUAKERAIL_CHECKPOINT_STALL", std::to_string(stall).c_str(), 1);
    std::vector<char*> argv{const_cast<char*>(kBinary.c_str())};
    for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    execv(kBinary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Waits until the run is halfway through writing a checkpoint — the summary
/// names the checkpoint before it (at `previous` s) and the temporary beside it
/// has stopped growing, stalled by the test hook — then kills it.
void kill_while_writing(pid_t pid, const fs::path& dir, double previous) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  auto previous_written = [&] {
    std::ifstream in(dir / "summary.json");
    if (!in) return false;
    const auto j = nlohmann::json::parse(in, nullptr, false);
    return !j.is_discarded() && j.contains("checkpoint") && std::abs(j["checkpoint"]["time_s"].get<double>() - previous) < 1e-9;
  };
  std::error_code e;
  std::uintmax_t size = 0;
  for (;;) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no checkpoint write to interrupt";
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!previous_written()) continue;
    const std::uintmax_t now = fs::file_size(dir / "checkpoint.bin.tmp", e);
    if (!e && now > 0 && now == size) break;  // the stalled half-file
    size = e ? 0 : now;
  }
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
}

TEST(CheckpointRegression, RunKilledMidWriteIsReadableAndResumesBitIdentical) {
  const fs::path base = fs::temp_directory_path() / "quakerail-checkpoint-regression";
  fs::remove_all(base);
  // 2 s of the paper's example 2: flange impacts, lifts and derailment fall on
  // both sides of the checkpoints.
  const std::vector<std::string> scene{"run", kSource + "/scenes/paper-example-2.xml", "--quiet",
                                       "--set", "solver.duration=2s", "--set", "output.rate=500Hz"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = scene;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_EQ(wait_exit_code(start_run(with({"--out", (base / "whole").string()}), 0)), 0);

  // Checkpoints at 0.5 s and 1 s; the third (1.5 s) is interrupted halfway.
  const fs::path dir = base / "interrupted";
  const pid_t pid = start_run(with({"--out", dir.string(), "--checkpoint-every", "0.5s"}), 3);
  kill_while_writing(pid, dir, 1.0);

  // Still readable: the summary says the run is incomplete and where it can be
  // resumed; the checkpoint it names is whole.
  const nlohmann::json summary = nlohmann::json::parse(read_all(dir / "summary.json"));
  EXPECT_EQ(summary["status"], "incomplete");
  EXPECT_NEAR(summary["checkpoint"]["time_s"].get<double>(), 1.0, 1e-9);
  const auto info = quakerail::solver::read_checkpoint_info((dir / "checkpoint.bin").string());
  EXPECT_NEAR(info.time, 1.0, 1e-9);
  EXPECT_EQ(info.steps, 10000);
  EXPECT_LT(fs::file_size(dir / "checkpoint.bin.tmp"), fs::file_size(dir / "checkpoint.bin") * 2);

  ASSERT_EQ(wait_exit_code(start_run({"run", "--resume", dir.string(), "--quiet"}, 0)), 0);
  EXPECT_TRUE(read_all(dir / "timeseries.csv") == read_all(base / "whole" / "timeseries.csv"))
      << "the resumed run's timeseries.csv differs from the uninterrupted run's";
  EXPECT_TRUE(read_all(dir / "events.csv") == read_all(base / "whole" / "events.csv"));
  EXPECT_EQ(nlohmann::json::parse(read_all(dir / "summary.json"))["status"], "completed");
  EXPECT_FALSE(fs::exists(dir / "checkpoint.bin")) << "a completed run removes its checkpoint";
  EXPECT_FALSE(fs::exists(dir / "checkpoint.bin.tmp"));
  fs::remove_all(base);
}

TEST(CheckpointRegression, ResumeRefusesAChangedSceneFile) {
  const fs::path base = fs::temp_directory_path() / "quakerail-checkpoint-changed";
  fs::remove_all(base);
  fs::create_directories(base);
  const fs::path scene = base / "scene.xml";
  auto write_scene = [&](const std::string& speed) {
    std::ofstream(scene) << "<scene name=\"changed\">\n  <include file=\"" << kSource
                         << "/scenes/vehicles/shinkansen.xml\"/>\n  <train speed=\"" << speed
                         << "\"><car/></train>\n  <track/>\n  <structure kind=\"rigid\"/>\n"
                            "  <solver duration=\"0.5 s\" time-step=\"1e-4 s\"/>\n  <output rate=\"200 Hz\"/>\n"
                            "</scene>\n";
  };
  write_scene("300 km/h");
  const fs::path dir = base / "run";
  const pid_t pid = start_run({"run", scene.string(), "--quiet", "--out", dir.string(), "--checkpoint-every", "0.1s"}, 2);
  kill_while_writing(pid, dir, 0.1);
  write_scene("320 km/h");
  const std::string command = kBinary + " run --resume " + dir.string() + " --quiet 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 2) << output;
  EXPECT_NE(output.find(scene.string() + ": error: run --resume: expected the scene the checkpoint was written from, "
                                         "found the file changed since"),
            std::string::npos)
      << output;
  fs::remove_all(base);
}

quakerail::solver::Model compile_text(const std::string& xml) {
  return quakerail::solver::compile(
      quakerail::scene::read_scene_text(xml, "checkpoint-test.xml", {}, kSource + "/scenes"));
}

std::string scene_with_cars(int cars) {
  std::string train = "<train speed=\"300 km/h\">";
  for (int c = 0; c < cars; ++c) train += "<car/>";
  return "<scene name=\"cars\"><include file=\"vehicles/shinkansen.xml\"/>" + train +
         "</train><track/><structure kind=\"rigid\"/><excitation><lateral><sine frequency=\"1 Hz\" "
         "amplitude=\"3.8 m/s^2\" waves=\"1\"/></lateral></excitation><solver duration=\"0.2 s\" "
         "time-step=\"1e-4 s\"/><output rate=\"1000 Hz\"/></scene>";
}

TEST(CheckpointRegression, RestoredSimulationContinuesBitIdentical) {
  const auto model = compile_text(scene_with_cars(1));
  quakerail::solver::Simulation whole(model);
  whole.run();
  const fs::path path = fs::temp_directory_path() / "quakerail-checkpoint-api.bin";
  {
    quakerail::solver::Simulation first(model);
    first.run({}, 0.07);
    std::string buffer;
    quakerail::solver::write_checkpoint(path.string(), first, {}, buffer);
  }
  quakerail::solver::Simulation resumed(model);
  quakerail::solver::restore_checkpoint(path.string(), resumed);
  EXPECT_EQ(resumed.state().steps, 700);
  resumed.run();
  const auto& a = whole.history();
  const auto& b = resumed.history();
  ASSERT_EQ(a.rows(), b.rows());
  for (size_t r = 0; r < a.rows(); ++r)
    for (size_t c = 0; c < a.channels().size(); ++c)
      ASSERT_EQ(a.value(r, static_cast<int>(c)), b.value(r, static_cast<int>(c))) << "row " << r << " channel " << c;
  EXPECT_EQ(whole.state().iterations, resumed.state().iterations);
  fs::remove(path);
}

TEST(CheckpointRegression, FlexibleStructureModesAreSavedAndRestored) {
  // The viaduct's modal coordinates follow the train's DOF in the state vectors.
  const auto model = quakerail::solver::compile(quakerail::scene::read_scene(
      kSource + "/scenes/viaduct-earthquake.xml", {{"solver.duration", "0.2 s"}}));
  quakerail::solver::Simulation whole(model);
  ASSERT_GT(whole.state().position.size(), model.train.dof_count);
  whole.run();
  const fs::path path = fs::temp_directory_path() / "quakerail-checkpoint-modes.bin";
  {
    quakerail::solver::Simulation first(model);
    first.run({}, 0.1);
    std::string buffer;
    quakerail::solver::write_checkpoint(path.string(), first, {}, buffer);
  }
  quakerail::solver::Simulation resumed(model);
  quakerail::solver::restore_checkpoint(path.string(), resumed);
  resumed.run();
  ASSERT_EQ(whole.history().rows(), resumed.history().rows());
  for (size_t r = 0; r < whole.history().rows(); ++r)
    for (size_t c = 0; c < whole.history().channels().size(); ++c)
      ASSERT_EQ(whole.history().value(r, static_cast<int>(c)), resumed.history().value(r, static_cast<int>(c)))
          << whole.history().channels()[c].name << " at row " << r;
  EXPECT_TRUE(whole.state().position == resumed.state().position);
  fs::remove(path);
}

TEST(CheckpointRegression, RestoreIntoAnotherModelNamesTheMismatch) {
  const auto one = compile_text(scene_with_cars(1));
  const auto two = compile_text(scene_with_cars(2));
  const fs::path path = fs::temp_directory_path() / "quakerail-checkpoint-mismatch.bin";
  quakerail::solver::Simulation first(one);
  first.run({}, 0.01);
  std::string buffer;
  quakerail::solver::write_checkpoint(path.string(), first, {}, buffer);
  quakerail::solver::Simulation other(two);
  try {
    quakerail::solver::restore_checkpoint(path.string(), other);
    FAIL() << "a one-car checkpoint restored into a two-car model";
  } catch (const quakerail::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint: the position vector has 31 entries, the model 62: the scene "
                                         "(or the program) changed since the checkpoint was written"),
              std::string::npos)
        << e.what();
  }
  // A damaged file is named as such, not read.
  std::string bytes = read_all(path);
  bytes[bytes.size() / 2] ^= 0x5a;
  std::ofstream(path, std::ios::binary) << bytes;
  quakerail::solver::Simulation again(one);
  try {
    quakerail::solver::restore_checkpoint(path.string(), again);
    FAIL() << "a damaged checkpoint was restored";
  } catch (const quakerail::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("found a damaged or truncated file"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

}  // namespace
