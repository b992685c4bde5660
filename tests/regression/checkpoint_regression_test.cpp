// Checkpoint and restart: a run killed with SIGKILL while it writes a
// checkpoint keeps a readable run directory, resumes from the previous
// checkpoint and ends with the same time history, bit for bit, as a run that
// was never interrupted; a checkpoint refuses a model it does not belong to.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <memory>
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
#include "simulation/checkpoint.hpp"
#include "solver/model.hpp"
#include "simulation/simulation.hpp"
#include "structure/flexible_structure.hpp"
#include "support/cli.hpp"
#include "vehicle/train_model.hpp"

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

/// Runs `scene` (arguments of `quakerail run`) whole and again with a
/// checkpoint every `every` s, killed halfway through writing the checkpoint
/// after the one at `previous` s (the `stall`-th write); resumes the killed run
/// and compares its results with the whole run's, byte for byte.
void kill_resume_compare(const std::string& name, const std::vector<std::string>& scene, const std::string& every,
                         int stall, double previous, long previous_steps) {
  const fs::path base = fs::temp_directory_path() / ("quakerail-checkpoint-regression-" + name);
  fs::remove_all(base);
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = scene;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_EQ(wait_exit_code(start_run(with({"--out", (base / "whole").string()}), 0)), 0);

  const fs::path dir = base / "interrupted";
  const pid_t pid = start_run(with({"--out", dir.string(), "--checkpoint-every", every}), stall);
  kill_while_writing(pid, dir, previous);

  // Still readable: the summary says the run is incomplete and where it can be
  // resumed; the checkpoint it names is whole.
  const nlohmann::json summary = nlohmann::json::parse(read_all(dir / "summary.json"));
  EXPECT_EQ(summary["status"], "incomplete");
  EXPECT_NEAR(summary["checkpoint"]["time_s"].get<double>(), previous, 1e-9);
  const auto info = quakerail::solver::read_checkpoint_info((dir / "checkpoint.bin").string());
  EXPECT_NEAR(info.time, previous, 1e-9);
  EXPECT_EQ(info.steps, previous_steps);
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

TEST(CheckpointRegression, RunKilledMidWriteIsReadableAndResumesBitIdentical) {
  // 2 s of the paper's example 2: flange impacts, lifts and derailment fall on
  // both sides of the checkpoints (0.5 s and 1 s; the third, 1.5 s, is
  // interrupted halfway).
  kill_resume_compare("newmark",
                      {"run", kSource + "/scenes/paper-example-2.xml", "--quiet", "--solver", "newmark", "--set",
                       "solver.duration=2s", "--set",
                       "output.rate=500Hz"},
                      "0.5s", 3, 1.0, 10000);
}

TEST(CheckpointRegression, BulletRunKilledMidWriteResumesBitIdentical) {
  // The same through `--solver bullet` with the mesh collisions on: checkpoints
  // at 0.2 s and 0.4 s, the second interrupted halfway.
  kill_resume_compare("bullet",
                      {"run", kSource + "/scenes/paper-example-2.xml", "--quiet", "--solver", "bullet", "--set",
                       "solver.bullet-collisions=meshes", "--set", "solver.duration=0.6s", "--set", "output.rate=500Hz"},
                      "0.2s", 2, 0.2, 2000);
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
  const quakerail::testing::CommandResult resumed =
      quakerail::testing::run_quakerail("run --resume " + dir.string() + " --quiet");
  const std::string& output = resumed.output;
  EXPECT_EQ(resumed.exit_code, 2) << output;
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

quakerail::solver::Model with_solver(const std::string& xml, const std::string& attributes) {
  std::string text = xml;
  const std::string tag = "<solver ";
  text.replace(text.find(tag), tag.size(), tag + attributes + " ");
  return compile_text(text);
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
  const auto model = with_solver(scene_with_cars(1), "method=\"newmark\"");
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
      kSource + "/scenes/viaduct-earthquake.xml", {{"solver.duration", "0.2 s"}, {"solver.method", "newmark"}}));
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

// ---- The Bullet engine: a restored engine continues bit for bit. ----

/// Every recorded value, event and the final state of two runs are the same.
void expect_same_run(const quakerail::solver::Simulation& a, const quakerail::solver::Simulation& b) {
  const auto& ha = a.history();
  const auto& hb = b.history();
  ASSERT_EQ(ha.rows(), hb.rows());
  for (size_t r = 0; r < ha.rows(); ++r)
    for (size_t c = 0; c < ha.channels().size(); ++c)
      ASSERT_EQ(ha.value(r, static_cast<int>(c)), hb.value(r, static_cast<int>(c)))
          << ha.channels()[c].name << " at t = " << ha.value(r, 0) << " s";
  ASSERT_EQ(a.events().size(), b.events().size());
  for (size_t i = 0; i < a.events().size(); ++i) {
    const auto &x = a.events()[i], &y = b.events()[i];
    EXPECT_TRUE(x.time == y.time && x.kind == y.kind && x.car == y.car && x.wheelset == y.wheelset &&
                x.wheel == y.wheel && x.side == y.side && x.body == y.body && x.surface == y.surface && x.value == y.value && x.unit == y.unit)
        << "event " << i << ": " << x.kind << " at " << x.time << " s against " << y.kind << " at " << y.time << " s";
  }
  EXPECT_TRUE(a.state().position == b.state().position);
  EXPECT_TRUE(a.state().velocity == b.state().velocity);
  EXPECT_TRUE(a.state().acceleration == b.state().acceleration);
  EXPECT_EQ(a.state().steps, b.state().steps);
}

/// Runs `model` whole and again with a checkpoint written and restored (into a
/// new Simulation) at each of `times`, each restored simulation saving the
/// same checkpoint again; returns the uninterrupted run.
std::unique_ptr<quakerail::solver::Simulation> expect_resumed_runs_identical(
    const quakerail::solver::Model& model, const std::vector<double>& times, const std::string& name,
    const std::function<void(quakerail::solver::Simulation&)>& initial = {}) {
  auto whole = std::make_unique<quakerail::solver::Simulation>(model);
  if (initial) initial(*whole);
  EXPECT_EQ(whole->run().status, quakerail::solver::RunStatus::Completed);
  const fs::path path = fs::temp_directory_path() / ("quakerail-checkpoint-" + name + ".bin");
  auto current = std::make_unique<quakerail::solver::Simulation>(model);
  if (initial) initial(*current);
  std::string buffer;
  for (const double t : times) {
    current->run({}, t);
    quakerail::solver::write_checkpoint(path.string(), *current, {}, buffer);
    auto resumed = std::make_unique<quakerail::solver::Simulation>(model);
    quakerail::solver::restore_checkpoint(path.string(), *resumed);
    EXPECT_EQ(resumed->state().steps, std::lround(t / model.solver.time_step));
    // Everything saved was restored: the restored simulation saves the same bytes.
    const std::string saved = read_all(path);
    quakerail::solver::write_checkpoint(path.string(), *resumed, {}, buffer);
    EXPECT_TRUE(read_all(path) == saved) << "a restored simulation's checkpoint differs from the one it came from";
    current = std::move(resumed);
  }
  current->run();
  expect_same_run(*whole, *current);
  fs::remove(path);
  return whole;
}

// Rigid ground, two cars under the lateral sine: restored at 0.0703 s (mid
// tangent refresh cycle) and at 0.1357 s, twice in a row; with the
// small-angle rows and with the rotated points of large rotations.
TEST(CheckpointRegression, BulletRestoredSimulationContinuesBitIdentical) {
  for (const char* kinematics : {"small-angle", "large-rotation"}) {
    SCOPED_TRACE(kinematics);
    const auto model =
        with_solver(scene_with_cars(2), std::string("method=\"bullet\" bullet-kinematics=\"") + kinematics + "\"");
    expect_resumed_runs_identical(model, {0.0703, 0.1357}, "bullet");
  }
}

/// Closed boxes (outward faces), each from lo to hi (m, track frame about the car's centre at t = 0).
std::string write_boxes(const std::string& name, const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& boxes) {
  const fs::path file = fs::temp_directory_path() / ("quakerail-checkpoint-" + name + ".obj");
  std::ofstream out(file);
  int base = 0;
  for (const auto& [lo, hi] : boxes) {
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i)
          out << "v " << (i ? hi : lo).x() << ' ' << (j ? hi : lo).y() << ' ' << (k ? hi : lo).z() << '\n';
    const int quads[6][4] = {{1, 5, 7, 3}, {2, 4, 8, 6}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 3, 4, 2}, {5, 6, 8, 7}};
    for (const auto& q : quads)
      out << "f " << base + q[0] << ' ' << base + q[1] << ' ' << base + q[2] << "\nf " << base + q[0] << ' '
          << base + q[2] << ' ' << base + q[3] << '\n';
    base += 8;
  }
  return file.string();
}

/// The longest interval of the car body's mesh collisions (to its end, or the run's).
std::pair<double, double> longest_collision(const quakerail::solver::Simulation& sim) {
  double start = -1, end = -1, since = -1;
  auto keep = [&](double until) {
    if (since >= 0 && until - since > end - start) start = since, end = until;
    since = -1;
  };
  for (const auto& e : sim.events()) {
    if (e.body != "car1.carbody") continue;
    if (e.kind == quakerail::solver::EventKind::BodyCollision) since = e.time;
    if (e.kind == quakerail::solver::EventKind::BodyCollisionEnd) keep(e.time);
  }
  keep(sim.state().time);
  return {start, end};
}

/// Mesh collisions across two checkpoints, a third and two thirds into the
/// car body's longest collision (`initial` sets the start); the peak force must
/// show a real contact.
void expect_collision_resumed_identical(const std::string& name, const std::string& xml,
                                        const std::function<void(quakerail::solver::Simulation&)>& initial) {
  const auto model = compile_text(xml);
  quakerail::solver::Simulation probe(model);
  if (initial) initial(probe);
  probe.run();
  const auto [start, end] = longest_collision(probe);
  ASSERT_GT(end - start, 0.01) << "the car body never stayed in contact for 10 ms";
  const double dt = model.solver.time_step;
  const double t1 = std::round((start + (end - start) / 3) / dt) * dt, t2 = std::round((start + 2 * (end - start) / 3) / dt) * dt;
  const auto whole = expect_resumed_runs_identical(model, {t1, t2}, name, initial);
  const int cf = whole->history().channel_index("car1.carbody.collision-force");
  double peak = 0.0;
  for (size_t r = 0; r < whole->history().rows(); ++r) peak = std::max(peak, whole->history().value(r, cf));
  EXPECT_GT(peak, 1e3);  // N: a real contact, not a graze
  std::printf("%s: car body in contact from %.4f s to %.4f s, checkpoints at %.4f s and %.4f s, peak %.3g N\n",
              name.c_str(), start, end, t1, t2, peak);
}

std::string collision_scene(const std::string& mesh, const std::string& repeat, const std::string& speed,
                            const std::string& excitation, const std::string& duration) {
  return "<scene name=\"collision\"><include file=\"vehicles/shinkansen.xml\"/><train speed=\"" + speed +
         "\"><car/></train><track/><structure kind=\"rigid\"><contact-surface name=\"box\" mesh=\"" + mesh +
         "\" side=\"right\" lower=\"0 m\" upper=\"0.1 m\" repeat=\"" + repeat + "\"/></structure>" + excitation +
         "<solver method=\"bullet\" bullet-collisions=\"meshes\" duration=\"" + duration +
         "\"/><output rate=\"1000 Hz\"/></scene>";
}

// Mesh collisions: the car body, pushed at a wall of 10 m segments repeating
// along the track (1 cm from its side), slides along it in contact at both
// checkpoints; and the car body dropped onto a slab between its bogies rests
// on it (several points of one manifold carry its weight, their impulses
// warm-starting Bullet's solver). The restored manifolds carry the contacts on
// as in the uninterrupted run.
TEST(CheckpointRegression, BulletMeshCollisionAcrossTheCheckpointIsBitIdentical) {
  // The body side is at y = −1.69 m, its floor 0.55 m above the rails; the
  // slab's mesh has a wall beyond reach, for its contact surface.
  const Eigen::Vector3d far_lo(-5.0, -4.0, 0.0), far_hi(5.0, -3.7, 1.0);
  const std::string wall = write_boxes("wall", {{{-5.0, -2.0, 0.0}, {5.0, -1.70, 3.0}}});
  const std::string slab = write_boxes("slab", {{{-5.0, -1.0, 0.3}, {5.0, 1.0, 0.56}}, {far_lo, far_hi}});
  const auto model = compile_text(collision_scene(wall, "10 m", "300 km/h", "", "0.1 s"));
  // The car body moved by `offset` from its static position at `speed` along one of its DOF.
  auto moving = [&](int slot, double offset, double speed) {
    return [&model, slot, offset, speed](quakerail::solver::Simulation& sim) {
      int i = -1;
      for (const auto& b : model.train.bodies)
        if (b.kind == quakerail::vehicle::BodyKind::CarBody) i = b.dof[slot];
      Eigen::VectorXd x = Eigen::VectorXd::Zero(model.dof_count()), v = x;
      x[i] = offset;
      v[i] = speed;
      sim.set_initial_state(x, v);
    };
  };
  expect_collision_resumed_identical(
      "wall",
      collision_scene(wall, "10 m", "300 km/h",
                      "<excitation><lateral><sine frequency=\"2 Hz\" amplitude=\"3 m/s^2\" waves=\"1\"/></lateral>"
                      "</excitation>",
                      "0.16 s"),
      moving(quakerail::vehicle::kLateral, 0.0, -0.3));
  // Lifted 2 cm (1 cm over the slab) and moving down: it lands and stays.
  expect_collision_resumed_identical("slab", collision_scene(slab, "0 m", "20 km/h", "", "0.12 s"),
                                     moving(quakerail::vehicle::kVertical, 0.02, -0.2));
}

std::string girder_scene() {
  // One car at 200 km/h rolling onto a 25 m girder with a yielding (Takeda) spring.
  return "<scene name=\"girder\"><include file=\"vehicles/shinkansen.xml\"/><train speed=\"200 km/h\" start=\"-5 m\">"
         "<car/></train><track/><structure kind=\"modal\" modes=\"12\"><girder-bridge span=\"25 m\" elements=\"20\"/>"
         "<nonlinear-spring nodes=\"11\" dof=\"uy\" law=\"takeda\" stiffness=\"50 MN/m\" yield-force=\"20 kN\"/>"
         "<monitor name=\"midspan\" x=\"12.5 m\" z=\"-1 m\"/></structure><excitation><lateral><sine frequency=\"2 Hz\" "
         "amplitude=\"1 m/s^2\" waves=\"2\"/></lateral></excitation><solver method=\"bullet\" duration=\"0.3 s\"/>"
         "</scene>";
}

// A flexible structure: the modes (exact integration beside Bullet), the
// spring's hysteresis and the rails under the wheels continue bit for bit.
TEST(CheckpointRegression, BulletOnAFlexibleStructureContinuesBitIdentical) {
  const auto model = compile_text(girder_scene());
  ASSERT_TRUE(model.structure);
  ASSERT_FALSE(model.structure->springs.empty());
  expect_resumed_runs_identical(model, {0.1001, 0.2337}, "bullet-girder");
}

// A checkpoint is for the solver that wrote it: the modal solver's refused by
// the Bullet engine and the other way round, and a small-angle engine's by a
// large-rotation one.
// Mesh collisions on a flexible structure: the car body pushed at 1.5 m/s
// against a 40 m viaduct's right wall shell, whose contact surface moves with
// the modes and takes the blows (bullet/deforming_meshes.hpp); checkpoints
// while the car body is in contact with the deforming wall.
TEST(CheckpointRegression, BulletMeshCollisionOnAFlexibleWallIsBitIdentical) {
  const std::string xml =
      "<scene name=\"flexible-wall\"><include file=\"vehicles/shinkansen.xml\"/><train speed=\"36 km/h\" "
      "start=\"20 m\"><car/></train><track/><structure kind=\"modal\" modes=\"40\" damping=\"0.02\"><viaduct "
      "blocks=\"1\" spans-per-block=\"4\" span=\"10 m\" deck-width=\"3.7 m\" column-spacing=\"2.4 m\" "
      "slab-elements-across=\"6\" wall-height=\"3 m\" wall-elements-high=\"3\"/><contact-surface "
      "name=\"right-wall\" side=\"right\" lower=\"0.9 m\" upper=\"1.3 m\"/></structure><excitation><lateral><sine "
      "frequency=\"5 Hz\" amplitude=\"2 m/s^2\" waves=\"1\"/></lateral></excitation><solver method=\"bullet\" "
      "bullet-collisions=\"meshes\" duration=\"0.2 s\" time-step=\"1e-4 s\"/><output rate=\"1000 Hz\"/></scene>";
  const auto model = compile_text(xml);
  expect_collision_resumed_identical("flexible-wall", xml, [&model](quakerail::solver::Simulation& sim) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(model.dof_count()), v = x;
    for (const auto& b : model.train.bodies)
      if (b.kind == quakerail::vehicle::BodyKind::CarBody) v[b.dof[quakerail::vehicle::kLateral]] = -1.5;
    sim.set_initial_state(x, v);
  });
}

TEST(CheckpointRegression, RestoreRefusesAnotherSolversCheckpoint) {
  const auto newmark = with_solver(scene_with_cars(1), "method=\"newmark\"");
  const auto bullet = with_solver(scene_with_cars(1), "method=\"bullet\"");
  const auto bullet_large = with_solver(scene_with_cars(1), "method=\"bullet\" bullet-kinematics=\"large-rotation\"");
  const fs::path path = fs::temp_directory_path() / "quakerail-checkpoint-solver.bin";
  std::string buffer;
  auto expect_refused = [&](const quakerail::solver::Model& writer, const quakerail::solver::Model& reader,
                            const std::string& message) {
    quakerail::solver::Simulation first(writer);
    first.run({}, 0.01);
    quakerail::solver::write_checkpoint(path.string(), first, {}, buffer);
    quakerail::solver::Simulation other(reader);
    try {
      quakerail::solver::restore_checkpoint(path.string(), other);
      ADD_FAILURE() << "restored: " << message;
    } catch (const quakerail::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  expect_refused(newmark, bullet, "checkpoint: written by the 'newmark' solver, expected the 'bullet' solver of this run");
  expect_refused(bullet, newmark, "checkpoint: written by the 'bullet' solver, expected the 'newmark' solver of this run");
  expect_refused(bullet, bullet_large,
                 "checkpoint: written by the engine 'bullet kinematics=small-angle collisions=off', expected 'bullet "
                 "kinematics=large-rotation collisions=off'");
  fs::remove(path);
}

}  // namespace
