#pragma once
// Physical stiffness and damping on a Bullet constraint row (the one place
// where they are mapped to Bullet's terms).
//
// A row with Jacobian J, row velocity u = J·v and effective inverse mass
// A = J·M⁻¹·Jᵀ should carry the force of a (linearised) law
//   F(t+dt) = F0 − k·(x(t+dt) − x(t)) − c·(u(t+dt) − u(t)),
// F0 the law's force at the start of the step, k ≥ 0 and c ≥ 0 its tangent
// stiffness and damping. With Bullet's semi-implicit step (v* = v + dt·M⁻¹·F_ext,
// v(t+dt) = v* + M⁻¹·Jᵀ·λ, x(t+dt) = x(t) + dt·v(t+dt)) and the impulse
// λ = dt·((1 − θ)·F(t) + θ·F(t+dt)):
//   λ·(A + 1/h) = e − J·v*,  h = θ·dt·(k·dt + c),  e = (F0 + θ·c·u(t))/(θ·(k·dt + c)).
// θ = 1 is backward Euler on the row (numerical damping ζ ≈ θ·ω·dt/2 of the
// row's own vibration); θ → 0 the explicit force.
// 1/h is the row's compliance, e its target velocity. For a linear spring
// (F0 = −k·x, θ = 1) this is ODE's ERP = dt·k/(dt·k + c) with CFM = 1/(dt·k + c)
// divided by dt (as Bullet's own soft contacts do).
//
// Bullet's solver gives joint rows D = 1/A and uses the row cfm as λ·cfm in
// the impulse update: its fixed point is λ·(1 + cfm) = (e − J·v*)/A, i.e. the
// compliance would be cfm/A... but that iteration is over-relaxation with
// ω = 1 + cfm and diverges for cfm > 1, which every wheel–rail row is
// (dt²·k·A ≈ 0.02). SoftRowSolver therefore turns the rows of soft-row
// constraints into the form Bullet uses for its soft contacts,
// D = 1/(A + compliance), cfm = compliance·D, which converges.
#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>

namespace quakerail::bullet {

struct SoftRow {
  bool active = false;         ///< false: no stiffness and no damping (apply F0 as a plain force)
  double compliance = 0.0;     ///< 1/h = 1/(dt·(k·dt + c)) (1/kg): goes into the row's cfm
  double target_velocity = 0;  ///< e (m/s): goes into the row's constraint error
  double erp = 0.0;            ///< dt·k/(dt·k + c), for information
};

/// The row for a law with force F0 (along J), tangent stiffness k and damping c
/// at row velocity u, for a step dt, implicit by θ (0 < θ ≤ 1; θ ≤ 0: no row).
SoftRow soft_row(double force, double stiffness, double damping, double row_velocity, double time_step,
                 double theta = 1.0);

/// How implicit a row must be: 0 (the explicit force) while the row is far
/// from the explicit stability limit — s = dt·(k·dt + c)·A ≤ 1, i.e. ω·dt ≤ 1
/// against the limit 2 — and 1 − 1/s beyond, tending to backward Euler for
/// rows much stiffer than the step. Every θ > 0 damps the row's own vibration
/// (ζ ≈ θ·ω·dt/2: at θ = 1 enough to change wheel impacts and derailment
/// times), so rows are no more implicit than stability needs.
double implicitness(double stiffness, double damping, double time_step, double inverse_mass);

/// J·M⁻¹·Jᵀ of a solver row as its impulses move the bodies (with the bodies'
/// linear and angular factors, which Bullet's row setup leaves out); a null
/// body (Bullet's fixed one) adds nothing.
double effective_inverse_mass(const btSolverConstraint& row, const btRigidBody* a, const btRigidBody* b);

/// Constraints whose rows carry SoftRow values set getUserConstraintType() to this.
inline constexpr int kSoftRowConstraintType = 0x5172;

/// Bullet's sequential-impulse solver with soft rows for the constraints of
/// type kSoftRowConstraintType: their info2.cfm holds the compliance 1/h.
class SoftRowSolver : public btSequentialImpulseConstraintSolver {
 protected:
  void convertJoints(btTypedConstraint** constraints, int numConstraints, const btContactSolverInfo& info) override;
};

}  // namespace quakerail::bullet
