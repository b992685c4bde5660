// Validation of the train model with its wheel–rail contact, whole runs
// through the pure-modal solver (read_scene → compile → Simulation):
// docs/validation.md B, cases B3 (static equilibrium) and B1 (Klingel's kinematic
// wavelength).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/constants.hpp"
#include "contact/wheel_rail.hpp"
#include "scene/document.hpp"
#include "solver/model.hpp"
#include "simulation/simulation.hpp"
#include "support/validation_record.hpp"

namespace qs = quakerail::solver;
namespace qc = quakerail::contact;
using quakerail::scene::Node;
using quakerail::scene::Override;

namespace {

const std::string kScenes = std::string(QUAKERAIL_SOURCE_DIR) + "/scenes";

/// Value of a channel in the last recorded row.
double last_value(const qs::Simulation& sim, const std::string& channel) {
  const int c = sim.history().channel_index(channel);
  EXPECT_GE(c, 0) << "no channel " << channel;
  if (c < 0) return NAN;
  return sim.history().value(sim.history().rows() - 1, c);
}

/// Largest |value| of a channel over the whole history.
double peak(const qs::Simulation& sim, const std::string& channel) {
  const int c = sim.history().channel_index(channel);
  EXPECT_GE(c, 0) << "no channel " << channel;
  double p = 0.0;
  for (size_t r = 0; r < sim.history().rows(); ++r) p = std::max(p, std::abs(sim.history().value(r, c)));
  return p;
}

}  // namespace

// docs/validation.md B3. Source: statics: on straight, level, perfect track a
// symmetric car at rest (or at constant speed) puts (car body + 2 bogies + 4
// wheelsets)·g / 8 on every wheel, at the end of 10 s of the undisturbed scene.
// Tolerance 5e-9 relative, about ten times the residual of the settling that
// both engines leave (measured 5.9e-10).
// The expected load is computed here from the masses in the scene file, not
// from the train model.
//
// Lateral quantities: the scene, the vehicle and the contact law are mirror
// symmetric and nothing excites them, so every lateral DOF, roll and yaw must
// stay at zero ("no drift", docs/validation.md B3). Left and right wheels are
// evaluated by the same code on mirrored inputs, so their lateral forces cancel
// to the last bit or nearly; the bound asserted is 1e-15 m and 1e-15 rad over the
// whole 10 s, which admits round-off (measured 0 with the Newmark solver,
// 8e-18 m with Bullet) but no physical drift (any real asymmetry of the
// forces would grow to micrometres within the run).
namespace {

void check_static_equilibrium(const std::string& method) {
  const Node scene = quakerail::scene::read_scene(kScenes + "/undisturbed.xml", {{"solver.method", method}});
  const Node& vehicle = *scene.child("vehicle");
  const double car_mass = vehicle.child("carbody")->number("mass") + 2 * vehicle.child("bogie")->number("mass") +
                          4 * vehicle.child("wheelset")->number("mass");
  const double expected = car_mass * quakerail::kStandardGravity / 8.0;

  const qs::Model model = qs::compile(scene);
  ASSERT_EQ(model.train.cars, 1);
  ASSERT_NEAR(model.solver.duration, 10.0, 1e-12);
  qs::Simulation sim(model);
  const qs::RunResult result = sim.run();
  ASSERT_EQ(result.status, qs::RunStatus::Completed) << result.message;
  EXPECT_NEAR(result.simulated_time, 10.0, 1e-6);
  EXPECT_TRUE(sim.events().empty()) << sim.events().size() << " events, first: " << sim.events().front().kind;

  ASSERT_EQ(model.train.wheels.size(), 8u);
  double worst = expected;
  for (const auto& wheel : model.train.wheels) {
    const double got = last_value(sim, wheel.name + ".vertical-force");
    std::printf("B3 (%s) %s: vertical force expected %.2f N, got %.2f N, error %.2e\n", method.c_str(), wheel.name.c_str(),
                expected, got, got / expected - 1.0);
    if (!(std::abs(got - expected) <= std::abs(worst - expected))) worst = got;
  }
  using quakerail::testing::expect_case;
  using quakerail::testing::Reference;
  expect_case({"B", "B3 (" + method + ") static wheel load after 10 s, worst of 8 wheels", expected, worst, "N", 5e-9,
               true, Reference::ClosedForm, "statics: (car body + 2 bogies + 4 wheelsets)·g/8, masses from the scene",
               7});

  double worst_lateral = 0.0;
  std::string worst_channel;
  for (const auto& name : model.train.dof_names) {
    const bool lateral = name.ends_with(".y") || name.ends_with(".roll") || name.ends_with(".yaw");
    if (!lateral) continue;
    const double p = peak(sim, name);
    if (p >= worst_lateral) {
      worst_lateral = p;
      worst_channel = name;
    }
    EXPECT_LE(p, 1e-15) << name;
  }
  for (const auto& wheel : model.train.wheels) {
    const double p = peak(sim, wheel.name + ".d_y");
    if (p >= worst_lateral) {
      worst_lateral = p;
      worst_channel = wheel.name + ".d_y";
    }
    EXPECT_LE(p, 1e-15) << wheel.name << ".d_y";
  }
  std::printf("B3 (%s) largest |lateral, roll or yaw| over 10 s: %.3e (%s)\n", method.c_str(), worst_lateral,
              worst_channel.c_str());
  expect_case({"B", "B3 (" + method + ") largest lateral, roll or yaw displacement, or d_y, over 10 s (m, rad)", 0.0, worst_lateral, "",
               1e-15, false, Reference::ClosedForm, "mirror symmetry: no lateral motion"});
}

}  // namespace

TEST(VehicleValidation, B3StaticEquilibriumOnUndisturbedTrack) { check_static_equilibrium("newmark"); }

// The same with the rigid-body engine (engine/bullet): the same laws on Bullet bodies.
TEST(VehicleValidation, B3StaticEquilibriumOnUndisturbedTrackBullet) { check_static_equilibrium("bullet"); }

namespace {

/// One car on a conical wheel at low speed with a very soft primary suspension
/// in x and y, so that the wheelsets run as (nearly) free wheelsets.
const char* kKlingelScene = R"xml(<?xml version="1.0"?>
<scene name="klingel" description="Conical wheelsets, nearly free, at low speed (docs/validation.md B1)">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="18 km/h">
    <car/>
  </train>
  <track/>
  <structure kind="rigid"/>
  <solver duration="10 s" time-step="1e-4 s"/>
  <output rate="500 Hz" channels="bodies wheels"/>
</scene>
)xml";

struct KlingelRun {
  double wavelength = 0.0;      ///< measured (m)
  double klingel = 0.0;         ///< 2π·sqrt(r0·b0/λ_eq) with the table's λ_eq (m)
  double klingel_nominal = 0.0; ///< the same with the nominal cone slope (m)
  double equivalent_conicity = 0.0, r0 = 0.0, b0 = 0.0;
  int crossings = 0;
  double amplitude_first = 0.0, amplitude_last = 0.0;  ///< |y| peaks of the first and last half-wave (m)
  bool flange_contact = false;
};

KlingelRun run_klingel(double conicity, double duration, const std::string& method = "newmark") {
  const std::vector<Override> overrides = {
      {"vehicle.wheel.profile", "conical"},
      {"vehicle.wheel.conicity", std::to_string(conicity)},
      // Primary x and y springs and the lateral primary damper (the order of the
      // elements in scenes/vehicles/shinkansen.xml; checked on the model below).
      {"vehicle.primary.spring[1].stiffness", "1 kN/m"},
      {"vehicle.primary.spring[2].stiffness", "1 kN/m"},
      {"vehicle.primary.damper[1].damping", "0 N*s/m"},
      {"solver.duration", std::to_string(duration) + " s"},
      {"solver.method", method},
  };
  const Node scene = quakerail::scene::read_scene_text(kKlingelScene, "klingel.xml", overrides, kScenes);
  const qs::Model model = qs::compile(scene);
  KlingelRun out;
  int soft = 0;
  for (const auto& e : model.train.elements) {
    if (e.name.find(".primary.spring-x.") != std::string::npos || e.name.find(".primary.spring-y.") != std::string::npos) {
      EXPECT_EQ(e.law.stiffness, 1e3) << e.name;
      ++soft;
    }
    if (e.name.find(".primary.damper-y.") != std::string::npos) {
      EXPECT_EQ(e.law.damping, 0.0) << e.name;
    }
  }
  EXPECT_EQ(soft, 16) << "expected x and y primary springs on 8 axle boxes";

  // Equivalent conicity of the cone on the JIS60 rail from the contact table,
  // as in tests/unit/contact_geometry_test.cpp: (r(+a) − r(−a)) / (2a), at the
  // amplitude a of the motion.
  const double amplitude = 0.002;  // m, initial lateral offset of the wheel reference point
  const qc::ContactGeometryTable& table = model.track.wheel_rail->table();
  qc::ContactGeometry plus, minus, centre;
  table.lookup(amplitude, plus);
  table.lookup(-amplitude, minus);
  table.lookup(0.0, centre);
  out.equivalent_conicity =
      (plus[qc::kTreadZone].rolling_radius - minus[qc::kTreadZone].rolling_radius) / (2 * amplitude);
  out.r0 = centre[qc::kTreadZone].rolling_radius;
  out.b0 = model.train.half_spacing;
  out.klingel = 2 * M_PI * std::sqrt(out.r0 * out.b0 / out.equivalent_conicity);
  out.klingel_nominal = 2 * M_PI * std::sqrt(out.r0 * out.b0 / conicity);

  // Initial state: the first wheelset displaced laterally so that its left
  // wheel sits at d_y = +amplitude (the right one at −amplitude), with the
  // roll and vertical position at which both wheels keep their static approach
  // on the cone — otherwise the start would be a vertical impact. Yaw and all
  // velocities zero: the crest of the kinematic sine. Fixed point on the
  // geometry (d_y depends on the roll through r0·roll).
  const auto& train = model.train;
  int wheelset = -1;
  for (size_t b = 0; b < train.bodies.size(); ++b)
    if (train.bodies[b].name == "car1.wheelset1") wheelset = static_cast<int>(b);
  EXPECT_GE(wheelset, 0);
  if (wheelset < 0) return out;
  const auto& dof = train.bodies[wheelset].dof;
  const int iy = dof[quakerail::vehicle::kLateral], iz = dof[quakerail::vehicle::kVertical],
            iroll = dof[quakerail::vehicle::kRoll];
  Eigen::VectorXd position = Eigen::VectorXd::Zero(train.dof_count), velocity = Eigen::VectorXd::Zero(train.dof_count);
  const double r0 = train.wheel_radius, b0 = train.half_spacing;
  double roll = 0.0, z = 0.0;
  for (int it = 0; it < 20; ++it) {
    qc::ContactGeometry left, right;
    table.lookup(amplitude, left);    // left wheel, field-positive d_y = +a
    table.lookup(-amplitude, right);  // right wheel, d_y = −a
    // Touching at the static approach: z + s·b0·φ = rise − s·φ·η_c (wheel_rail.cpp, δ_Z).
    const double rise_l = left[qc::kTreadZone].rise, eta_l = left[qc::kTreadZone].lateral_position;
    const double rise_r = right[qc::kTreadZone].rise, eta_r = right[qc::kTreadZone].lateral_position;
    // left:  z + φ(b0 + η_l) = rise_l ;  right: z − φ(b0 + η_r) = rise_r
    roll = (rise_l - rise_r) / (2 * b0 + eta_l + eta_r);
    z = rise_l - roll * (b0 + eta_l);
  }
  position[iy] = amplitude - r0 * roll;
  position[iz] = z;
  position[iroll] = roll;
  qs::Simulation sim(model);
  sim.set_initial_state(position, velocity);
  const qs::RunResult result = sim.run();
  EXPECT_EQ(result.status, qs::RunStatus::Completed) << result.message;
  for (const auto& e : sim.events())
    if (e.kind == quakerail::solver::EventKind::FlangeContact || e.kind == quakerail::solver::EventKind::Derailment) out.flange_contact = true;

  // Zero crossings of the wheelset's lateral displacement (linear interpolation).
  const auto& h = sim.history();
  const int ct = h.channel_index("time"), cy = h.channel_index("car1.wheelset1.y");
  std::vector<double> crossings, half_wave_peaks;
  double running_peak = 0.0;
  for (size_t r = 0; r + 1 < h.rows(); ++r) {
    const double y0 = h.value(r, cy), y1 = h.value(r + 1, cy);
    running_peak = std::max(running_peak, std::abs(y0));
    if ((y0 < 0.0) != (y1 < 0.0)) {
      const double t0 = h.value(r, ct), t1 = h.value(r + 1, ct);
      crossings.push_back(t0 + (t1 - t0) * y0 / (y0 - y1));
      half_wave_peaks.push_back(running_peak);
      running_peak = 0.0;
    }
  }
  out.crossings = static_cast<int>(crossings.size());
  if (crossings.size() >= 3) {
    // Mean period from the first to the last crossing (each half-wave is half a period).
    const double period = 2 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
    out.wavelength = train.speed * period;
    out.amplitude_first = half_wave_peaks[1];
    out.amplitude_last = half_wave_peaks.back();
  }
  return out;
}

}  // namespace

// docs/validation.md B1. Source: Klingel (1883); e.g. Wickens, Fundamentals of Rail
// Vehicle Dynamics, §2; Iwnicki (ed.), Handbook of Railway Vehicle Dynamics:
// the kinematic wavelength of a free coned wheelset, λ = 2π·sqrt(r0·b0/λ_eq)
// (15.92 m at λ_eq = 0.05 and 7.96 m at 0.20 with r0 = 0.43 m, b0 = 0.7465 m).
// Tolerance 3% (docs/validation.md B: the nonlinear wheelset with inertia, spin
// creep and the gravitational stiffness of a cone on a crowned rail deviates
// slightly from Klingel's linear kinematic result).
//
// Set-up: the default car with <wheel profile="conical" conicity="…"/> at
// 18 km/h (5 m/s: the kinematic frequency is 0.3–0.6 Hz, where the wheelset's
// inertia forces are a few per mil of its creep forces), and its primary
// suspension made very soft in x and y (1 kN/m per axle box, no lateral
// primary damping) so that the wheelsets are held neither laterally nor in yaw:
// 2·1 kN/m·(1 m)² = 2 kN·m/rad of yaw stiffness against a creep yaw stiffness
// of the order of 2·f11·b0²/r0·λ_eq ≈ 1e6 N·m/rad. The vertical primary
// springs stay: they carry the static load and do not act laterally.
// The first wheelset starts 2 mm off-centre at rest (Simulation::set_initial_state);
// the wavelength is V times the mean period between the zero crossings of its
// lateral displacement over the run.
//
// Conicity compared with: the equivalent conicity of the cone on the JIS60 rail
// from the contact table at the 2 mm amplitude (the honest comparison — the
// contact code uses the profiles), together with the table's r0 and b0; the
// nominal cone slope's value is printed beside it.
namespace {

void check_klingel(const std::string& method) {
  struct Case {
    double conicity, reference_wavelength, duration;
  };
  // Durations: about four kinematic periods at 5 m/s.
  const Case cases[] = {{0.05, 15.92, 13.0}, {0.20, 7.96, 7.0}};
  for (const Case& c : cases) {
    const KlingelRun run = run_klingel(c.conicity, c.duration, method);
    std::printf("B1 (%s) conicity %.2f: lambda_eq (table, 2 mm) = %.5f, r0 = %.5f m, b0 = %.5f m; Klingel %.3f m "
                "(nominal cone %.3f m, reference %.2f m); measured %.3f m from %d zero crossings, error %+.2f%%; "
                "|y| first half-wave %.3f mm, last %.3f mm\n",
                method.c_str(), c.conicity, run.equivalent_conicity, run.r0, run.b0, run.klingel, run.klingel_nominal,
                c.reference_wavelength, run.wavelength, run.crossings, 100 * (run.wavelength / run.klingel - 1),
                1e3 * run.amplitude_first, 1e3 * run.amplitude_last);
    // The closed form with r0 = 0.43 m, b0 = 0.7465 m reproduces the reference wavelengths
    // 15.92 and 7.96 m (docs/validation.md B1, the values with b0 = 0.7465) to their rounding.
    EXPECT_NEAR(2 * M_PI * std::sqrt(0.43 * 0.7465 / c.conicity), c.reference_wavelength, 0.005);
    ASSERT_GE(run.crossings, 6) << "conicity " << c.conicity;
    EXPECT_FALSE(run.flange_contact) << "the 2 mm motion must stay on the tread";
    char id[96];
    std::snprintf(id, sizeof id, "B1 (%s) Klingel wavelength, cone λ = %.2f", method.c_str(), c.conicity);
    quakerail::testing::expect_case({"B", id, run.klingel, run.wavelength, "m", 0.03, true,
                                     quakerail::testing::Reference::ClosedForm,
                                     "Klingel (1883), 2π·sqrt(r0·b0/λ_eq), b0 and λ_eq of the cone on JIS 60"});
  }
}

}  // namespace

TEST(VehicleValidation, B1KlingelKinematicWavelength) { check_klingel("newmark"); }

// The same with the rigid-body engine (engine/bullet).
TEST(VehicleValidation, B1KlingelKinematicWavelengthBullet) { check_klingel("bullet"); }
