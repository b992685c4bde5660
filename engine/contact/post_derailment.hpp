#pragma once
// Wheel–track-structure contact after derailment (paper §3.3, MODEL.md §5).
// The solver calls this instead of WheelRailContact once a wheel's d_y has
// passed u_F or u_G. Same kinematics and force conventions as wheel_rail.hpp
// (per-wheel field-positive frame, forces on the wheel at R, moments about R).
#include "contact/profile.hpp"
#include "contact/wheel_rail.hpp"

namespace quakerail::contact {

/// Cross-section of the track structure a derailed wheel can land on or hit.
struct TrackStructureSection {
  double slab_height = -0.2;      ///< m, slab top relative to rail top (z)
  double rail_height = 0.174;     ///< m, JIS 60 kg
  double rail_head_width = 0.065; ///< m, JIS 60 kg
  double stiffness = 5e8;         ///< N/m, penalty stiffness (assumed, MODEL.md §5)
  double restitution = 0.3;       ///< coefficient of restitution (assumed)
  double friction = 0.3;          ///< Coulomb friction in the contact plane
  double effective_mass = 1000.0; ///< kg, mass used to turn restitution into damping (≈ half a wheelset)
};

class PostDerailmentContact {
 public:
  /// `wheel` in the frame of profile.hpp; `gauge` places the wheel on its rail.
  PostDerailmentContact(const Profile& wheel, const TrackGauge& gauge, const TrackStructureSection& section);
  /// Forces on a derailed wheel (slab top, top and sides of its own rail). No allocation.
  /// Fills `in_contact`, forces and moments, `vertical_approach` (largest vertical
  /// interpenetration, m, negative when clear), rail_lateral_force / rail_vertical_force.
  void evaluate(const WheelRailKinematics& k, WheelRailForces& out) const;
  const TrackStructureSection& section() const;
};

}  // namespace quakerail::contact
