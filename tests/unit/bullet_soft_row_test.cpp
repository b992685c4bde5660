// The stiffness/damping → Bullet row mapping (bullet/soft_row.hpp), through
// Bullet's own solver: a mass hanging on one row settles at δ = m·g/k and
// oscillates at sqrt(k/m).
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <cmath>

#include "bullet/soft_row.hpp"

namespace {

using quakerail::bullet::kSoftRowConstraintType;
using quakerail::bullet::soft_row;
using quakerail::bullet::SoftRow;
using quakerail::bullet::SoftRowSolver;

constexpr double kG = 9.81;

/// A linear spring–dashpot along z between a body and the world, as one row.
class SpringRow : public btTypedConstraint {
 public:
  SpringRow(btRigidBody& body, double k, double c, double dt, bool soft_rows)
      : btTypedConstraint(D6_CONSTRAINT_TYPE, body), k_(k), c_(c), dt_(dt), soft_(soft_rows) {
    if (soft_) setUserConstraintType(kSoftRowConstraintType);
  }
  void getInfo1(btConstraintInfo1* info) override {
    info->m_numConstraintRows = 1;
    info->nub = 0;
  }
  void getInfo2(btConstraintInfo2* info) override {
    info->m_J1linearAxis[2] = 1;
    const double x = m_rbA.getCenterOfMassPosition().z(), u = m_rbA.getLinearVelocity().z();
    if (soft_) {
      const SoftRow r = soft_row(-k_ * x - c_ * u, k_, c_, u, dt_);
      info->cfm[0] = r.compliance;
      info->m_constraintError[0] = r.target_velocity;
    } else {
      // The textbook (ODE) mapping written straight into a Bullet joint row.
      info->cfm[0] = 1.0 / (dt_ * k_ + c_);
      info->m_constraintError[0] = dt_ * k_ / (dt_ * k_ + c_) * info->fps * -x;
    }
  }
  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0; }

 private:
  double k_, c_, dt_;
  bool soft_;
};

struct Response {
  double final_position = 0.0;  ///< m
  double frequency = 0.0;       ///< Hz, from upward crossings of the static position
};

Response hang(double mass, double k, double c, double dt, double duration, bool soft_rows, int iterations = 10) {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  SoftRowSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
  world.setGravity(btVector3(0, 0, -kG));
  world.getSolverInfo().m_numIterations = iterations;
  btEmptyShape shape;
  btRigidBody body(mass, nullptr, &shape, btVector3(1, 1, 1));
  body.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&body, 0, 0);
  SpringRow row(body, k, c, dt, soft_rows);
  world.addConstraint(&row, true);
  const double rest = -mass * kG / k;
  double previous = rest, first = -1, last = -1;
  int crossings = 0;
  const long steps = std::lround(duration / dt);
  for (long n = 1; n <= steps; ++n) {
    world.stepSimulation(dt, 0);
    const double z = body.getCenterOfMassPosition().z();
    if (previous < rest && z >= rest) {
      const double t = (n - 1 + (rest - previous) / (z - previous)) * dt;
      if (first < 0) first = t;
      last = t;
      ++crossings;
    }
    previous = z;
  }
  world.removeConstraint(&row);
  world.removeRigidBody(&body);
  Response r;
  r.final_position = previous;
  r.frequency = crossings > 1 ? (crossings - 1) / (last - first) : 0.0;
  return r;
}

TEST(BulletSoftRow, MappingFormulas) {
  const double k = 2e6, c = 3e3, dt = 1e-4, F = 500.0, u = 0.2;
  const SoftRow r = soft_row(F, k, c, u, dt);
  ASSERT_TRUE(r.active);
  EXPECT_DOUBLE_EQ(r.compliance, 1.0 / (dt * (k * dt + c)));
  EXPECT_DOUBLE_EQ(r.target_velocity, (F + c * u) / (k * dt + c));
  EXPECT_DOUBLE_EQ(r.erp, k * dt / (k * dt + c));
  EXPECT_FALSE(soft_row(F, 0.0, 0.0, u, dt).active);
  EXPECT_FALSE(soft_row(F, -1.0, -1.0, u, dt).active);  // negative tangents are not rows
}

TEST(BulletSoftRow, SettlesAtStaticDeflection) {
  // Wheelset-like mass on a contact-like stiffness, damped to settle: Bullet's
  // joint cfm would be ≈ 1/(dt²·k/m) ≫ 1 here.
  for (const double k : {1e6, 1e8, 1e9}) {
    const double m = 1000.0, dt = 1e-4, c = 2 * 0.3 * std::sqrt(k * m);
    const Response r = hang(m, k, c, dt, 1.0, true);
    const double expected = -m * kG / k;
    EXPECT_NEAR(r.final_position, expected, 0.01 * std::abs(expected)) << "k = " << k;
  }
}

TEST(BulletSoftRow, OscillatesAtNaturalFrequency) {
  for (const double k : {1e6, 1e7}) {
    const double m = 1000.0, dt = 1e-4;
    const Response r = hang(m, k, 0.0, dt, 2.0, true);
    const double expected = std::sqrt(k / m) / (2 * M_PI);
    EXPECT_NEAR(r.frequency, expected, 0.01 * expected) << "k = " << k;
  }
}

TEST(BulletSoftRow, ConvergesWithManyIterations) {
  // Bullet's joint-row form over-relaxes (ω = 1 + cfm) and diverges for such
  // soft rows; the soft-row form must not depend on the iteration count.
  const double m = 1000.0, k = 1e9, dt = 1e-4, c = 2 * 0.3 * std::sqrt(k * m);
  const Response few = hang(m, k, c, dt, 0.2, true, 1), many = hang(m, k, c, dt, 0.2, true, 100);
  EXPECT_TRUE(std::isfinite(many.final_position));
  EXPECT_NEAR(many.final_position, few.final_position, 1e-9);
}

TEST(BulletSoftRow, TextbookMappingIsOffByOrdersOfMagnitude) {
  // The reason the mapping lives in one tested place: ERP/CFM as ODE defines
  // them, put into a Bullet joint row, hold the mass dt/m times too stiff.
  const double m = 1000.0, k = 1e6, dt = 1e-3, c = 2 * 0.3 * std::sqrt(k * m);
  const Response r = hang(m, k, c, dt, 1.0, false);
  const double expected = -m * kG / k;
  EXPECT_LT(std::abs(r.final_position), 1e-3 * std::abs(expected));
}

}  // namespace

namespace {

TEST(BulletSoftRow, RowsAreImplicitOnlyNearTheStabilityLimit) {
  using quakerail::bullet::implicitness;
  const double dt = 1e-4, a = 1.0 / 1000.0;
  // A wheel's Hertz contact on a wheelset: ω·dt ≈ 0.12, far from the limit.
  EXPECT_EQ(implicitness(1.5e9, 0.0, dt, a), 0.0);
  // ω·dt = 2 (explicit limit): s = 4 → θ = 3/4; much stiffer → backward Euler.
  EXPECT_NEAR(implicitness(4.0 / (dt * dt * a), 0.0, dt, a), 0.75, 1e-12);
  EXPECT_GT(implicitness(1e16, 0.0, dt, a), 0.999);
  EXPECT_EQ(implicitness(-1.0, -1.0, dt, a), 0.0);
}

}  // namespace
