#pragma once
// Steps 1–5 of a time step (DESIGN.md "One pipeline, two solvers"): ground
// motion, structure and vehicle kinematics, interaction force laws, and the
// generalised forces on the DOF. Solver-independent.
#include <Eigen/Dense>
#include <vector>

#include "bodycontact/body_contact.hpp"
#include "contact/wheel_rail.hpp"
#include "solver/model.hpp"
#include "solver/state.hpp"

namespace quakerail::solver {

/// What one wheel's contact gives at the current iterate (outputs, events).
struct WheelResult {
  contact::WheelRailKinematics kinematics;
  contact::WheelRailForces forces;
  double lift = 0.0;              ///< m, vertical gap of the tread above the rail (≥ 0)
  double unloading_ratio = 0.0;   ///< ΔP/P = (P0 − P)/P0
  double derailment_coefficient = 0.0;  ///< Q/P (0 when unloaded)
  bool on_track_structure = false;       ///< after derailment: touching slab or rail
};

/// Preallocated buffers for one run (no allocation in the time loop).
struct Scratch {
  Eigen::VectorXd generalised_force;
  std::vector<double> history_trial;
  std::vector<WheelResult> wheels;
  bodycontact::BodyContactScratch body_contact;  ///< censor points against Γ (empty without)
  double ground_lateral = 0.0, ground_vertical = 0.0;  ///< m/s^2 at the last evaluation
  explicit Scratch(const Model& model);
};

/// Total generalised force Q(t, x, ẋ) on the train: gravity, suspension,
/// wheel–rail or wheel–track contact, gyroscopic terms and the inertial
/// load of the ground motion. `dt` is the length of the step ending at t
/// (for laws with internal state). Fills scratch.generalised_force,
/// scratch.history_trial and scratch.wheels.
void evaluate_forces(const Model& model, double time, double dt, const Eigen::VectorXd& position,
                     const Eigen::VectorXd& velocity, const State& state, Scratch& scratch);

}  // namespace quakerail::solver
