// Whole-run timing of the pure-modal solver: the real-time factor (simulated
// seconds per wall-clock second) of the scenes in scenes/ with one car at
// Δt = 1e-4 s on one core. The scene is read and compiled once (contact tables
// included) outside the timed region; each iteration constructs a Simulation
// and runs it, recording the time history as `quakerail run` does (writing the
// run directory is not timed).
//
//   build/tests/quakerail_bench --benchmark_filter=Run
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "scene/document.hpp"
#include "timed_runs.hpp"

namespace qs = quakerail::solver;

namespace {

void run_scene(benchmark::State& state, const std::string& scene_file,
               std::vector<quakerail::scene::Override> more = {}) {
  const double duration = static_cast<double>(state.range(0));
  more.push_back({"solver.duration", std::to_string(duration) + " s"});
  more.push_back({"solver.time-step", "1e-4 s"});
  more.push_back({"solver.method", "newmark"});  // this file times the Newmark solver (bullet is the default)
  const quakerail::scene::Node scene =
      quakerail::scene::read_scene(std::string(QUAKERAIL_SOURCE_DIR) + "/scenes/" + scene_file, more);
  const qs::Model model = qs::compile(scene);
  long steps = 0, iterations = 0, subdivided = 0;
  bool derailed = false;
  const quakerail::bench::RunTimes times =
      quakerail::bench::timed_runs(state, model, [&](const qs::Simulation& simulation, const qs::RunResult& result) {
        steps += result.steps;
        iterations += result.iterations;
        subdivided += result.subdivided_steps;
        for (const auto& e : simulation.events()) derailed = derailed || e.kind == quakerail::solver::EventKind::Derailment;
      });
  state.counters["simulated_s"] = duration;
  quakerail::bench::set_real_time_factors(state, times);
  state.counters["iterations_per_step"] = steps > 0 ? static_cast<double>(iterations) / steps : 0.0;
  state.counters["subdivided_steps"] = static_cast<double>(subdivided) / std::max<long>(1, state.iterations());
  state.counters["derailed"] = derailed ? 1 : 0;
  state.counters["dof"] = model.train.dof_count;
  state.counters["modes"] = model.mode_count();
}

void BM_RunPaperExcitation(benchmark::State& state) { run_scene(state, "paper-excitation-stiff.xml"); }
void BM_RunUndisturbed(benchmark::State& state) { run_scene(state, "undisturbed.xml"); }

}  // namespace

// 2 s: the first two waves (flange contact, wheel lift); 5 s: the whole excitation.
// One car on the 300 m viaduct (paper excitation), 200 and 20 structure modes.
void BM_RunViaduct200Modes(benchmark::State& state) { run_scene(state, "paper-excitation-viaduct.xml"); }
void BM_RunViaduct20Modes(benchmark::State& state) {
  run_scene(state, "paper-excitation-viaduct.xml", {{"structure.modes", "20"}});
}
// The paper's example 1 on that viaduct with its wall shells as Γ (3 s: the
// derailment at 1.5 s and the first blows on the left wall from 2.26 s), and
// the same run without Γ.
void BM_RunViaductWalls(benchmark::State& state) { run_scene(state, "paper-example-1-viaduct.xml"); }
BENCHMARK(BM_RunViaductWalls)->Arg(3)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_RunViaduct200Modes)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_RunViaduct20Modes)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_RunPaperExcitation)->Arg(2)->Arg(5)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_RunUndisturbed)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
