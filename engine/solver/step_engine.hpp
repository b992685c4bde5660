#pragma once
// The seam between the time loop (simulation.cpp: events, checks, recording)
// and a solver that is not the Newmark integrator: the rigid-body engine
// advances the State by one step and leaves the force results in Scratch.
#include <memory>

#include "solver/forces.hpp"
#include "solver/model.hpp"
#include "solver/newmark.hpp"
#include "solver/state.hpp"

namespace quakerail::solver {

class CheckpointWriter;
class CheckpointReader;

class StepEngine {
 public:
  virtual ~StepEngine() = default;
  /// Takes the state at its time (positions and velocities as set), fills
  /// state.acceleration and the force results in scratch (for events and the first sample).
  virtual void start(State& state, Scratch& scratch) = 0;
  /// Advances the state by the model's time step (the train's DOF and, with a
  /// flexible structure, its modal coordinates); scratch then holds the force
  /// results at the new state. Commits the force laws' and the structure's
  /// springs' history.
  virtual StepReport step(State& state, Scratch& scratch) = 0;
  /// Checkpoints (solver/checkpoint.cpp): writes what the engine carries from
  /// one step to the next beyond `state` (taken between steps), so that an
  /// engine restored from it continues as this one would.
  virtual void save(CheckpointWriter& out, const State& state) const = 0;
  /// Restores that into an engine built from the same model and not yet
  /// started; `state` is already restored. Fills scratch as the last step
  /// left it. Throws InputError when the saved engine does not fit the model.
  virtual void restore(CheckpointReader& in, const State& state, Scratch& scratch) = 0;
};

/// The Bullet rigid-body engine (engine/bullet); throws InputError for scenes it cannot run.
std::unique_ptr<StepEngine> make_bullet_engine(const Model& model);

}  // namespace quakerail::solver
