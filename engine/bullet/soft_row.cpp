#include "bullet/soft_row.hpp"

#include <BulletDynamics/Dynamics/btRigidBody.h>

namespace quakerail::bullet {

SoftRow soft_row(double force, double stiffness, double damping, double row_velocity, double time_step,
                 double theta) {
  SoftRow r;
  const double k = stiffness > 0.0 ? stiffness : 0.0, c = damping > 0.0 ? damping : 0.0;
  const double kc = k * time_step + c;
  if (!(kc > 0.0) || !(theta > 0.0)) return r;
  r.active = true;
  r.compliance = 1.0 / (theta * time_step * kc);
  r.target_velocity = (force + theta * c * row_velocity) / (theta * kc);
  r.erp = k * time_step / kc;
  return r;
}

double implicitness(double stiffness, double damping, double time_step, double inverse_mass) {
  const double k = stiffness > 0.0 ? stiffness : 0.0, c = damping > 0.0 ? damping : 0.0;
  const double s = time_step * (k * time_step + c) * inverse_mass;
  return s <= 1.0 ? 0.0 : 1.0 - 1.0 / s;
}

double effective_inverse_mass(const btSolverConstraint& row, const btRigidBody* a, const btRigidBody* b) {
  double s = 0.0;
  if (a) {
    s += a->getInvMass() * row.m_contactNormal1.dot(row.m_contactNormal1 * a->getLinearFactor());
    s += row.m_relpos1CrossNormal.dot(row.m_angularComponentA);
  }
  if (b) {
    s += b->getInvMass() * row.m_contactNormal2.dot(row.m_contactNormal2 * b->getLinearFactor());
    s += row.m_relpos2CrossNormal.dot(row.m_angularComponentB);
  }
  return s;
}

void SoftRowSolver::convertJoints(btTypedConstraint** constraints, int numConstraints,
                                  const btContactSolverInfo& info) {
  btSequentialImpulseConstraintSolver::convertJoints(constraints, numConstraints, info);
  for (int i = 0; i < m_tmpSolverNonContactConstraintPool.size(); ++i) {
    btSolverConstraint& row = m_tmpSolverNonContactConstraintPool[i];
    const auto* constraint = static_cast<const btTypedConstraint*>(row.m_originalContactPoint);
    if (!constraint || constraint->getUserConstraintType() != kSoftRowConstraintType) continue;
    if (row.m_jacDiagABInv == 0.0) continue;
    // Bullet left m_rhs = (e − J·v*)/A_setup and m_cfm = compliance (as set in getInfo2).
    const double error = row.m_rhs / row.m_jacDiagABInv;
    const double compliance = row.m_cfm;
    const double a = effective_inverse_mass(row, &constraint->getRigidBodyA(), &constraint->getRigidBodyB());
    const double d = 1.0 / (a + compliance);
    row.m_jacDiagABInv = d;
    row.m_rhs = error * d;
    row.m_cfm = compliance * d;
  }
}

}  // namespace quakerail::bullet
