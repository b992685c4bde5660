// The car body striking the side walls of a flexible viaduct, through the
// whole solver: Γ from the walls' shells moves with the structure and the
// contact force loads it (docs/model-bodycontact.md, "Γ on a flexible structure").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "scene/document.hpp"
#include "solver/model.hpp"
#include "simulation/simulation.hpp"
#include "structure/flexible_structure.hpp"
#include "support/validation_record.hpp"

namespace {

const std::string kSource = QUAKERAIL_SOURCE_DIR;

// A 60 m viaduct whose walls' inner faces stand 6 cm from the car body's
// sides; a 1 Hz, 2 m/s² lateral sine sways the car body into the right wall
// (lightly at ≈ 0.44 s), the left (≈ 0.88 s) and the right again (≈ 1.35 s),
// without derailing it.
quakerail::solver::Model walled_viaduct(bool walls, const std::string& method = "newmark") {
  const std::string surfaces = walls ? R"(
    <contact-surface name="left-wall" side="left" lower="0 m" upper="2.4 m"/>
    <contact-surface name="right-wall" side="right" lower="0 m" upper="2.4 m"/>)"
                                     : "";
  const std::string xml = "<?xml version=\"1.0\"?>\n<scene name=\"walls\">\n  <include file=\"" + kSource +
                          "/scenes/vehicles/shinkansen.xml\"/>\n" + R"(
  <train speed="36 km/h" start="20 m"><car/></train>
  <track/>
  <structure kind="modal" modes="40" damping="0.02">
    <viaduct blocks="1" spans-per-block="6" span="10 m" deck-width="3.7 m" column-spacing="2.4 m"
             slab-elements-across="6" wall-height="3 m" wall-elements-high="3"/>)" +
                          surfaces + R"(
    <monitor name="right-wall" x="47.5 m" y="-1.85 m" z="2.4 m"/>
    <monitor name="left-wall" x="42.5 m" y="1.85 m" z="2.4 m"/>
  </structure>
  <excitation><lateral><sine frequency="1 Hz" amplitude="2 m/s^2" waves="2"/></lateral></excitation>
  <solver duration="1.7 s" time-step="1e-4 s" method=")" + method + R"("/>
  <output rate="1000 Hz"/>
)" + "</scene>\n";
  return quakerail::solver::compile(quakerail::scene::read_scene_text(xml, "walls.xml"));
}

double at_time(const quakerail::solver::Simulation& s, const std::string& channel, double time) {
  const auto& h = s.history();
  const int c = h.channel_index(channel), t = h.channel_index("time");
  EXPECT_GE(c, 0) << channel;
  size_t best = 0;
  for (size_t r = 0; r < h.rows(); ++r)
    if (std::abs(h.value(r, t) - time) < std::abs(h.value(best, t) - time)) best = r;
  return h.value(best, c);
}

// Source: Newton's third law through the shape functions — the force that
// stops the car body pushes the wall away from the track. Against the same
// run without contact surfaces, the wall top next to the struck corner moves
// outwards at the peak of the contact force, by a measurable amount.
TEST(BodyContactFlexibleRegression, StruckWallsYieldAwayFromTheTrack) {
  const auto with = walled_viaduct(true);
  const auto without = walled_viaduct(false);
  quakerail::solver::Simulation struck(with), free(without);
  const auto a = struck.run();
  const auto b = free.run();
  ASSERT_EQ(a.status, quakerail::solver::RunStatus::Completed) << a.message;
  ASSERT_EQ(b.status, quakerail::solver::RunStatus::Completed) << b.message;

  const auto& points = with.body_contact->points;
  const auto& records = struck.body_contact_monitor().records();
  ASSERT_EQ(points.size(), 4u);
  // C4 (rear-right) meets the right wall first; C1/C2 the left wall later.
  for (size_t p = 0; p < points.size(); ++p) {
    EXPECT_GE(records[p].contacts, 1) << points[p].name;
    EXPECT_GT(records[p].max_force, 10e3) << points[p].name;
  }
  struct Check {
    size_t point;
    const char* monitor;
    double outwards;  // −1: the right wall yields to −y
  };
  for (const Check& c : {Check{0, "structure.left-wall.uy", +1.0}, Check{2, "structure.right-wall.uy", -1.0}}) {
    const auto& r = records[c.point];
    const double t = r.max_time;
    const double yield = c.outwards * (at_time(struck, c.monitor, t) - at_time(free, c.monitor, t));
    std::printf("[walls] %s: peak %.1f kN at %.3f s; the wall top near it moves %.3f mm outwards\n",
                points[c.point].name.c_str(), 1e-3 * r.max_force, t, 1e3 * yield);
    EXPECT_GT(yield, 0.05e-3) << points[c.point].name;
    using quakerail::testing::Reference;
    const std::string name = points[c.point].name;
    quakerail::testing::expect_case({"C-walls", "60 m viaduct, walls 6 cm off: " + name + " peak force",
                                     c.point == 0 ? 33.91 : 64.30, 1e-3 * r.max_force, "kN", 0.01, true,
                                     Reference::Regression, "pinned from 46c228a"});
    quakerail::testing::expect_case({"C-walls", "60 m viaduct, walls 6 cm off: " + name + " its wall top moves out",
                                     c.point == 0 ? 1.856 : 4.243, 1e3 * yield, "mm", 0.01, true, Reference::Regression,
                                     "pinned from 46c228a; the same run without Γ as the reference", 3});
  }
}

// The rigid-body engine applies the same contact law on the same moving Γ and
// advances the modes by itself (docs/model.md): its blows on the walls agree
// with the modal solver's. Measured: peaks within 0.04 %, times within 0.1 ms;
// bounds 0.2 % and 0.5 ms (the two integrators differ by O(Δt) in the impacts,
// docs/validation.md G).
TEST(BodyContactFlexibleRegression, BulletEngineStrikesTheWallsAlike) {
  const auto modal = walled_viaduct(true, "newmark");
  const auto bullet = walled_viaduct(true, "bullet");
  quakerail::solver::Simulation a(modal), b(bullet);
  ASSERT_EQ(a.run().status, quakerail::solver::RunStatus::Completed);
  const auto bullet_result = b.run();
  ASSERT_EQ(bullet_result.status, quakerail::solver::RunStatus::Completed);
  // Bullet runs a fixed number of solver sweeps per step; Newmark iterates to its tolerance.
  EXPECT_EQ(bullet_result.iterations, 20 * bullet_result.steps);
  const auto& ra = a.body_contact_monitor().records();
  const auto& rb = b.body_contact_monitor().records();
  for (size_t p = 0; p < ra.size(); ++p) {
    std::printf("[walls] %s: modal %.4f kN at %.4f s, bullet %.4f kN at %.4f s\n",
                modal.body_contact->points[p].name.c_str(), 1e-3 * ra[p].max_force, ra[p].max_time,
                1e-3 * rb[p].max_force, rb[p].max_time);
    const std::string name = modal.body_contact->points[p].name;
    quakerail::testing::expect_case({"C-walls", "60 m viaduct: " + name + " peak force, bullet against newmark",
                                     1e-3 * ra[p].max_force, 1e-3 * rb[p].max_force, "kN", 2e-3, true,
                                     quakerail::testing::Reference::CrossCheck, "the Newmark solver on the same scene"});
    quakerail::testing::expect_case({"C-walls", "60 m viaduct: " + name + " time of the peak, bullet against newmark",
                                     ra[p].max_time, rb[p].max_time, "s", 5e-4, false,
                                     quakerail::testing::Reference::CrossCheck, "the Newmark solver on the same scene", 5});
  }
}

}  // namespace
