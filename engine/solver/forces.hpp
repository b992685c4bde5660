#pragma once
// Steps 1–5 of a time step (DESIGN.md "One pipeline, two solvers"): ground
// motion, structure and vehicle kinematics, interaction force laws, and the
// generalised forces on the DOF. Solver-independent.
#include <Eigen/Dense>
#include <limits>
#include <vector>

#include "bodycontact/body_contact.hpp"
#include "contact/wheel_rail.hpp"
#include "solver/model.hpp"
#include "solver/state.hpp"
#include "structure/hysteresis.hpp"

namespace quakerail::structure {
struct FlexibleStructure;
}

namespace quakerail::solver {

/// What one wheel's contact gives at the current iterate (outputs, events).
struct WheelResult {
  contact::WheelRailKinematics kinematics;
  contact::WheelRailForces forces;
  double lift = 0.0;              ///< m, vertical gap of the tread above the rail (≥ 0)
  double unloading_ratio = 0.0;   ///< ΔP/P = (P0 − P)/P0
  double derailment_coefficient = 0.0;  ///< Q/P (0 when unloaded)
  bool on_track_structure = false;       ///< after derailment: touching slab or rail
  /// Rail displacement under the wheel relative to the ground (flexible structure; 0 on rigid ground), m.
  double rail_lateral = 0.0, rail_vertical = 0.0;
};

/// Per wheel, the rows mapping the structure's modal coordinates to its rail's
/// displacement at the wheel (3 × modes) and their derivative along the track.
struct RailRows {
  bool on_structure = false;
  Eigen::MatrixXd value, slope, work_value, work_slope;
  double lateral = 0.0, vertical = 0.0, lateral_rate = 0.0, vertical_rate = 0.0;  ///< at the iterate
};

/// Preallocated buffers for one run (no allocation in the time loop).
struct Scratch {
  Eigen::VectorXd generalised_force;
  std::vector<double> history_trial;
  std::vector<WheelResult> wheels;
  bodycontact::BodyContactScratch body_contact;  ///< censor points against Γ (empty without)
  double ground_lateral = 0.0, ground_vertical = 0.0;  ///< m/s^2 at the last evaluation
  // Flexible structure: rail rows per wheel (recomputed when the time changes),
  // the other wheel of each wheel's wheelset, and the springs' trial states.
  std::vector<RailRows> rails;
  double rail_rows_time = std::numeric_limits<double>::quiet_NaN();
  std::vector<int> partner_wheel;
  std::vector<structure::HysteresisSpring> springs;
  std::vector<double> spring_deformation, spring_force;
  // Bullet mesh collisions (<solver bullet-collisions="meshes">; empty
  // otherwise), per body, over the last step: the normal force of its
  // collisions (N, Σ contact impulses / Δt), the deepest penetration (m) and
  // the collision mesh that pushed hardest (index into Model::collision_meshes, −1 none).
  std::vector<double> collision_force, collision_penetration;
  std::vector<int> collision_mesh;
  explicit Scratch(const Model& model);
};

/// Fills scratch.rails for the wheels' track positions at `time` (a flexible
/// structure only; recomputed only when the time changes).
void update_rail_rows(const Model& model, double time, Scratch& scratch);

// The structure's part of the pipeline (step 2 and the rails under the wheels),
// shared by the modal solver and the rigid-body engine. No allocation.

/// The rail's displacement and rate under each wheel from the modal
/// coordinates q and rates q̇ (Φ·q, Φ·q̇ + V·Φ'·q with the rows of
/// update_rail_rows; zero where a wheel is off the structure).
void update_rail_motion(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& q_rate, Scratch& scratch);

/// The rail under wheel w relative to the ground (track axes) and the track's
/// roll at its wheelset from the two rails' vertical displacements
/// (field-positive for that wheel's side as in the contact kinematics).
struct RailUnderWheel {
  double lateral = 0.0, vertical = 0.0, lateral_rate = 0.0, vertical_rate = 0.0;  ///< m, m/s
  double roll = 0.0, roll_rate = 0.0;  ///< rad, rad/s
};
RailUnderWheel rail_under_wheel(const Model& model, const Scratch& scratch, size_t wheel);

/// The forces on the modes other than the wheels' (per unit modal mass):
/// with `own_terms` −ω²q − 2ζωq̇, then − Γ ü_g, the dampers' non-diagonal
/// coupling and the nonlinear springs' pseudo-forces rowᵀ(k0·δ − f(δ)), f
/// from each spring's committed state in `state` (trial states and the
/// spring channels go to scratch).
void structure_forces(const structure::FlexibleStructure& structure, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& q_rate, double ground_lateral, double ground_vertical,
                      bool own_terms, const State& state, Scratch& scratch, Eigen::Ref<Eigen::VectorXd> out);

/// The force (Fy, Fz; track axes) of a wheel on its wheelset, reacted by the
/// rail: −Φ_railᵀ·F added to the modal forces.
void add_rail_reaction(const RailRows& rows, double lateral, double vertical, Eigen::Ref<Eigen::VectorXd> modal);

/// Total generalised force Q(t, x, ẋ) on the train: gravity, suspension,
/// wheel–rail or wheel–track contact, gyroscopic terms and the inertial
/// load of the ground motion. `dt` is the length of the step ending at t
/// (for laws with internal state). Fills scratch.generalised_force,
/// scratch.history_trial and scratch.wheels.
void evaluate_forces(const Model& model, double time, double dt, const Eigen::VectorXd& position,
                     const Eigen::VectorXd& velocity, const State& state, Scratch& scratch);

}  // namespace quakerail::solver
