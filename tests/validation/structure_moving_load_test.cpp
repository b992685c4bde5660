// Moving loads on a flexible bridge (docs/validation.md C, cases C4–C6), through the same
// pieces the train solver couples: the modal basis, the rail line's shape rows
// (RailLine::shape_rows, as in solver/forces.cpp) and the integrators — the
// exact piecewise-linear modal scheme for forces (C4, C6), and the solver's
// Newmark iteration for the sprung mass (C5), where the vehicle and the modes are
// unknowns of one system as in a coupled run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "newmark/newmark.hpp"
#include "structure/generators.hpp"
#include "support/validation_record.hpp"
#include "structure/modal.hpp"
#include "structure/modal_integration.hpp"

namespace qs = quakerail::structure;
using qs::Dof;

namespace {

// The beam of case C4 (docs/validation.md C): L = 25 m, E = 2.87e9 Pa, I = 2.90 m⁴, m = 2303 kg/m.
constexpr double kLength = 25.0, kE = 2.87e9, kI = 2.90, kMassPerLength = 2303.0;
constexpr int kElements = 40;

struct Bridge {
  qs::StructureModel model;
  qs::ModalBasis basis;
  std::unique_ptr<qs::RailLine> rail;
  int midspan = 0;  // node index
};

Bridge c4_bridge(int modes) {
  Bridge b;
  qs::Material material{"girder", kE, 0.0, kMassPerLength, {}};
  qs::BeamSection section{"girder", 1.0, kI, kI, 2 * kI, 0.0, 0.0, false, {}};
  b.model = qs::make_beam_line(kLength, kElements, material, section);
  // Planar bending only; simply supported.
  for (int id = 1; id <= kElements + 1; ++id) b.model.add_support(id, {Dof::ux, Dof::uy, Dof::rx, Dof::rz});
  b.model.add_support(1, {Dof::uz});
  b.model.add_support(kElements + 1, {Dof::uz});
  qs::ModalAnalysisOptions options;
  options.mode_count = modes;
  b.basis = qs::modal_analysis(b.model, options);
  std::vector<int> chain;
  for (int id = 1; id <= kElements + 1; ++id) chain.push_back(id);
  b.rail = std::make_unique<qs::RailLine>(b.model, chain, Eigen::Vector3d::Zero());
  b.midspan = b.model.node_index(kElements / 2 + 1, {});
  return b;
}

double first_frequency(const Bridge& b) { return b.basis.frequencies(0); }

// Peak midspan deflection (downward positive) of the beam under loads P at
// spacing d entering at x = 0, while any load is on the span (exact modal
// integration, the load held linear over each step).
struct MovingForceResult {
  double peak_on_span = 0.0;
  double free_amplitude = 0.0;  // after the last load has left
};
MovingForceResult moving_forces(const Bridge& b, double speed, double force, int loads, double spacing,
                                double steps_per_crossing = 4000) {
  const int m = b.basis.mode_count();
  const double crossing = kLength / speed, dt = crossing / steps_per_crossing;
  qs::ExactModalIntegrator exact(b.basis.eigenvalues, Eigen::VectorXd::Zero(m), dt);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m), v = q, f0 = q, f1 = q;
  Eigen::MatrixXd rows(3, m), slope(3, m);
  const auto phi_mid = b.basis.node_shapes(b.midspan).row(2);
  auto load = [&](double t, Eigen::VectorXd& f) {
    f.setZero();
    for (int k = 0; k < loads; ++k) {
      const double s = speed * t - k * spacing;
      if (s < 0.0 || s > kLength) continue;
      b.rail->shape_rows(b.basis, s, rows, slope);
      f -= rows.row(2).transpose() * force;
    }
  };
  MovingForceResult r;
  const double on_span_until = ((loads - 1) * spacing + kLength) / speed;
  const double end = on_span_until + 3.0 / first_frequency(b);
  load(0.0, f0);
  for (long n = 0; n * dt < end; ++n) {
    load((n + 1) * dt, f1);
    exact.step(q, v, f0, f1);
    f0 = f1;
    const double w = -phi_mid.dot(q);
    if ((n + 1) * dt <= on_span_until) r.peak_on_span = std::max(r.peak_on_span, w);
    else r.free_amplitude = std::max(r.free_amplitude, std::abs(w));
  }
  return r;
}

}  // namespace

// Source: docs/validation.md C4 (Frýba, Vibration of Solids and Structures under
// Moving Loads, 1972, §1.3; values computed from the closed-form series):
// undamped, peak midspan deflection while the force is on the span over
// PL³/(48EI), α = v/(2 f1 L). 10 modes, 40 beam elements. Tolerance 0.2 %: the
// values' four digits (±0.05 %) and the modes left out.
TEST(StructureC4, FrybaMovingForce) {
  const Bridge b = c4_bridge(10);
  const double f1 = first_frequency(b), P = 100e3;
  const double static_deflection = P * std::pow(kLength, 3) / (48 * kE * kI);
  const std::pair<double, double> cases[] = {{0.1, 1.097}, {0.2, 1.065}, {0.3, 1.411}, {0.5, 1.705}, {0.62, 1.732}};
  for (const auto& [alpha, expected] : cases) {
    const double speed = alpha * 2 * f1 * kLength;
    const double got = moving_forces(b, speed, P, 1, 0.0).peak_on_span / static_deflection;
    char id[80];
    std::snprintf(id, sizeof id, "C4 Frýba moving force, α = %.2f: peak midspan / (PL³/48EI)", alpha);
    quakerail::testing::expect_case({"C4", id, expected, got, "", 0.002, true,
                                     quakerail::testing::Reference::Published,
                                     "Frýba (1972) §1.3, closed-form series", 4});
  }
}

// Source: docs/validation.md C6: a train of equal loads at spacing d resonates the
// bridge at v = f1·d/i. A sweep of the residual free-vibration amplitude after
// 10 loads at d = 25 m peaks at the resonance speeds (i = 1, 2, 3: 430, 215,
// 143 km/h for f1 = 4.778 Hz). Tolerance: 1.5 % (the sweep step is 0.5 %).
TEST(StructureC6, ResonanceSpeedsOfALoadTrain) {
  const Bridge b = c4_bridge(6);
  const double f1 = first_frequency(b), d = 25.0;
  for (int i = 1; i <= 3; ++i) {
    const double expected = f1 * d / i;
    double best_speed = 0, best = -1;
    for (double factor = 0.90; factor <= 1.10 + 1e-9; factor += 0.005) {
      const double amplitude = moving_forces(b, factor * expected, 100e3, 10, d, 400).free_amplitude;
      if (amplitude > best) best = amplitude, best_speed = factor * expected;
    }
    quakerail::testing::expect_case({"C4", "C6 resonance speed of 10 equal loads at 25 m, i = " + std::to_string(i),
                                     3.6 * expected, 3.6 * best_speed, "km/h", 0.015, true,
                                     quakerail::testing::Reference::ClosedForm, "v = f1·d/i (Frýba 1972)", 4});
  }
}

// Source: docs/validation.md C5 (Y.-B. Yang & J.-D. Yau, J. Eng. Mech. 123 (1997)
// 1138: sprung mass Mv = 5750 kg, kv = 1595 kN/m, at 100 km/h over the C4 beam,
// undamped; values recalled, not re-checked): peak midspan deflection 2.407 mm
// (tolerance 2 %) and peak vehicle acceleration 0.148 m/s² (tolerance 5 %). The
// vehicle and the modes are solved as one system by the solver's Newmark
// iteration, the contact point moving along the rail rows.
TEST(StructureC5, YangYauSprungMass) {
  const Bridge b = c4_bridge(10);
  const int m = b.basis.mode_count(), n = 1 + m;
  const double Mv = 5750.0, kv = 1595e3, g = 9.80665, speed = 100.0 / 3.6;
  Eigen::VectorXd mass = Eigen::VectorXd::Ones(n);
  mass(0) = Mv;
  Eigen::MatrixXd stiffness = Eigen::MatrixXd::Zero(n, n), damping = stiffness;
  stiffness(0, 0) = kv;
  stiffness.diagonal().tail(m) = b.basis.eigenvalues;
  quakerail::solver::NewmarkSettings settings;
  settings.time_step = 1e-4;
  settings.tolerance = 1e-10;
  quakerail::solver::NewmarkIntegrator integrator(mass, damping, stiffness, settings);
  Eigen::MatrixXd rows(3, m), slope(3, m);
  auto force = [&](double t, double, const Eigen::VectorXd& x, const Eigen::VectorXd&, Eigen::VectorXd& Q) {
    Q.setZero();
    const double s = speed * t;
    Q.tail(m) = -b.basis.eigenvalues.cwiseProduct(x.tail(m));
    double contact = 0.0;  // rail point under the vehicle
    const bool on_span = s >= 0.0 && s <= kLength;
    if (on_span) {
      b.rail->shape_rows(b.basis, s, rows, slope);
      contact = rows.row(2).dot(x.tail(m));
    }
    const double extension = x(0) - contact;  // from the static length (the spring carries Mv·g)
    Q(0) = -kv * extension;
    if (on_span) Q.tail(m) += rows.row(2).transpose() * (-Mv * g + kv * extension);
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), v = x, a = x;
  double t = 0.0;
  integrator.initial_acceleration(t, x, v, a, force);
  const auto phi_mid = b.basis.node_shapes(b.midspan).row(2);
  double peak_deflection = 0.0, peak_acceleration = 0.0;
  while (t < kLength / speed) {
    const auto report = integrator.step(t, x, v, a, force, [] {});
    ASSERT_TRUE(report.converged) << "at t = " << t;
    peak_deflection = std::max(peak_deflection, -phi_mid.dot(x.tail(m)));
    peak_acceleration = std::max(peak_acceleration, std::abs(a(0)));
  }
  // The static deflection under Mv·g at midspan through the modes, q = Φᵀ·P/ω².
  b.rail->shape_rows(b.basis, 0.5 * kLength, rows, slope);
  const Eigen::VectorXd q_static = (rows.row(2).transpose() * (-Mv * g)).cwiseQuotient(b.basis.eigenvalues);
  const double modal_static = -phi_mid.dot(q_static);
  const double static_deflection = Mv * g * std::pow(kLength, 3) / (48 * kE * kI);
  using quakerail::testing::expect_case;
  using quakerail::testing::Reference;
  // 0.1 %: ten modes leave out ≈ 1e-4 of the static midspan deflection.
  expect_case({"C4", "C5 static midspan deflection under the vehicle's weight, 10 modes", 1e3 * static_deflection,
               1e3 * modal_static, "mm", 1e-3, true, Reference::ClosedForm, "PL³/(48EI)", 4});
  // The recalled values' printed digits: ±0.02 % and ±0.34 %.
  const char* const yang_yau = "Yang & Yau (1997), values as recalled (see text)";
  expect_case({"C4", "C5 Yang–Yau sprung mass, peak midspan deflection", 2.407, 1e3 * peak_deflection, "mm", 1e-3,
               true, Reference::Published, yang_yau, 5});
  expect_case({"C4", "C5 Yang–Yau sprung mass, peak vehicle acceleration", 0.148, peak_acceleration, "m/s²", 0.01,
               true, Reference::Published, yang_yau, 4});
}
