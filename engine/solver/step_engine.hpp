#pragma once
// The seam between the time loop (simulation.cpp: events, checks, recording)
// and the engine that advances the state: the Newmark engine (the paper's
// formulation, newmark/newmark_engine.hpp) or the Bullet rigid-body engine
// (engine/bullet). Both take the forces from the one pipeline
// (engine/pipeline) and leave its results in Scratch, so events, checks and
// recording do not know which engine ran.
#include <string>
#include <vector>

#include "solver/model.hpp"
#include "solver/state.hpp"
#include "solver/step_report.hpp"

namespace quakerail::pipeline {
struct Scratch;
}

namespace quakerail::solver {

class CheckpointWriter;
class CheckpointReader;

class StepEngine {
 public:
  virtual ~StepEngine() = default;
  /// Takes the state at its time (positions and velocities as set), fills
  /// state.acceleration and the force results in scratch (for events and the first sample).
  virtual void start(State& state, pipeline::Scratch& scratch) = 0;
  /// Advances the state by the model's time step (the train's DOF and, with a
  /// flexible structure, its modal coordinates) and counts it: state.steps
  /// grows by one and state.time becomes steps·Δt. Scratch then holds the force
  /// results at the new state. Commits the force laws' and the structure's
  /// springs' history.
  virtual StepReport step(State& state, pipeline::Scratch& scratch) = 0;
  /// Checkpoints (solver/checkpoint.cpp): writes what the engine carries from
  /// one step to the next beyond `state` (taken between steps), so that an
  /// engine restored from it continues as this one would.
  virtual void save(CheckpointWriter& out, const State& state) const = 0;
  /// Restores that into an engine built from the same model and not yet
  /// started; `state` is already restored. Fills scratch as the last step
  /// left it. Throws InputError when the saved engine does not fit the model.
  virtual void restore(CheckpointReader& in, const State& state, pipeline::Scratch& scratch) = 0;
  /// Finite-difference Jacobians computed so far (the Newmark engine's modified Newton; 0 for others).
  virtual long jacobian_evaluations() const { return 0; }
  /// The meshes the engine's bodies collide with, named, when it reports
  /// collisions (Scratch::collision_force per body, indices into this list);
  /// null when it has none (no collision channels or events).
  virtual const std::vector<std::string>* collision_meshes() const { return nullptr; }
};

}  // namespace quakerail::solver
