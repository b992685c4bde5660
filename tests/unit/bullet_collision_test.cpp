// The Bullet engine's mesh collisions (<solver bullet-collisions="meshes">):
// convex hulls of the car body and bogie meshes against the meshes of a rigid
// structure's contact surfaces, carried past the train at V. A car body
// pushed at a wall stops at it with collisions on and passes through with them
// off; where no shape touches (no contact surfaces, or walls the car does not
// reach) the run is identical to one without collisions, so the bodies of one
// car (whose hulls overlap at rest) do not collide with each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "bullet/collision_meshes.hpp"
#include "geometry/triangle_mesh.hpp"
#include "scene/document.hpp"
#include "solver/model.hpp"
#include "simulation/simulation.hpp"
#include "support/validation_record.hpp"

namespace qs = quakerail::solver;
namespace fs = std::filesystem;
using quakerail::testing::expect_case;
using quakerail::testing::Reference;

namespace {

const std::string kScenes = std::string(QUAKERAIL_SOURCE_DIR) + "/scenes";
const std::string kMeshes = std::string(QUAKERAIL_SOURCE_DIR) + "/meshes";

/// A closed box wall on the right of the track (outward faces): inner face at
/// y = −inner, 0.3 m thick, from rail top to 3 m, `length` long about x = 0.
std::string write_wall(double inner, double length = 600.0) {
  const fs::path dir = fs::temp_directory_path() / "quakerail_bullet_collision_test";
  fs::create_directories(dir);
  const fs::path file = dir / ("wall_" + std::to_string(static_cast<int>(inner * 1000)) + "_" +
                                std::to_string(static_cast<int>(length)) + ".obj");
  std::ofstream out(file);
  const double x[2] = {-length / 2, length / 2}, y[2] = {-inner - 0.3, -inner}, z[2] = {0.0, 3.0};
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) out << "v " << x[i] << ' ' << y[j] << ' ' << z[k] << '\n';
  const int quads[6][4] = {{1, 5, 7, 3}, {2, 4, 8, 6}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 3, 4, 2}, {5, 6, 8, 7}};
  for (const auto& q : quads) {
    out << "f " << q[0] << ' ' << q[1] << ' ' << q[2] << '\n';
    out << "f " << q[0] << ' ' << q[2] << ' ' << q[3] << '\n';
  }
  return file.string();
}

/// One car at 300 km/h beside the wall. Γ is the band 0…0.8 m of the wall's
/// inner face, below the censor points (at CG height), so the paper's law
/// never acts: only the mesh collision can stop the car body.
std::string wall_scene(const std::string& collisions, const std::string& wall, const std::string& duration,
                       const std::string& repeat = "0 m") {
  return R"(<?xml version="1.0"?>
<scene name="bullet-wall">
  <include file=")" + kScenes + R"(/vehicles/shinkansen.xml"/>
  <train speed="300 km/h"><car/></train>
  <track/>
  <structure kind="rigid">
    <contact-surface name="right-wall" mesh=")" + wall + R"(" side="right" lower="0 m" upper="0.8 m" repeat=")" + repeat + R"("/>
  </structure>
  <solver method="bullet" bullet-collisions=")" + collisions + R"(" duration=")" + duration + R"("/>
  <output rate="1000 Hz"/>
</scene>
)";
}

int car_body_lateral(const qs::Model& model) {
  for (const auto& b : model.train.bodies)
    if (b.kind == quakerail::vehicle::BodyKind::CarBody) return b.dof[quakerail::vehicle::kLateral];
  return -1;
}

struct WallRun {
  double min_lateral = 0.0;      // m, car body CG
  double max_penetration = 0.0;  // m, collision-penetration channel
  double max_force = 0.0;        // N, collision-force channel
  double peak_event = 0.0;       // N, body-collision-peak events
  int collision_events = 0;
  double first_collision = -1.0;  // s
};

/// The car body starts towards the wall at 1.5 m/s (6 cm from it). `segment`
/// > 0: the wall is a `segment` long mesh repeating with that period.
WallRun push_at_wall(const std::string& collisions, double segment = 0.0) {
  const std::string wall = write_wall(1.75, segment > 0 ? segment : 600.0);  // the body side is at y = −1.69 m
  const std::string repeat = std::to_string(segment) + " m";
  const qs::Model model =
      qs::compile(quakerail::scene::read_scene_text(wall_scene(collisions, wall, "0.4 s", repeat), "wall.xml"));
  qs::Simulation sim(model);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.dof_count()), v = x;
  const int iy = car_body_lateral(model);
  v[iy] = -1.5;
  sim.set_initial_state(x, v);
  const qs::RunResult result = sim.run();
  EXPECT_EQ(result.status, qs::RunStatus::Completed) << result.message;
  WallRun r;
  const auto& h = sim.history();
  const int cy = h.channel_index(model.train.dof_names[iy]);
  const int cf = h.channel_index("car1.carbody.collision-force");
  const int cp = h.channel_index("car1.carbody.collision-penetration");
  for (size_t i = 0; i < h.rows(); ++i) {
    r.min_lateral = std::min(r.min_lateral, h.value(i, cy));
    if (cf >= 0) r.max_force = std::max(r.max_force, h.value(i, cf));
    if (cp >= 0) r.max_penetration = std::max(r.max_penetration, h.value(i, cp));
  }
  for (const auto& e : sim.events())
    if (e.kind == quakerail::solver::EventKind::BodyCollision && e.body == "car1.carbody") {
      if (r.collision_events++ == 0) r.first_collision = e.time;
      EXPECT_EQ(e.surface, "right-wall");
    } else if (e.kind == quakerail::solver::EventKind::BodyCollisionPeak && e.body == "car1.carbody") {
      r.peak_event = std::max(r.peak_event, e.value);
    }
  return r;
}

}  // namespace

TEST(BulletCollisions, CarBodyStopsAtAWallAndPassesThroughWithout) {
  const WallRun on = push_at_wall("meshes");
  const WallRun off = push_at_wall("off");
  std::printf("car body CG lateral minimum: on %.4f m, off %.4f m; penetration %.4f m, peak force %.3g N "
              "(events %.3g N), first collision %.4f s, %d collisions\n",
              on.min_lateral, off.min_lateral, on.max_penetration, on.max_force, on.peak_event, on.first_collision,
              on.collision_events);
  // Without collisions the body swings far beyond the wall (6 cm away).
  EXPECT_LT(off.min_lateral, -0.06 - 0.05);
  EXPECT_EQ(off.collision_events, 0);
  // With them it stops at the wall (its CG at −0.06 m when the body side
  // touches) and does not enter it: the hull's 5 mm margin keeps the deepest
  // contact point within a fraction of a millimetre of the surface.
  EXPECT_GT(on.min_lateral, -0.06 - 0.005);
  expect_case({"G-meshes", "G mesh collision: wall not penetrated (deepest hull point below its surface)", 0.0,
               1e3 * on.max_penetration, "mm", 0.5, false, Reference::ClosedForm,
               "a rigid wall: no penetration beyond the solver's slop", 2});
  // Pinned (table G-meshes): positions to 0.5 mm, times to 1 ms.
  const char* pinned = "regression: pinned from 552af66";
  expect_case({"G-meshes", "G mesh collision, car body pushed at a wall: CG stops at", -0.0541, on.min_lateral, "m",
               5e-4, false, Reference::Regression, pinned, 3});
  expect_case({"G-meshes", "G mesh collision, 〃 first collision", 0.0389, on.first_collision, "s", 1e-3, false,
               Reference::Regression, pinned, 3});
  expect_case({"G-meshes", "G mesh collision, 〃 without collisions: CG swings to", -0.1268, off.min_lateral, "m",
               5e-4, false, Reference::Regression, pinned, 4});
  EXPECT_GT(on.max_force, 1e3);
  EXPECT_EQ(on.max_force, on.peak_event);  // the channel keeps the largest force between samples
  EXPECT_GE(on.collision_events, 1);
  // 6 cm (less the 5 mm margin) at ≤ 1.5 m/s: not before 0.035 s.
  EXPECT_GT(on.first_collision, 0.035);
  EXPECT_LT(on.first_collision, 0.3);
}

// The same wall as 10 m segments repeating every 10 m: the car travels 33 m
// in the run, so the copies along the car are moved ahead as it passes; the
// body stops at the wall as at the long one.
TEST(BulletCollisions, RepeatingWallSegmentsFollowTheCar) {
  const WallRun whole = push_at_wall("meshes");
  const WallRun segments = push_at_wall("meshes", 10.0);
  std::printf("car body CG lateral minimum: one wall %.4f m, 10 m segments %.4f m (%d collisions)\n",
              whole.min_lateral, segments.min_lateral, segments.collision_events);
  EXPECT_GT(segments.min_lateral, -0.06 - 0.005);
  EXPECT_NEAR(segments.min_lateral, whole.min_lateral, 0.005);
  expect_case({"G-meshes", "G mesh collision, the wall as 10 m repeating segments: CG stops at", -0.0549,
               segments.min_lateral, "m", 5e-4, false, Reference::Regression, "regression: pinned from 552af66", 3});
  EXPECT_GE(segments.collision_events, 1);
  EXPECT_GT(segments.first_collision, 0.035);
}

namespace {

void expect_identical_runs(const std::string& text_off, const std::string& text_on) {
  const qs::Model off_model = qs::compile(quakerail::scene::read_scene_text(text_off, "off.xml"));
  const qs::Model on_model = qs::compile(quakerail::scene::read_scene_text(text_on, "on.xml"));
  qs::Simulation off(off_model), on(on_model);
  ASSERT_EQ(off.run().status, qs::RunStatus::Completed);
  ASSERT_EQ(on.run().status, qs::RunStatus::Completed);
  ASSERT_EQ(off.state().position.size(), on.state().position.size());
  for (int i = 0; i < off.state().position.size(); ++i) {
    EXPECT_EQ(off.state().position[i], on.state().position[i]) << off_model.dof_name(i);
    EXPECT_EQ(off.state().velocity[i], on.state().velocity[i]) << off_model.dof_name(i);
  }
  // Every channel of the run without collisions, bit for bit, at every sample.
  const auto &a = off.history(), &b = on.history();
  ASSERT_EQ(a.rows(), b.rows());
  int compared = 0;
  for (size_t c = 0; c < a.channels().size(); ++c) {
    const int cb = b.channel_index(a.channels()[c].name);
    ASSERT_GE(cb, 0) << a.channels()[c].name;
    for (size_t i = 0; i < a.rows(); ++i) {
      ASSERT_EQ(a.value(i, static_cast<int>(c)), b.value(i, cb)) << a.channels()[c].name << " row " << i;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
  // No collision acted.
  for (size_t c = 0; c < b.channels().size(); ++c) {
    if (b.channels()[c].name.find(".collision-") == std::string::npos) continue;
    for (size_t i = 0; i < b.rows(); ++i) EXPECT_EQ(b.value(i, static_cast<int>(c)), 0.0) << b.channels()[c].name;
  }
  for (const auto& e : on.events())
    EXPECT_EQ(to_string(e.kind).rfind("body-collision", 0), std::string::npos) << e.time;
}

std::string with_solver(std::string text, const std::string& solver) {
  const std::string tag = "<solver ";
  const auto at = text.find(tag);
  text.insert(at + tag.size(), solver + " ");
  return text;
}

}  // namespace

// The car body's hull reaches below its floor over the bogies' hulls (the
// skirt hangs lower than the bogie frame's top): were the bodies of one car
// allowed to collide, the run at rest would differ.
TEST(BulletCollisions, BodiesOfOneCarDoNotCollideAtRest) {
  const auto car = quakerail::geometry::load_mesh(kMeshes + "/car_body.obj");
  const auto bogie = quakerail::geometry::load_mesh(kMeshes + "/bogie_frame.obj");
  const qs::Model probe = qs::compile(quakerail::scene::read_scene(kScenes + "/undisturbed.xml"));
  double car_bottom = 1e9, bogie_top = -1e9;
  for (const auto& b : probe.train.bodies) {
    if (b.kind == quakerail::vehicle::BodyKind::CarBody) car_bottom = b.cg_height + car.bounds().min().z();
    if (b.kind == quakerail::vehicle::BodyKind::Bogie) bogie_top = std::max(bogie_top, b.cg_height + bogie.bounds().max().z());
  }
  std::printf("car body hull bottom %.3f m, bogie hull top %.3f m above rail\n", car_bottom, bogie_top);
  EXPECT_LT(car_bottom, bogie_top);  // the hulls overlap at rest

  // One car at rest beside the paper's walls (deck mesh, walls 0.41 m off the
  // body side), 0.3 s: identical with and without collisions.
  const std::string scene = R"(<?xml version="1.0"?>
<scene name="bullet-rest">
  <include file=")" + kScenes + R"(/vehicles/shinkansen.xml"/>
  <train speed="300 km/h"><car/></train>
  <track/>
  <structure kind="rigid">
    <contact-surface name="left-wall" mesh=")" + kMeshes + R"(/viaduct_deck.obj" side="left" lower="0 m" upper="2.40 m" repeat="50 m"/>
    <contact-surface name="right-wall" mesh=")" + kMeshes + R"(/viaduct_deck.obj" side="right" lower="0 m" upper="2.40 m" repeat="50 m"/>
  </structure>
  <solver method="bullet" duration="0.3 s"/>
  <output rate="1000 Hz"/>
</scene>
)";
  const qs::Model on_model = qs::compile(quakerail::scene::read_scene_text(with_solver(scene, "bullet-collisions=\"meshes\""), "on.xml"));
  const std::vector<quakerail::bullet::CollisionMesh> meshes = quakerail::bullet::collision_meshes(on_model);
  ASSERT_EQ(meshes.size(), 1u);  // one deck mesh for both surfaces
  EXPECT_EQ(meshes[0].name, "left-wall+right-wall");
  expect_identical_runs(scene, with_solver(scene, "bullet-collisions=\"meshes\""));
}

// An existing scene without contact surfaces (the 0.5 m/s² sine), 0.5 s: the
// hulls exist but meet nothing.
TEST(BulletCollisions, SceneWithoutContactSurfacesIsIdentical) {
  std::ifstream in(kScenes + "/low-amplitude.xml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Includes resolve against the scene's folder: name the vehicle file in full.
  const auto inc = text.find("vehicles/shinkansen.xml");
  ASSERT_NE(inc, std::string::npos);
  text.replace(inc, std::string("vehicles/shinkansen.xml").size(), kScenes + "/vehicles/shinkansen.xml");
  const auto s = text.find("<solver");
  ASSERT_NE(s, std::string::npos);
  const auto e = text.find("/>", s);
  text.replace(s, e + 2 - s, "<solver method=\"bullet\" duration=\"0.5 s\"/>");
  expect_identical_runs(text, with_solver(text, "bullet-collisions=\"meshes\""));
}
