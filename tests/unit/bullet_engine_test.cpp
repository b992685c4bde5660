// The rigid-body engine loads a state as the modal solver does: the same
// force laws give the same generalised forces (small motions, where the
// small-angle rows and the 3-D attachment points agree to first order).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "bullet/bullet_engine.hpp"
#include "scene/document.hpp"
#include "solver/forces.hpp"
#include "solver/model.hpp"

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

  qs::Scratch modal_scratch(model), bullet_scratch(model);
  qs::evaluate_forces(model, state.time, model.solver.time_step, state.position, state.velocity, state,
                      modal_scratch);
  quakerail::bullet::BulletEngine engine(model);
  Eigen::VectorXd q;
  engine.generalised_force(state, bullet_scratch, q);
  const Eigen::VectorXd& reference = modal_scratch.generalised_force;
  // Equal up to the wheel reference point taken on the rotated wheelset (3-D)
  // instead of its small-angle position: second order in 10 µrad (Hertz
  // stiffness 1.5e9 N/m times r·θ² ≈ 1e-10 m).
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double scale = std::max(1.0, std::abs(reference[i]));
    worst = std::max(worst, std::abs(q[i] - reference[i]) / scale);
    EXPECT_NEAR(q[i], reference[i], 1e-5 * scale) << model.train.dof_names[i];
  }
  std::printf("largest relative difference of a generalised force: %.2e\n", worst);
}

}  // namespace
