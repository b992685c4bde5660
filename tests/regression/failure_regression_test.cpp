// A run that fails — no convergence, a non-finite state, runaway energy —
// stops with exit code 1, names time, place and cause, keeps what it computed
// up to its last good state, and its summary says "failed".
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "common/constants.hpp"
#include "output/run_directory.hpp"
#include "scene/document.hpp"
#include "solver/model.hpp"
#include "simulation/simulation.hpp"
#include "support/cli.hpp"

namespace {

using quakerail::testing::CommandResult;
using quakerail::testing::run_quakerail;

const std::string kSource = QUAKERAIL_SOURCE_DIR;

TEST(FailureRegression, NonConvergenceStopsWithTimePlaceCauseAndKeepsResults) {
  const auto dir = std::filesystem::temp_directory_path() / "quakerail-failure-regression";
  std::filesystem::remove_all(dir);
  // Two iterations and no subdivision cannot follow the first flange impact
  // (the modal solver's Newmark iteration; the Bullet engine does not iterate).
  const CommandResult r =
      run_quakerail("run " + kSource + "/scenes/paper-excitation-stiff.xml --solver newmark --quiet --out " +
                    dir.string() + " --set solver.max-iterations=2 --set solver.max-subdivisions=0"
                    " --set solver.duration=1s");
  const std::string& output = r.output;
  ASSERT_NE(r.exit_code, -1) << "the run did not exit normally: " << output;
  EXPECT_EQ(r.exit_code, 1) << output;
  EXPECT_NE(output.find("simulation failed at t = "), std::string::npos) << output;
  EXPECT_NE(output.find(" in car1."), std::string::npos) << "the place must name a DOF: " << output;
  EXPECT_NE(output.find("did not converge"), std::string::npos) << output;

  std::ifstream in(dir / "summary.json");
  ASSERT_TRUE(in) << "summary.json must be written for a failed run";
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "failed");
  const double failure_time = summary["error"]["time"].get<double>();
  EXPECT_GT(failure_time, 0.0);
  EXPECT_LT(failure_time, 1.0);
  EXPECT_NE(summary["error"]["place"].get<std::string>().find("car1."), std::string::npos);
  // The time history up to the failure is kept, and ends at it.
  std::ifstream series(dir / "timeseries.csv");
  std::string line, last;
  int rows = 0;
  while (std::getline(series, line)) {
    if (!line.empty()) last = line;
    ++rows;
  }
  EXPECT_GT(rows, 10);
  const double last_time = std::stod(last.substr(0, last.find(',')));
  EXPECT_LE(last_time, failure_time + 1e-9);
  EXPECT_GT(last_time, failure_time - 0.01);
  std::filesystem::remove_all(dir);
}

}  // namespace

// ---------------------------------------------------------------- each kind of numerical failure
// Through the library, with a model broken on purpose after compiling: the
// message names time, place (a DOF) and cause, the state kept is the last good
// one, and the run directory's summary says "failed".

namespace {

quakerail::solver::Model paper_excitation(double duration) {
  return quakerail::solver::compile(quakerail::scene::read_scene(
      kSource + "/scenes/paper-excitation-stiff.xml", {{"solver.duration", std::to_string(duration) + " s"}}));
}

void expect_failed_summary(const quakerail::solver::Simulation& sim, const quakerail::solver::RunResult& r,
                           const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  quakerail::output::write_run_directory(dir.string(), sim, r, {});
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_EQ(summary["error"]["place"], r.failure_place);
  std::filesystem::remove_all(dir);
}

TEST(FailureRegression, NonFiniteForceNamesTimePlaceCause) {
  auto model = paper_excitation(0.1);
  // A suspension spring whose stiffness is NaN: the first force evaluation is not finite.
  for (auto& e : model.train.elements)
    if (e.name.find("car1.primary.") == 0) {
      e.law.stiffness = std::numeric_limits<double>::quiet_NaN();
      break;
    }
  quakerail::solver::Simulation sim(model);
  const auto r = sim.run();
  ASSERT_EQ(r.status, quakerail::solver::RunStatus::Failed);
  EXPECT_NE(r.message.find("simulation failed at t = 0.000000 s in car1."), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("the solution became non-finite (NaN or Inf)"), std::string::npos) << r.message;
  EXPECT_EQ(r.failure_place.find("car1."), 0u) << r.failure_place;
  expect_failed_summary(sim, r, "quakerail-failure-non-finite");
}

TEST(FailureRegression, RunawayEnergyNamesTimePlaceCauseAndKeepsTheLastGoodState) {
  auto model = paper_excitation(0.2);
  // Negative damping in the secondary lateral suspension feeds energy into the
  // motion on every step: an instability that stays finite for a while.
  for (auto& e : model.train.elements)
    if (e.name.find(".secondary.air-spring-y.") != std::string::npos) e.law.damping = -2e7;
  quakerail::solver::Simulation sim(model);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.train.dof_count), v = x;
  v[0] = 1e-3;  // car1.carbody.y: a seed for the instability
  sim.set_initial_state(x, v);
  const auto r = sim.run();
  ASSERT_EQ(r.status, quakerail::solver::RunStatus::Failed) << "the negative damping should have run away";
  EXPECT_NE(r.message.find("simulation failed at t = "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(" in car1."), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("runaway energy: the kinetic energy of the motion relative to the ground"),
            std::string::npos)
      << r.message;
  EXPECT_GT(r.failure_time, 0.0);
  EXPECT_LT(r.failure_time, 0.2);
  // The state kept is the last one that passed every check, one step before.
  EXPECT_TRUE(sim.state().position.allFinite());
  EXPECT_NEAR(sim.state().time, r.failure_time - model.solver.time_step, 1e-9);
  expect_failed_summary(sim, r, "quakerail-failure-runaway");
}

TEST(FailureRegression, OrdinaryRunsStayFarBelowTheEnergyBound) {
  // The paper's excitation with derailment and landing: no runaway reported,
  // and at every step the relative motion's kinetic energy ½·ẋᵀMẋ stays below
  // a thousandth of the bound the runaway check applies (docs/robustness.md:
  // about 1.75·10⁸ J for one car at 300 km/h, against at most 8·10⁴ J in the
  // first 2 s of the paper's example 2; measured here 6.4·10⁴ J).
  const auto model = paper_excitation(2.0);
  // The bound's reserve, ½·M·V² + M·g·h with h the highest CG (docs/robustness.md).
  double mass = 0.0, height = 0.0;
  for (const auto& b : model.train.bodies) {
    mass += b.mass;
    height = std::max(height, b.cg_height);
  }
  const double speed = model.train.speed;
  const double reserve = 0.5 * mass * speed * speed + mass * quakerail::kStandardGravity * height;
  EXPECT_NEAR(reserve, 1.75e8, 0.01e8);
  quakerail::solver::Simulation sim(model);
  const int n = model.train.dof_count;
  double peak_energy = 0.0, peak_ratio = 0.0;
  sim.stop_when([&](const quakerail::solver::Simulation& s) {
    const double energy = 0.5 * model.train.mass.dot(s.state().velocity.head(n).cwiseAbs2());
    peak_energy = std::max(peak_energy, energy);
    peak_ratio = std::max(peak_ratio, energy / (s.state().energy_input + reserve));
    return false;
  });
  const auto r = sim.run();
  EXPECT_EQ(r.status, quakerail::solver::RunStatus::Completed) << r.message;
  EXPECT_GT(sim.state().energy_input, 0.0);
  std::printf("largest kinetic energy %.4g J, %.3g of the runaway bound\n", peak_energy, peak_ratio);
  EXPECT_GT(peak_energy, 1e3);  // the run does shake the car
  EXPECT_LT(peak_ratio, 1e-3);
}

}  // namespace
