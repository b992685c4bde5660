// The rigid-body engine loads a state as the modal solver does: the same
// force laws give the same generalised forces (small motions, where the
// small-angle rows and the 3-D attachment points agree to first order), on
// rigid ground and on a flexible structure; its flexible time loop allocates nothing.
#include <gtest/gtest.h>

#include <LinearMath/btAlignedAllocator.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "allocation_counter.hpp"
#include "bullet/bullet_engine.hpp"
#include "scene/document.hpp"
#include "pipeline/forces.hpp"
#include "solver/model.hpp"
#include "simulation/simulation.hpp"
#include "structure/flexible_structure.hpp"

namespace qs = quakerail::solver;

namespace {

const std::string kScenes = std::string(QUAKERAIL_SOURCE_DIR) + "/scenes";

TEST(BulletEngine, SameGeneralisedForcesAsTheModalPipeline) {
  const auto scene = quakerail::scene::read_scene(kScenes + "/low-amplitude.xml");
  const qs::Model model = qs::compile(scene);
  const int n = model.train.dof_count;
  qs::State state;
  state.time = 0.3;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  state.position = Eigen::VectorXd::Zero(n);
  state.velocity = Eigen::VectorXd::Zero(n);
  state.acceleration = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    state.position[i] = 1e-5 * u(random);  // 10 µm, 10 µrad: first order
    state.velocity[i] = 1e-3 * u(random);
  }
  state.element_history.assign(model.train.history_count, 0.0);
  state.wheels.assign(model.train.wheels.size(), qs::WheelState{});

  quakerail::pipeline::Scratch modal_scratch(model), bullet_scratch(model);
  quakerail::pipeline::evaluate_forces(model, state.time, model.solver.time_step, state.position, state.velocity, state,
                      modal_scratch);
  quakerail::bullet::BulletEngine engine(model);
  Eigen::VectorXd q;
  engine.generalised_force(state, bullet_scratch, q);
  const Eigen::VectorXd& reference = modal_scratch.generalised_force;
  // Equal to rounding: the same force laws on the same small-angle kinematics,
  // summed in another order (measured 5e-12 of max(1, |Q|)); bound 2e-11.
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double scale = std::max(1.0, std::abs(reference[i]));
    worst = std::max(worst, std::abs(q[i] - reference[i]) / scale);
    EXPECT_NEAR(q[i], reference[i], 2e-11 * scale) << model.train.dof_names[i];
  }
  std::printf("largest relative difference of a generalised force: %.2e\n", worst);
}

}  // namespace

namespace {

// One car on the C4 girder (12 modes, a Takeda lateral bearing at midspan, a
// midspan monitor) under a lateral sine: the flexible-structure scene of the
// Bullet engine's unit tests.
std::string girder_scene(const std::string& solver, const std::string& start) {
  return R"(<?xml version="1.0"?>
<scene name="bullet-girder">
  <include file=")" + kScenes + R"(/vehicles/shinkansen.xml"/>
  <train speed="200 km/h" start=")" + start + R"("><car/></train>
  <track/>
  <structure kind="modal" modes="12">
    <girder-bridge span="25 m" elements="20"/>
    <nonlinear-spring nodes="11" dof="uy" law="takeda" stiffness="50 MN/m" yield-force="20 kN"/>
    <monitor name="midspan" x="12.5 m" z="-1 m"/>
  </structure>
  <excitation><lateral><sine frequency="2 Hz" amplitude="1 m/s^2" waves="2"/></lateral></excitation>
  <solver method=")" + solver + R"(" duration="0.3 s"/>
</scene>
)";
}

}  // namespace

// On a flexible structure the engine sees the rails the modal solver sees (the
// same rail rows, rail displacement and rate, track roll) and loads the modes
// alike: at a state with the deck deflected and moving, the generalised forces
// of both agree on every train DOF and every mode.
TEST(BulletEngine, SameGeneralisedForcesOnAFlexibleStructure) {
  const qs::Model model = qs::compile(quakerail::scene::read_scene_text(girder_scene("bullet", "12 m"), "girder.xml"));
  ASSERT_TRUE(model.structure);
  const int n = model.dof_count(), nt = model.train.dof_count, m = model.mode_count();
  qs::State state;
  state.time = 0.05;
  std::mt19937 random(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  state.position = Eigen::VectorXd::Zero(n);
  state.velocity = Eigen::VectorXd::Zero(n);
  state.acceleration = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < nt; ++i) {
    state.position[i] = 1e-5 * u(random);
    state.velocity[i] = 1e-3 * u(random);
  }
  // Modal coordinates of a few tenths of a millimetre of rail motion (unit
  // modal masses of a 57.6 t girder: q ≈ 0.1 kg^½·m per 0.5 mm).
  for (int k = 0; k < m; ++k) {
    state.position[nt + k] = 0.05 * u(random);
    state.velocity[nt + k] = 0.5 * u(random);
  }
  state.element_history.assign(model.train.history_count, 0.0);
  state.wheels.assign(model.train.wheels.size(), qs::WheelState{});
  state.springs.assign(model.structure->springs.size(), quakerail::structure::HysteresisState{});

  quakerail::pipeline::Scratch modal_scratch(model), bullet_scratch(model);
  quakerail::pipeline::evaluate_forces(model, state.time, model.solver.time_step, state.position, state.velocity, state, modal_scratch);
  quakerail::bullet::BulletEngine engine(model);
  Eigen::VectorXd q;
  engine.generalised_force(state, bullet_scratch, q);
  ASSERT_EQ(q.size(), n);
  const Eigen::VectorXd& reference = modal_scratch.generalised_force;
  double worst = 0.0, rail = 0.0;
  for (int i = 0; i < n; ++i) {
    const double scale = std::max(1.0, std::abs(reference[i]));
    worst = std::max(worst, std::abs(q[i] - reference[i]) / scale);
    // Rounding only (measured 3.1e-13 of max(1, |Q|)); bound 2e-12.
    EXPECT_NEAR(q[i], reference[i], 2e-12 * scale) << model.dof_name(i);
  }
  for (size_t w = 0; w < model.train.wheels.size(); ++w) {
    EXPECT_TRUE(bullet_scratch.rails[w].on_structure);
    EXPECT_DOUBLE_EQ(bullet_scratch.wheels[w].rail_vertical, modal_scratch.wheels[w].rail_vertical);
    EXPECT_DOUBLE_EQ(bullet_scratch.wheels[w].kinematics.d_z, modal_scratch.wheels[w].kinematics.d_z);
    EXPECT_DOUBLE_EQ(bullet_scratch.wheels[w].kinematics.roll_rate, modal_scratch.wheels[w].kinematics.roll_rate);
    rail = std::max(rail, std::abs(modal_scratch.wheels[w].rail_vertical));
  }
  EXPECT_GT(rail, 1e-4);  // the rails do move under the wheels
  std::printf("flexible structure: largest relative difference of a generalised force %.2e (rails moved by up to %.2f mm)\n",
              worst, 1e3 * rail);
}


// A Bullet run on a flexible structure allocates nothing in its time loop
// once warm: the modes, rail rows, springs and monitors work in preallocated
// buffers (operator new), and Bullet's own arrays keep their capacity from
// step to step (btAlignedAlloc).
TEST(BulletEngine, FlexibleRunTimeLoopDoesNotAllocate) {
  const quakerail::testing::CountBulletAllocations counting;
  const qs::Model model = qs::compile(quakerail::scene::read_scene_text(girder_scene("bullet", "-5 m"), "girder.xml"));
  qs::Simulation simulation(model);
  ASSERT_EQ(simulation.run({}, 0.1).status, qs::RunStatus::Completed);
  EXPECT_GT(quakerail::testing::bullet_allocations.load(), 0);  // the counter does see Bullet's allocations (world, bodies)
  quakerail::testing::bullet_allocations = 0;
  const long allocations = quakerail::testing::allocations_during([&] { simulation.run({}, 0.2); });
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(quakerail::testing::bullet_allocations.load(), 0);
  EXPECT_NEAR(simulation.state().time, 0.2, 1e-9);
}
