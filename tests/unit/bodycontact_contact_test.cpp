// Car body – structure contact (docs/model-bodycontact.md; docs/model.md §5b
// "Car body – railway structure contact"): Γ built from a wall mesh and
// clipped to L1–L2, FCL closest points, F_C(δ_C) from the table, damping,
// energy of a bounce, BVH refit and the generalised forces.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "bodycontact/body_contact.hpp"
#include "geometry/triangle_mesh.hpp"

#include "allocation_counter.hpp"

namespace {

using namespace quakerail;
using bodycontact::ContactSurface;
using bodycontact::PairResult;
using bodycontact::Surface;
using bodycontact::SurfaceDefinition;
using bodycontact::SurfaceQuery;
using bodycontact::WallSide;

/// A right wall: a vertical slab x ∈ [−L/2, L/2], inner face at y = −face_y, thickness 0.2 m,
/// from z = −0.2 to z = top, closed, outward normals; `cells` squares per side along x.
geometry::TriangleMesh right_wall(double length = 50.0, double face_y = 2.1, double top = 2.4, int cells = 4) {
  geometry::TriangleMesh m;
  const double y0 = -face_y, y1 = -face_y - 0.2, z0 = -0.2, z1 = top;
  auto quad = [&](Eigen::Vector3d a, Eigen::Vector3d b, Eigen::Vector3d c, Eigen::Vector3d d) {
    const int i = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {a, b, c, d});
    m.triangles.emplace_back(i, i + 1, i + 2);
    m.triangles.emplace_back(i, i + 2, i + 3);
  };
  for (int k = 0; k < cells; ++k) {
    const double xa = -length / 2 + length * k / cells, xb = -length / 2 + length * (k + 1) / cells;
    quad({xa, y0, z0}, {xa, y0, z1}, {xb, y0, z1}, {xb, y0, z0});  // inner face, normal +y
    quad({xa, y1, z0}, {xb, y1, z0}, {xb, y1, z1}, {xa, y1, z1});  // outer face, normal −y
    quad({xa, y0, z1}, {xb, y0, z1}, {xb, y1, z1}, {xa, y1, z1});  // top
  }
  m.source = "generated wall";
  return m;
}

Surface make_surface(double lower = 0.0, double upper = 2.4) {
  SurfaceDefinition d;
  d.side = WallSide::Right;
  d.lower = lower;
  d.upper = upper;
  return Surface{"right-wall", ContactSurface(right_wall(), d), "", 0.0, {}, bodycontact::default_contact_law()};
}

/// The default censor-point table as documented (docs/model-bodycontact.md,
/// "Defaults"), typed in: linear from (0, 0) through its points, the last
/// segment's slope (5 MN/m) beyond.
double documented_table(double delta) {
  const double d[] = {0.0, 0.02, 0.05, 0.10, 0.20}, f[] = {0.0, 20e3, 80e3, 250e3, 750e3};
  int i = 1;
  while (i < 4 && delta > d[i]) ++i;
  return f[i - 1] + (f[i] - f[i - 1]) / (d[i] - d[i - 1]) * (delta - d[i - 1]);
}

TEST(BodyContactSurface, FaceSelectionAndClipping) {
  const Surface s = make_surface(0.5, 2.0);
  EXPECT_NEAR(s.geometry.faces_bottom(), -0.2, 1e-12);
  EXPECT_NEAR(s.geometry.faces_top(), 2.4, 1e-12);
  for (const Eigen::Vector3d& v : s.geometry.vertices()) {
    EXPECT_NEAR(v.y(), -2.1, 1e-12);  // inner face only
    EXPECT_GE(v.z(), 0.5 - 1e-12);
    EXPECT_LE(v.z(), 2.0 + 1e-12);
  }
}

TEST(BodyContactSurface, StaticPressReturnsTheTableExactly) {
  const Surface s = make_surface();
  SurfaceQuery query;
  const Eigen::Vector3d at_rest(0.0, 0.0, 0.0);  // no normal velocity, no sliding: no damping, no friction
  for (double delta : {1e-4, 0.01, 0.02, 0.035, 0.05, 0.08, 0.1, 0.15, 0.2, 0.3}) {
    PairResult r;
    evaluate_pair(s, Eigen::Vector3d(3.3, -2.1 - delta, 1.712), at_rest, query, r);
    ASSERT_TRUE(r.inside) << delta;
    ASSERT_TRUE(r.in_contact) << delta;
    EXPECT_NEAR(r.delta, delta, 1e-12);
    EXPECT_NEAR(r.normal_force, documented_table(delta), 1e-9 * documented_table(delta)) << delta;
    EXPECT_NEAR(r.force_on_body.y(), r.normal_force, 1e-9);  // pushes the body back towards the track (+y)
    EXPECT_DOUBLE_EQ(r.friction_force, 0.0);
  }
  // The table's own points, and its slope beyond the last (5 MN/m).
  EXPECT_NEAR(documented_table(0.3), 1250e3, 1e-6);
  PairResult r;
  evaluate_pair(s, Eigen::Vector3d(0.0, -2.15, 1.712), at_rest, query, r);
  EXPECT_NEAR(r.normal_force, 80e3, 1e-6);
  evaluate_pair(s, Eigen::Vector3d(0.0, -2.20, 1.712), at_rest, query, r);
  EXPECT_NEAR(r.normal_force, 250e3, 1e-5);
  // Free side: a gap, no force.
  evaluate_pair(s, Eigen::Vector3d(0.0, -1.69, 1.712), at_rest, query, r);
  EXPECT_TRUE(r.inside);
  EXPECT_FALSE(r.in_contact);
  EXPECT_NEAR(r.delta, -0.41, 1e-12);
  EXPECT_DOUBLE_EQ(r.normal_force, 0.0);
}

TEST(BodyContactSurface, PointOutsideL1L2NeverContacts) {
  const Surface s = make_surface(0.8, 2.0);
  SurfaceQuery query;
  for (double z : {-0.5, 0.0, 0.5, 0.79, 2.01, 2.3, 3.0})
    for (double delta : {0.01, 0.05, 0.15}) {
      PairResult r;
      evaluate_pair(s, Eigen::Vector3d(1.0, -2.1 - delta, z), Eigen::Vector3d(83.3, -1.0, 0.0), query, r);
      EXPECT_FALSE(r.inside) << "z = " << z;
      EXPECT_FALSE(r.in_contact) << "z = " << z;
      EXPECT_EQ(r.normal_force, 0.0);
    }
  for (double z : {0.81, 1.5, 1.99}) {
    PairResult r;
    evaluate_pair(s, Eigen::Vector3d(1.0, -2.15, z), Eigen::Vector3d::Zero(), query, r);
    EXPECT_TRUE(r.in_contact) << "z = " << z;
  }
  // Beyond the mesh's ends along the rail (no repeat): outside Γ too.
  PairResult r;
  evaluate_pair(s, Eigen::Vector3d(26.0, -2.15, 1.5), Eigen::Vector3d::Zero(), query, r);
  EXPECT_FALSE(r.in_contact);
}

TEST(BodyContactSurface, RepeatAndIrregularity) {
  Surface s = make_surface();
  s.repeat = 50.0;
  s.irregularities.push_back({0.0, 0.005, 0.0, 50.0});  // leans in at 1/200 over 50 m, then held
  SurfaceQuery query;
  PairResult r;
  evaluate_pair(s, Eigen::Vector3d(20.0, -1.69, 1.7), Eigen::Vector3d(100.0, 0, 0), query, r);
  EXPECT_NEAR(r.delta, -0.41 + 0.1, 1e-12);
  EXPECT_NEAR(r.delta_rate, 0.005 * 100.0, 1e-12);  // the wall comes towards C as it runs along
  evaluate_pair(s, Eigen::Vector3d(1020.0, -1.69, 1.7), Eigen::Vector3d(100.0, 0, 0), query, r);
  EXPECT_TRUE(r.inside);  // repeated deck segments
  EXPECT_NEAR(r.delta, -0.41 + 0.25, 1e-12);
  EXPECT_NEAR(r.delta_rate, 0.0, 1e-12);
}

// A query allocates nothing: the probe is a one-point mesh, so FCL's
// mesh–mesh distance has no bounding volume to fit to it per query (a sphere
// probe made FCL allocate twice per query through Sphere::getBoundVertices).
// The far wall is not looked up: a point more than kReachDistance in front of
// Γ's bounds is out of reach; a point within it, or behind the wall however
// deep, is looked up (and a point 3 m through the wall still contacts).
TEST(BodyContactSurface, FarPointsAreOutOfReachButNeverPointsBehindTheWall) {
  const Surface s = make_surface();  // inner face at y = −2.1 m, from z = 0 to 2.4 m
  EXPECT_TRUE(s.geometry.out_of_reach({0.0, 1.69, 1.7}, bodycontact::kReachDistance));   // the left corner
  EXPECT_FALSE(s.geometry.out_of_reach({0.0, -1.5, 1.7}, bodycontact::kReachDistance));  // 0.6 m in front
  EXPECT_FALSE(s.geometry.out_of_reach({0.0, -5.1, 1.7}, bodycontact::kReachDistance));  // 3 m behind
  EXPECT_TRUE(s.geometry.out_of_reach({40.0, -1.9, 1.7}, bodycontact::kReachDistance));  // past the wall's end
  SurfaceQuery query;
  PairResult far, behind;
  evaluate_pair(s, {0.0, 1.69, 1.7}, {0, 0, 0}, query, far);
  EXPECT_FALSE(far.inside);
  EXPECT_NEAR(far.distance, 1.69 + 2.1, 1e-12);  // to the bounds: a lower bound of the distance to Γ
  evaluate_pair(s, {0.0, -5.1, 1.7}, {0, 0, 0}, query, behind);
  EXPECT_TRUE(behind.in_contact);
  EXPECT_NEAR(behind.delta, 3.0, 1e-9);
}

TEST(BodyContactSurface, QueryAllocatesNothing) {
  const Surface s = make_surface();
  SurfaceQuery query;
  PairResult r;
  evaluate_pair(s, Eigen::Vector3d(0.0, -2.15, 1.7), Eigen::Vector3d(80, -1, 0), query, r);  // warm up
  quakerail::testing::allocations = 0;
  quakerail::testing::count_allocations = true;
  for (int i = 0; i < 1000; ++i)
    evaluate_pair(s, Eigen::Vector3d(-20.0 + 0.04 * i, -2.05 - 1e-4 * i, 1.7), Eigen::Vector3d(80, -1, 0), query, r);
  quakerail::testing::count_allocations = false;
  EXPECT_EQ(quakerail::testing::allocations.load(), 0);
}

TEST(BodyContactSurface, RefitFollowsMovedVertices) {
  Surface s = make_surface();
  SurfaceQuery query;
  PairResult before, after;
  evaluate_pair(s, Eigen::Vector3d(2.0, -2.12, 1.7), Eigen::Vector3d::Zero(), query, before);
  std::vector<Eigen::Vector3d> moved = s.geometry.vertices();
  for (Eigen::Vector3d& v : moved) v.y() += 0.03;  // the wall deflects 30 mm towards the track
  s.geometry.update_vertices(moved);
  evaluate_pair(s, Eigen::Vector3d(2.0, -2.12, 1.7), Eigen::Vector3d::Zero(), query, after);
  EXPECT_NEAR(after.delta - before.delta, 0.03, 1e-12);
}

/// A rigid mass of half a car body thrown sideways at a rigid wall (one censor
/// point), integrated with velocity Verlet at a small step.
struct Bounce {
  double rebound_speed, kinetic_loss, damper_work;
};
Bounce bounce(double damping, double approach_speed) {
  Surface s = make_surface();
  s.law.damping = damping;
  s.law.friction = 0.0;
  const double mass = 18.6e3, dt = 1e-5;
  double y = -1.9, v = -approach_speed;
  SurfaceQuery query;
  PairResult r;
  auto force = [&](double y_, double v_) {
    evaluate_pair(s, Eigen::Vector3d(0.0, y_, 1.7), Eigen::Vector3d(0.0, v_, 0.0), query, r);
    return r;
  };
  Bounce b{};
  double f = force(y, v).force_on_body.y();
  for (int i = 0; i < 1000000 && !(y > -1.9 && v > 0); ++i) {
    const double v_half = v + 0.5 * dt * f / mass;
    y += dt * v_half;
    // Implicit in the damping term through one fixed-point pass on v.
    double v_new = v_half + 0.5 * dt * f / mass;
    for (int k = 0; k < 3; ++k) v_new = v_half + 0.5 * dt * force(y, v_new).force_on_body.y() / mass;
    const PairResult& now = force(y, v_new);
    const double f_new = now.force_on_body.y();
    // Work of the damping law: F_C minus the table, times dδ/dt, wherever δ > 0
    // (includes the phase where F_C is held at 0 rather than pulling).
    const double damper_power =
        now.inside && now.delta > 0 ? (now.normal_force - s.law.table_force(now.delta)) * now.delta_rate : 0;
    b.damper_work += damper_power * dt;
    f = f_new;
    v = v_new;
  }
  b.rebound_speed = v;
  b.kinetic_loss = 0.5 * mass * (approach_speed * approach_speed - v * v);
  return b;
}

// The structure's side of the blow (the reaction on its modes) is tested where
// the structure can respond: BodyContactFlexible.ContactOnAShellWallLoadsItsModesOppositely
// (virtual work) and BodyContactFlexibleRegression.StruckWallsYieldAwayFromTheTrack.
TEST(BodyContactForce, UndampedBounceIsElastic) {
  const Bounce b = bounce(0.0, 1.0);
  EXPECT_NEAR(b.rebound_speed, 1.0, 1e-4);
}

TEST(BodyContactForce, DampedBounceLosesExactlyTheDamperWork) {
  const Bounce b = bounce(40e3, 1.0);
  EXPECT_LT(b.rebound_speed, 1.0);
  EXPECT_GT(b.rebound_speed, 0.0);
  EXPECT_GT(b.damper_work, 0.0);
  EXPECT_NEAR(b.kinetic_loss, b.damper_work, 2e-3 * b.damper_work);
}

TEST(BodyContactForce, GeneralisedForcesAreTheTransposeOfTheKinematics) {
  // One car body (y, z, roll, pitch, yaw = DOF 0..4) and a censor point at its front-right corner.
  vehicle::TrainModel train;
  vehicle::Body body;
  body.kind = vehicle::BodyKind::CarBody;
  body.cg_height = 1.712;
  body.dof = {0, 1, 2, 3, 4};
  train.bodies.push_back(body);
  train.dof_count = 5;
  train.car_start = {0.0};
  train.speed = 0.0;
  bodycontact::BodyContactModel model;
  model.surfaces.push_back(make_surface());
  bodycontact::CensorPoint c;
  c.label = "C3";
  c.name = "car1.carbody.C3";
  c.body = 0;
  c.arm = Eigen::Vector3d(12.5, -1.69, 0.0);
  model.points.push_back(c);
  model.surfaces[0].law.friction = 0.3;
  bodycontact::BodyContactScratch scratch(model);
  Eigen::VectorXd x(5), v(5), q = Eigen::VectorXd::Zero(5);
  x << -0.50, -0.01, 0.002, 0.001, 0.004;  // pressed into the right wall
  v << -0.2, 0.05, 0.0, 0.0, 0.01;
  add_body_contact_forces(model, train, 0.0, x, v, scratch, q);
  const PairResult& pair = scratch.pairs[0];
  ASSERT_TRUE(pair.in_contact);
  EXPECT_GT(pair.friction_force, 0.0);
  // Virtual work: Q·δx = F·δu_C for every δx, with δu_C = δu + δθ × r.
  for (int i = 0; i < 5; ++i) {
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(5);
    dx[i] = 1.0;
    const Eigen::Vector3d du = Eigen::Vector3d(0, dx[0], dx[1]) + Eigen::Vector3d(dx[2], dx[3], dx[4]).cross(c.arm);
    EXPECT_NEAR(q.dot(dx), pair.force_on_body.dot(du), 1e-9 * pair.normal_force * 13) << i;
  }
  EXPECT_TRUE((scratch.reactions[0] + pair.force_on_body).isZero(1e-9));
  EXPECT_EQ(scratch.points[0].surface, 0);
  EXPECT_DOUBLE_EQ(scratch.points[0].force, pair.normal_force);
}

}  // namespace
