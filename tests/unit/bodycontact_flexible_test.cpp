// Car body contact with a Γ on a flexible structure (docs/model-bodycontact.md,
// "Γ on a flexible structure"): Γ taken from the viaduct's own wall shells,
// moved by the structure's modes, and the contact force returned to the
// structure at the contact point.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "bodycontact/body_contact.hpp"
#include "allocation_counter.hpp"
#include "bodycontact/structure_attachment.hpp"
#include "scene/document.hpp"
#include "solver/model.hpp"
#include "simulation/simulation.hpp"
#include "structure/flexible_structure.hpp"

namespace {

namespace bc = quakerail::bodycontact;
const std::string kSource = QUAKERAIL_SOURCE_DIR;

// A 40 m viaduct whose wall shells (0.2 m thick, mid-surface at y = ±1.85 m)
// have their inner faces at ±1.75 m: 6 cm from the car body's sides.
quakerail::solver::Model walled_viaduct(const std::string& surfaces, const std::string& excitation = "",
                                        const std::string& duration = "0.1 s") {
  const std::string xml = "<?xml version=\"1.0\"?>\n<scene name=\"walls\">\n  <include file=\"" + kSource +
                          "/scenes/vehicles/shinkansen.xml\"/>\n" + R"(
  <train speed="36 km/h" start="20 m"><car/></train>
  <track/>
  <structure kind="modal" modes="40" damping="0.02">
    <viaduct blocks="1" spans-per-block="4" span="10 m" deck-width="3.7 m" column-spacing="2.4 m"
             slab-elements-across="6" wall-height="3 m" wall-elements-high="3"/>
)" + surfaces + R"(
  </structure>
)" + excitation + "  <solver duration=\"" + duration + "\" time-step=\"1e-4 s\"/>\n</scene>\n";
  return quakerail::solver::compile(quakerail::scene::read_scene_text(xml, "walls.xml"));
}

const char* kFrictionlessWalls = R"(
    <contact-surface name="left-wall" side="left" lower="0 m" upper="2.4 m"><contact-law friction="0"/></contact-surface>
    <contact-surface name="right-wall" side="right" lower="0 m" upper="2.4 m"><contact-law friction="0"/></contact-surface>
)";

int car_body_lateral(const quakerail::solver::Model& m) {
  for (const auto& b : m.train.bodies)
    if (b.kind == quakerail::vehicle::BodyKind::CarBody) return b.dof[quakerail::vehicle::kLateral];
  return -1;
}

TEST(BodyContactFlexible, ShellFacesLookAtTheTrackAtHalfTheThickness) {
  const auto model = walled_viaduct(kFrictionlessWalls);
  ASSERT_TRUE(model.body_contact);
  ASSERT_EQ(model.body_contact->surfaces.size(), 2u);
  for (const bc::Surface& s : model.body_contact->surfaces) {
    ASSERT_TRUE(s.attachment) << s.name;
    const double side = s.geometry.definition().side == bc::WallSide::Left ? 1.0 : -1.0;
    for (const Eigen::Vector3d& v : s.geometry.vertices()) EXPECT_NEAR(v.y(), side * 1.75, 1e-9) << s.name;
    for (size_t t = 0; t < s.geometry.triangles().size(); ++t)
      EXPECT_NEAR(s.geometry.triangle_normal(static_cast<int>(t)).y(), -side, 1e-12);
    EXPECT_NEAR(s.geometry.x_min(), 0.0, 1e-9);
    EXPECT_NEAR(s.geometry.x_max(), 40.0, 1e-9);
    EXPECT_EQ(s.attachment->mode_count(), 40);
    // Every Γ vertex follows nodes with weights summing to one (a partition of unity).
    for (size_t v = 0; v + 1 < s.attachment->offsets.size(); ++v) {
      double sum = 0.0;
      for (int k = s.attachment->offsets[v]; k < s.attachment->offsets[v + 1]; ++k) sum += s.attachment->weights[k];
      EXPECT_NEAR(sum, 1.0, 1e-12);
    }
  }
}

// A censor point pressed into the deforming right wall: the force law holds at
// rest, the reaction on the modes is the transpose of how the modes move Γ
// (virtual work), and the wall's static response to it moves the wall away
// from the track, opening the contact.
TEST(BodyContactFlexible, ContactOnAShellWallLoadsItsModesOppositely) {
  const auto model = walled_viaduct(kFrictionlessWalls);
  const int modes = model.structure->mode_count();
  const int train_dofs = model.train.dof_count;
  ASSERT_EQ(model.dof_count(), train_dofs + modes);
  bc::BodyContactScratch scratch(*model.body_contact);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.dof_count()), v = x, Q = x;
  const double penetration = 0.03;  // 6 cm clearance, the body 9 cm to the right
  x[car_body_lateral(model)] = -(0.06 + penetration);
  bc::add_body_contact_forces(*model.body_contact, model.train, 0.0, x, v, scratch, Q);

  const size_t surfaces = model.body_contact->surfaces.size();
  int pressed = 0;
  for (size_t p = 0; p < model.body_contact->points.size(); ++p) {
    const bc::PairResult& pair = scratch.pairs[p * surfaces + 1];
    const bc::PairResult& other = scratch.pairs[p * surfaces + 0];
    EXPECT_FALSE(other.in_contact);
    if (!pair.in_contact) continue;
    ++pressed;
    EXPECT_NEAR(pair.delta, penetration, 1e-12);
    // The default table at 3 cm (docs/model-bodycontact.md): 20 kN at 2 cm,
    // 80 kN at 5 cm, linear between: 40 kN.
    EXPECT_NEAR(pair.normal_force, 40e3, 1e-9 * 40e3);
  }
  EXPECT_EQ(pressed, 2);  // C3 and C4, the right corners

  const Eigen::VectorXd modal_force = Q.tail(modes);
  ASSERT_GT(modal_force.norm(), 0.0);
  // Virtual work, checked against δ_C itself: the force on the wall is −F_n·n
  // and δ_C = (wall − C)·n, so Q_k = −Σ_points F_n·∂δ_C/∂q_k (by differences).
  const double h = 1e-6;
  for (int k = 0; k < modes; k += 7) {
    double dwork = 0.0;
    for (double sign : {+1.0, -1.0}) {
      Eigen::VectorXd xs = x;
      xs[train_dofs + k] += sign * h;
      bc::BodyContactScratch s2(*model.body_contact);
      Eigen::VectorXd Q2 = Eigen::VectorXd::Zero(model.dof_count());
      bc::add_body_contact_forces(*model.body_contact, model.train, 0.0, xs, v, s2, Q2);
      for (size_t p = 0; p < model.body_contact->points.size(); ++p) {
        const double fn = scratch.pairs[p * surfaces + 1].normal_force;
        dwork += sign * fn * s2.pairs[p * surfaces + 1].delta / (2 * h);
      }
    }
    EXPECT_NEAR(modal_force[k], -dwork, 1e-6 * modal_force.norm() + 1e-9) << "mode " << k;
  }

  // The structure's static response to the reaction, q = Q/ω², moves the wall
  // away from the track where it is pushed: the contact opens.
  const auto& basis = model.structure->basis;
  Eigen::VectorXd q_static(modes);
  for (int k = 0; k < modes; ++k) q_static[k] = modal_force[k] / basis.eigenvalues[k];
  Eigen::VectorXd xq = x;
  xq.tail(modes) = q_static;
  bc::BodyContactScratch s3(*model.body_contact);
  Eigen::VectorXd Q3 = Eigen::VectorXd::Zero(model.dof_count());
  bc::add_body_contact_forces(*model.body_contact, model.train, 0.0, xq, v, s3, Q3);
  for (size_t p = 0; p < model.body_contact->points.size(); ++p) {
    const bc::PairResult& before = scratch.pairs[p * surfaces + 1];
    if (!before.in_contact) continue;
    const bc::PairResult& after = s3.pairs[p * surfaces + 1];
    EXPECT_LT(after.delta, before.delta - 1e-6) << "the wall yields under the car body";
    // The wall point moved outwards (−y for the right wall) by the same amount.
    EXPECT_LT(after.contact_point.y(), before.contact_point.y());
    EXPECT_NEAR(before.contact_point.y() - after.contact_point.y(), before.delta - after.delta, 1e-7);
  }
}

// The wall's velocity enters δ̇_C: a wall moving towards a resting censor
// point closes the contact at that speed (the damper sees it).
TEST(BodyContactFlexible, WallVelocityEntersThePenetrationRate) {
  const auto model = walled_viaduct(kFrictionlessWalls);
  const int modes = model.structure->mode_count();
  bc::BodyContactScratch scratch(*model.body_contact);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.dof_count()), v = x, Q = x;
  x[car_body_lateral(model)] = -0.08;
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(modes);
  qdot[0] = 1.0;
  v.tail(modes) = qdot;
  bc::add_body_contact_forces(*model.body_contact, model.train, 0.0, x, v, scratch, Q);
  const size_t surfaces = model.body_contact->surfaces.size();
  const bc::Surface& right = model.body_contact->surfaces[1];
  for (size_t p = 0; p < model.body_contact->points.size(); ++p) {
    const bc::PairResult& pair = scratch.pairs[p * surfaces + 1];
    if (!pair.in_contact) continue;
    // u̇_Γ at the contact point from the same interpolation, along the normal (+y).
    const Eigen::Vector3i& t = right.geometry.triangles()[pair.triangle];
    double wall_rate_y = 0.0;
    for (int k = 0; k < 3; ++k) wall_rate_y += pair.weights[k] * right.attachment->vertex_displacement(t[k], qdot).y();
    EXPECT_NEAR(pair.delta_rate, wall_rate_y, 1e-12);
  }
}

// The search on Γ at rest (C moved back by the wall's displacement) against
// the nearest point of Γ actually moved and its BVH refitted: a wall moved by
// all its modes together by up to 2 cm, the car body pressed into it.
TEST(BodyContactFlexible, SearchAtRestFindsTheMovedWall) {
  const auto model = walled_viaduct(kFrictionlessWalls);
  const int modes = model.structure->mode_count();
  const bc::Surface& right = model.body_contact->surfaces[1];
  const bc::StructureAttachment& attachment = *right.attachment;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.dof_count()), v = x, Q = x;
  // All the modes mixed (sideways, along and up the wall), scaled to move Γ by up to 2 cm.
  Eigen::VectorXd mix(modes);
  for (int k = 0; k < modes; ++k) mix[k] = std::sin(1.0 + 2.0 * k) / (1.0 + 0.1 * k);
  const double largest = (attachment.translations * mix).cwiseAbs().maxCoeff();
  const Eigen::VectorXd q = mix * (0.02 / largest);
  x.tail(modes) = q;
  // Γ moved for real.
  bc::ContactSurface moved = right.geometry.clone();
  std::vector<Eigen::Vector3d> vertices = right.geometry.vertices();
  for (size_t i = 0; i < vertices.size(); ++i) vertices[i] += attachment.vertex_displacement(static_cast<int>(i), q);
  moved.update_vertices(vertices);
  bc::SurfaceQuery query;
  const size_t surfaces = model.body_contact->surfaces.size();
  double worst = 0.0;
  int contacts = 0;
  for (double lateral : {-0.04, -0.06, -0.08, -0.10}) {
    x[car_body_lateral(model)] = lateral;
    bc::BodyContactScratch scratch(*model.body_contact);
    Q.setZero();
    bc::add_body_contact_forces(*model.body_contact, model.train, 0.0, x, v, scratch, Q);
    for (size_t p = 0; p < model.body_contact->points.size(); ++p) {
      const bc::PairResult& pair = scratch.pairs[p * surfaces + 1];
      Eigen::Vector3d at, rate;
      bc::censor_point_motion(model.body_contact->points[p], model.train, 0.0, x, v, &at, &rate);
      if (right.geometry.out_of_reach(at, bc::kReachDistance)) {  // the left corners: not looked up
        EXPECT_FALSE(pair.in_contact);
        continue;
      }
      bc::SurfacePoint sp;
      moved.closest_point(at, query, sp);
      if (!sp.found || !sp.projects_inside) continue;
      const double delta = (sp.point - at).dot(sp.normal);
      if (delta > 0.0) ++contacts;
      EXPECT_EQ(pair.in_contact, delta > 0.0) << lateral;
      worst = std::max(worst, std::abs(pair.delta - delta));
    }
  }
  std::printf("[walls] search at rest against the moved Γ: worst |Δδ_C| %.3g m\n", worst);
  EXPECT_GT(contacts, 2);
  // The moved faces stay flat (linear interpolation), and δ_C is C's distance
  // to the moved face's plane: exact whenever the search lands on the face the
  // moved Γ's nearest point is on; here it always does.
  EXPECT_LT(worst, 1e-12);
}

// A wall given as a mesh is bound to the nearest shell faces: a mesh that is
// exactly the shells' inner faces moves and loads the structure exactly as Γ
// taken from the shells themselves.
TEST(BodyContactFlexible, MeshBoundToTheShellsActsAsTheShellFaces) {
  const std::string obj = (std::filesystem::temp_directory_path() / "quakerail-right-wall.obj").string();
  {
    // The right wall's inner face: 16 × 3 quads of 2.5 m × 1 m at y = −1.75 m,
    // from the deck axis (0.6 m below rail top) to the wall top, facing +y.
    std::ofstream out(obj);
    for (int i = 0; i <= 16; ++i)
      for (int k = 0; k <= 3; ++k) out << "v " << 2.5 * i << " -1.75 " << -0.6 + k << "\n";
    auto id = [](int i, int k) { return 1 + i * 4 + k; };
    for (int i = 0; i < 16; ++i)
      for (int k = 0; k < 3; ++k)
        out << "f " << id(i, k) << " " << id(i, k + 1) << " " << id(i + 1, k + 1) << " " << id(i + 1, k) << "\n";
  }
  const auto from_shells = walled_viaduct(R"(
    <contact-surface name="right-wall" side="right" lower="0 m" upper="2.4 m"><contact-law friction="0"/></contact-surface>)");
  const auto from_mesh = walled_viaduct(R"(
    <contact-surface name="right-wall" side="right" lower="0 m" upper="2.4 m" mesh=")" + obj +
                                        R"("><contact-law friction="0"/></contact-surface>)");
  std::filesystem::remove(obj);
  const int modes = from_shells.structure->mode_count();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(from_shells.dof_count()), v = x;
  x[car_body_lateral(from_shells)] = -0.09;
  for (int k = 0; k < modes; ++k) x[from_shells.train.dof_count + k] = 1e-4 * std::sin(1.0 + k);  // a deformed wall
  Eigen::VectorXd Q1 = Eigen::VectorXd::Zero(x.size()), Q2 = Q1;
  bc::BodyContactScratch s1(*from_shells.body_contact), s2(*from_mesh.body_contact);
  bc::add_body_contact_forces(*from_shells.body_contact, from_shells.train, 0.0, x, v, s1, Q1);
  bc::add_body_contact_forces(*from_mesh.body_contact, from_mesh.train, 0.0, x, v, s2, Q2);
  int contacts = 0;
  for (size_t p = 0; p < s1.pairs.size(); ++p) {
    EXPECT_EQ(s1.pairs[p].in_contact, s2.pairs[p].in_contact);
    contacts += s1.pairs[p].in_contact;
    EXPECT_NEAR(s1.pairs[p].delta, s2.pairs[p].delta, 1e-12);
  }
  EXPECT_EQ(contacts, 2);
  EXPECT_GT(Q1.tail(modes).norm(), 0.0);
  // The binding goes through FCL's nearest points (exact to about 1e-9 m on
  // these faces), hence not to round-off.
  EXPECT_LT((Q1 - Q2).norm(), 1e-7 * Q1.norm());
}

// The time loop with the car body in contact with the deforming walls (the
// walls 6 cm away, a 1 Hz sine swaying the body into them) allocates nothing:
// the run goes on until a censor point touches the right wall, and the steps
// measured are the next 0.02 s, which begin in that contact.
TEST(BodyContactFlexible, StepsInContactWithTheWallsDoNotAllocate) {
  const auto model = walled_viaduct(R"(
    <contact-surface name="left-wall" side="left" lower="0 m" upper="2.4 m"/>
    <contact-surface name="right-wall" side="right" lower="0 m" upper="2.4 m"/>)",
                                    R"(  <excitation><lateral><sine frequency="1 Hz" amplitude="2 m/s^2" waves="2"/></lateral></excitation>
)", "1.5 s");
  quakerail::solver::Simulation simulation(model);
  const auto& records = simulation.body_contact_monitor().records();
  auto touching = [&] {
    for (const auto& r : records)
      if (r.in_contact && r.surface == 1) return true;
    return false;
  };
  double t = 0.3;
  while (!touching() && t < 1.5) {
    ASSERT_EQ(simulation.run({}, t).status, quakerail::solver::RunStatus::Completed);
    t += 1e-3;
  }
  ASSERT_TRUE(touching()) << "no censor point reached the right wall by 1.5 s";
  const long allocations = quakerail::testing::allocations_during([&] { simulation.run({}, t + 0.02); });
  EXPECT_EQ(allocations, 0);
}

}  // namespace
