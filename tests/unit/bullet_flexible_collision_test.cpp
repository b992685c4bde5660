// The Bullet engine's mesh collisions on a flexible structure
// (<structure kind="modal">, bullet-collisions="meshes"): the contact
// surfaces are Bullet meshes that follow the modes, and the blows' impulses
// load the modes through Γ's binding to the FE nodes (bullet/deforming_meshes.hpp).
#include <gtest/gtest.h>

#include <LinearMath/btAlignedAllocator.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "bodycontact/body_contact.hpp"
#include "bodycontact/structure_attachment.hpp"
#include "bullet/bullet_engine.hpp"
#include "bullet/collision_meshes.hpp"
#include "bullet/deforming_meshes.hpp"
#include "scene/document.hpp"
#include "solver/model.hpp"
#include "simulation/simulation.hpp"
#include "structure/flexible_structure.hpp"
#include "structure/modal_integration.hpp"
#include "support/validation_record.hpp"

namespace qs = quakerail::solver;
namespace bc = quakerail::bodycontact;

namespace {

const std::string kSource = QUAKERAIL_SOURCE_DIR;

/// One car at 10 m/s on a 40 m viaduct whose right wall shell (0.2 m thick)
/// has its inner face at y = −1.75 m, 6 cm from the car body's side at its
/// widest (1.0 m above rail). Γ is the band 0.9…1.3 m of that face: the hull's
/// widest line meets it, the censor points (at CG height, 1.71 m) never do, so
/// only the mesh collision can stop the car body. A lateral ground pulse moves
/// the structure, so that the meshes have modes to follow.
std::string wall_scene(const std::string& collisions, const std::string& duration) {
  return R"(<?xml version="1.0"?>
<scene name="flexible-wall">
  <include file=")" + kSource + R"(/scenes/vehicles/shinkansen.xml"/>
  <train speed="36 km/h" start="20 m"><car/></train>
  <track/>
  <structure kind="modal" modes="40" damping="0.02">
    <viaduct blocks="1" spans-per-block="4" span="10 m" deck-width="3.7 m" column-spacing="2.4 m"
             slab-elements-across="6" wall-height="3 m" wall-elements-high="3"/>
    <contact-surface name="right-wall" side="right" lower="0.9 m" upper="1.3 m"/>
  </structure>
  <excitation><lateral><sine frequency="5 Hz" amplitude="2 m/s^2" waves="1"/></lateral></excitation>
  <solver method="bullet" bullet-collisions=")" + collisions + R"(" duration=")" + duration + R"(" time-step="1e-4 s"/>
  <output rate="1000 Hz"/>
</scene>
)";
}

qs::Model wall_model(const std::string& collisions, const std::string& duration = "0.3 s") {
  return qs::compile(quakerail::scene::read_scene_text(wall_scene(collisions, duration), "flexible-wall.xml"));
}

int car_body(const qs::Model& model) {
  for (size_t b = 0; b < model.train.bodies.size(); ++b)
    if (model.train.bodies[b].kind == quakerail::vehicle::BodyKind::CarBody) return static_cast<int>(b);
  return -1;
}

constexpr double kPush = -1.5;  // m/s: the car body's initial lateral velocity, towards the right wall

qs::State initial_state(const qs::Model& model) {
  qs::State s;
  const int n = model.dof_count();
  s.position = Eigen::VectorXd::Zero(n);
  s.velocity = Eigen::VectorXd::Zero(n);
  s.acceleration = Eigen::VectorXd::Zero(n);
  s.element_history.assign(model.train.history_count, 0.0);
  s.wheels.assign(model.train.wheels.size(), qs::WheelState{});
  s.springs.assign(model.structure->springs.size(), quakerail::structure::HysteresisState{});
  s.velocity[model.train.bodies[car_body(model)].dof[quakerail::vehicle::kLateral]] = kPush;
  return s;
}

struct WallRun {
  double min_lateral = 0.0;  // m, car body CG
  double first_collision = -1.0;
  int collision_events = 0;
  double wall_outwards = 0.0;  // m: the most the wall's Γ moved away from the track (−y), at any vertex
  std::vector<Eigen::VectorXd> wall_lateral;  // per ms, u_y of every Γ vertex (m)
};

WallRun push(const std::string& collisions) {
  const qs::Model model = wall_model(collisions);
  qs::Simulation sim(model);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.dof_count()), v = x;
  const int iy = model.train.bodies[car_body(model)].dof[quakerail::vehicle::kLateral];
  v[iy] = kPush;
  sim.set_initial_state(x, v);
  WallRun r;
  const bc::Surface& wall = model.body_contact->surfaces[0];
  const int modes = model.structure->mode_count();
  for (int k = 1; k <= 300; ++k) {  // 1 ms at a time: the wall's Γ from the modal coordinates
    EXPECT_EQ(sim.run({}, 1e-3 * k).status, qs::RunStatus::Completed);
    const Eigen::VectorXd q = sim.state().position.tail(modes);
    Eigen::VectorXd lateral(wall.geometry.vertices().size());
    for (int g = 0; g < lateral.size(); ++g) lateral[g] = wall.attachment->vertex_displacement(g, q).y();
    r.wall_outwards = std::max(r.wall_outwards, -lateral.minCoeff());
    r.wall_lateral.push_back(lateral);
  }
  const auto& h = sim.history();
  const int cy = h.channel_index(model.train.dof_names[iy]);
  for (size_t i = 0; i < h.rows(); ++i) r.min_lateral = std::min(r.min_lateral, h.value(i, cy));
  for (const auto& e : sim.events())
    if (e.kind == quakerail::solver::EventKind::BodyCollision && e.body == "car1.carbody") {
      if (r.collision_events++ == 0) r.first_collision = e.time;
      EXPECT_EQ(e.surface, "right-wall");
    }
  return r;
}

}  // namespace

// Pushed at the flexible wall, the car body stops there with collisions and
// the wall yields outwards under the blows; without, it passes through.
TEST(BulletFlexibleCollisions, CarBodyStopsAtAFlexibleWallThatYields) {
  const WallRun on = push("meshes");
  const WallRun off = push("off");
  // What the blows did to the wall: Γ's lateral displacement with them less without.
  double yielded = 0.0, yielded_at = 0.0;
  for (size_t k = 0; k < on.wall_lateral.size(); ++k) {
    const double outwards = -(on.wall_lateral[k] - off.wall_lateral[k]).minCoeff();
    if (outwards > yielded) yielded = outwards, yielded_at = 1e-3 * static_cast<double>(k + 1);
  }
  std::printf("car body CG lateral minimum: on %.4f m, off %.4f m; first collision %.4f s, %d collisions; "
              "wall outwards: on %.3g m, off %.3g m; the blows' share %.3g m at %.3f s\n",
              on.min_lateral, off.min_lateral, on.first_collision, on.collision_events, on.wall_outwards,
              off.wall_outwards, yielded, yielded_at);
  EXPECT_LT(off.min_lateral, -0.06 - 0.05);  // 5 cm through the wall
  EXPECT_EQ(off.collision_events, 0);
  EXPECT_GT(on.min_lateral, -0.06 - 0.05);
  EXPECT_GE(on.collision_events, 1);
  EXPECT_GT(on.first_collision, 0.035);  // 6 cm less the 5 mm margin at ≤ 1.5 m/s
  // The blows push the wall out, after the first of them and by more than
  // the ground pulse moves it (relative to the ground) without them.
  EXPECT_GT(yielded_at, on.first_collision);
  EXPECT_GT(yielded, off.wall_outwards);
  // Pinned (table G-meshes): positions to 0.5 mm, times to 1 ms.
  using quakerail::testing::expect_case;
  using quakerail::testing::Reference;
  const char* pinned = "regression: pinned from 552af66";
  expect_case({"G-meshes", "G mesh collision, flexible wall: CG stops at", -0.0797, on.min_lateral, "m", 5e-4, false,
               Reference::Regression, pinned, 3});
  expect_case({"G-meshes", "G mesh collision, flexible wall: first blow", 0.0416, on.first_collision, "s", 1e-3,
               false, Reference::Regression, pinned, 3});
  expect_case({"G-meshes", "G mesh collision, flexible wall: without collisions, CG swings to", -0.1386,
               off.min_lateral, "m", 5e-4, false, Reference::Regression, pinned, 4});
  expect_case({"G-meshes", "G mesh collision, flexible wall: its yield under the blows", 0.0160, yielded, "m", 5e-4,
               false, Reference::Regression, pinned, 3});
}

// Two engines in lockstep, one with collisions, from the same state: until the
// first blow they are bit for bit the same (no contact, no change); at every
// step Bullet's Γ is rest + u_Γ(q) at the step's start over the track the train
// can reach; and in the blow's step the difference between them is the blow's
// alone — the car body's momentum changed by the contacts' impulses and the
// modes moved by exactly the response to Σ Φᵀ(−J) at the contact points.
TEST(BulletFlexibleCollisions, BlowImpulsesGoToTheModesThroughTheBinding) {
  const qs::Model on_model = wall_model("meshes"), off_model = wall_model("off");
  quakerail::bullet::BulletEngine on(on_model), off(off_model);
  qs::State on_state = initial_state(on_model), off_state = initial_state(off_model);
  quakerail::pipeline::Scratch on_scratch(on_model), off_scratch(off_model);
  on.start(on_state, on_scratch);
  off.start(off_state, off_scratch);
  const quakerail::bullet::DeformingMeshes* meshes = on.deforming_meshes();
  ASSERT_NE(meshes, nullptr);
  EXPECT_EQ(off.deforming_meshes(), nullptr);
  const std::vector<quakerail::bullet::CollisionMesh> collision_meshes = quakerail::bullet::collision_meshes(on_model);
  ASSERT_EQ(collision_meshes.size(), 1u);
  ASSERT_EQ(collision_meshes[0].surface, 0);
  const bc::Surface& wall = on_model.body_contact->surfaces[0];
  const bc::StructureAttachment& binding = *wall.attachment;
  const auto& rest = wall.geometry.vertices();
  const int modes = on_model.structure->mode_count(), n = on_model.dof_count();
  const int body = car_body(on_model);
  const auto& cb = on_model.train.bodies[body];
  const int iy = cb.dof[quakerail::vehicle::kLateral];
  double worst_vertex = 0.0, largest_displacement = 0.0;
  int checked_vertices = 0, steps = 0;
  bool blow = false;
  Eigen::VectorXd q0;
  while (!blow && on_state.time < 0.2) {
    q0 = on_state.position.tail(modes);
    ASSERT_TRUE(on.step(on_state, on_scratch).finite);
    ASSERT_TRUE(off.step(off_state, off_scratch).finite);
    ++steps;
    // The moved part of Γ covers the car body (with its margin) and equals rest + Φq.
    const double centre = on_model.train.track_position(cb, on_state.time - on_model.solver.time_step);
    EXPECT_LT(meshes->moved_from(), centre - 12.5);
    EXPECT_GT(meshes->moved_to(), centre + 12.5);
    for (int v = 0; v < meshes->vertex_count(0); ++v) {
      if (rest[v].x() < meshes->moved_from() || rest[v].x() > meshes->moved_to()) continue;
      const Eigen::Vector3d u = binding.vertex_displacement(v, q0);
      worst_vertex = std::max(worst_vertex, (meshes->vertex(0, v) - (rest[v] + u)).cwiseAbs().maxCoeff());
      largest_displacement = std::max(largest_displacement, u.cwiseAbs().maxCoeff());
      ++checked_vertices;
    }
    blow = !meshes->contacts().empty();
    if (blow) break;
    for (int i = 0; i < n; ++i) {  // no contact: the same run
      ASSERT_EQ(on_state.position[i], off_state.position[i]) << on_model.dof_name(i) << " at " << on_state.time;
      ASSERT_EQ(on_state.velocity[i], off_state.velocity[i]) << on_model.dof_name(i) << " at " << on_state.time;
    }
  }
  ASSERT_TRUE(blow) << "no blow in 0.2 s";
  std::printf("first blow in step %d (t = %.4f s), %zu contact points; Γ vertices vs rest + Φq: worst %.3g m "
              "over %d checks (displacements up to %.3g m)\n",
              steps, on_state.time, meshes->contacts().size(), worst_vertex, checked_vertices, largest_displacement);
  EXPECT_GT(largest_displacement, 1e-5);  // the ground pulse did move the wall
  EXPECT_LT(worst_vertex, 1e-15 + 1e-12 * largest_displacement);

  // The blow's impulses, from the contact points and the binding: on the modes
  // Σ_points Σ_corners w·Φ_nodeᵀ(−J), the point's weights in its triangle
  // as it was moved for the step (rest + Φq at the step's start).
  Eigen::VectorXd kick = Eigen::VectorXd::Zero(modes);
  Eigen::Vector3d on_body = Eigen::Vector3d::Zero();
  for (const auto& c : meshes->contacts()) {
    EXPECT_EQ(c.mesh, 0);
    EXPECT_EQ(c.body, body);
    EXPECT_LT(c.impulse.y(), 0.0);  // the wall is pushed outwards
    on_body -= c.impulse;
    const Eigen::Vector3i& t = wall.geometry.triangles()[c.triangle];
    Eigen::Vector3d corner[3];
    for (int k = 0; k < 3; ++k) corner[k] = rest[t[k]] + binding.vertex_displacement(t[k], q0);
    const Eigen::Vector3d w = bc::barycentric(c.point, corner[0], corner[1], corner[2]);
    EXPECT_NEAR((w - c.weights).norm(), 0.0, 1e-12);
    // The point lies on the moved face (Bullet's contact point on the mesh).
    const Eigen::Vector3d normal = (corner[1] - corner[0]).cross(corner[2] - corner[0]).normalized();
    EXPECT_LT(std::abs((c.point - corner[0]).dot(normal)), 1e-9);
    for (int k = 0; k < 3; ++k) {
      const int v = t[k];
      for (int e = binding.offsets[v]; e < binding.offsets[v + 1]; ++e) {
        const int node = binding.nodes[binding.slots[e]];
        kick += w[k] * binding.weights[e] *
                (on_model.structure->basis.node_shapes(node).topRows(3).transpose() * c.impulse);
      }
    }
  }
  // The car body: its lateral momentum changed by the blow's impulse (the
  // other bodies share no constraint with it in Bullet's solve).
  const double momentum = cb.mass * (on_state.velocity[iy] - off_state.velocity[iy]);
  std::printf("blow: car body Δ(m·v_y) %.6g N·s, contacts' impulse on it %.6g N·s\n", momentum, on_body.y());
  EXPECT_GT(on_body.y(), 0.0);
  EXPECT_NEAR(momentum, on_body.y(), 1e-9 * std::abs(on_body.y()));
  // The modes: the kick at the start of the step, then the exact modal step
  // (linear: the difference of the two runs is the kick's response alone).
  const auto& basis = on_model.structure->basis;
  quakerail::structure::ExactModalIntegrator integrator(basis.eigenvalues.cwiseMax(0.0),
                                                        basis.damping_coefficients.cwiseMax(0.0),
                                                        on_model.solver.time_step);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(modes), dv = kick;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(modes);
  integrator.step(dq, dv, zero, zero);
  const Eigen::VectorXd got_dq = on_state.position.tail(modes) - off_state.position.tail(modes);
  const Eigen::VectorXd got_dv = on_state.velocity.tail(modes) - off_state.velocity.tail(modes);
  std::printf("modes: |Δq̇| %.6g, |Δq̇ − response| %.3g; |Δq| %.6g, |Δq − response| %.3g\n", got_dv.norm(),
              (got_dv - dv).norm(), got_dq.norm(), (got_dq - dq).norm());
  EXPECT_GT(kick.norm(), 0.0);
  EXPECT_LT((got_dv - dv).norm(), 1e-9 * dv.norm());
  EXPECT_LT((got_dq - dq).norm(), 1e-9 * dq.norm());
  // The kick moves Γ outwards where it was struck.
  for (const auto& c : meshes->contacts()) {
    const Eigen::Vector3i& t = wall.geometry.triangles()[c.triangle];
    double rate_y = 0.0;
    for (int k = 0; k < 3; ++k) rate_y += c.weights[k] * binding.vertex_displacement(t[k], kick).y();
    EXPECT_LT(rate_y, 0.0);
  }
}


// The engine's time loop with the deforming meshes allocates nothing once
// warm, blows included. Bullet grows its island and contact arrays the first
// time a number of manifolds with points coexist, so the warm-up is the same
// push once through (0.3 s); the engine is then set back to the initial state
// and the push counted a second time, its blows included.
TEST(BulletFlexibleCollisions, TimeLoopWithBlowsDoesNotAllocate) {
  const quakerail::testing::CountBulletAllocations counting;
  const qs::Model model = wall_model("meshes");
  quakerail::bullet::BulletEngine engine(model);
  quakerail::pipeline::Scratch scratch(model);
  const auto& contacts = engine.deforming_meshes()->contacts();
  int blow_steps[2] = {0, 0};
  long allocations = -1;
  for (int pass = 0; pass < 2; ++pass) {
    qs::State state = initial_state(model);
    engine.start(state, scratch);
    bool finite = true;
    auto run = [&] {
      while (state.time < 0.3) {
        finite = finite && engine.step(state, scratch).finite;
        blow_steps[pass] += !contacts.empty();
      }
    };
    quakerail::testing::bullet_allocations = 0;
    if (pass == 0) run();
    else allocations = quakerail::testing::allocations_during(run);
    EXPECT_TRUE(finite);
  }
  std::printf("steps with contact: %d in the warm-up, %d in the counted push\n", blow_steps[0], blow_steps[1]);
  EXPECT_GE(blow_steps[1], 1);
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(quakerail::testing::bullet_allocations.load(), 0);
}
