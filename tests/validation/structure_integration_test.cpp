// Validation of modal time integration (exact piecewise-linear and Newmark) and of
// the hysteresis laws of the nonlinear spring.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "structure/hysteresis.hpp"
#include "structure/modal_integration.hpp"
#include "support/validation_record.hpp"

namespace qs = quakerail::structure;
using quakerail::testing::expect_case;
using quakerail::testing::Reference;

namespace {
Eigen::VectorXd one(double v) { return Eigen::VectorXd::Constant(1, v); }
}  // namespace

// Source: Chopra, Dynamics of Structures, §3.2 and §4.8: an SDOF (f = 2 Hz,
// ζ = 5 %) from rest under the half-sine p = 10 sin(Ωt), Ω = π/0.6 s, then free:
// the closed-form harmonic response, its free vibration after 0.6 s. The exact
// scheme sees the load's linear interpolant at Δt = 1e-3 s, on average
// p·(1 − Δt²Ω²/12) = p·(1 − 2.3e-6) (the chord of a sine): tolerance 1e-5 of
// max|q|. Newmark at Δt/50 on the same interpolant differs from it by its
// period error, ω·t·(ωΔt)²/12 ≈ 1e-7 over the 1.5 s: bound 2e-7.
TEST(StructureExactIntegration, HalfSinePulseAgainstTheClosedFormAndNewmark) {
  const double omega = 2.0 * M_PI * 2.0, zeta = 0.05, big_omega = M_PI / 0.6, p0 = 10.0, duration = 0.6;
  const Eigen::VectorXd w2 = one(omega * omega), c = one(2 * zeta * omega);
  const auto load = [&](double t) { return t <= duration ? p0 * std::sin(big_omega * t) : 0.0; };
  // Closed form (unit mass, k = ω²): steady state C sin Ωt + D cos Ωt plus the
  // transient that starts it at rest.
  const double wd = omega * std::sqrt(1 - zeta * zeta), beta = big_omega / omega;
  const double den = std::pow(1 - beta * beta, 2) + std::pow(2 * zeta * beta, 2);
  const double cs = p0 / (omega * omega) * (1 - beta * beta) / den, ds = -p0 / (omega * omega) * 2 * zeta * beta / den;
  const double ah = -ds, bh = (zeta * omega * ah - cs * big_omega) / wd;
  const auto forced = [&](double t, double* velocity) {
    const double e = std::exp(-zeta * omega * t), co = std::cos(wd * t), si = std::sin(wd * t);
    if (velocity)
      *velocity = e * (-zeta * omega * (ah * co + bh * si) + wd * (-ah * si + bh * co)) +
                  big_omega * (cs * std::cos(big_omega * t) - ds * std::sin(big_omega * t));
    return e * (ah * co + bh * si) + cs * std::sin(big_omega * t) + ds * std::cos(big_omega * t);
  };
  double v_end = 0;
  const double q_end = forced(duration, &v_end);
  const auto closed_form = [&](double t) {
    if (t <= duration) return forced(t, nullptr);
    const double tau = t - duration;
    return std::exp(-zeta * omega * tau) *
           (q_end * std::cos(wd * tau) + (v_end + zeta * omega * q_end) / wd * std::sin(wd * tau));
  };
  const double dt = 1e-3;
  qs::ExactModalIntegrator exact(w2, c, dt);
  const int substeps = 50;
  qs::NewmarkModalIntegrator newmark(w2, c, dt / substeps);
  Eigen::VectorXd q = one(0), v = one(0), qn = one(0), vn = one(0), an = one(load(0.0));
  Eigen::VectorXd f0(1), f1(1);
  double max_difference = 0, max_newmark_difference = 0, max_q = 0;
  for (int n = 0; n < 1500; ++n) {
    const double t0 = n * dt, t1 = (n + 1) * dt;
    f0(0) = load(t0);
    f1(0) = load(t1);
    exact.step(q, v, f0, f1);
    for (int s = 1; s <= substeps; ++s) {
      Eigen::VectorXd fs = one(f0(0) + (f1(0) - f0(0)) * s / substeps);
      newmark.step(qn, vn, an, fs);
    }
    max_difference = std::max(max_difference, std::abs(q(0) - closed_form(t1)));
    max_newmark_difference = std::max(max_newmark_difference, std::abs(q(0) - qn(0)));
    max_q = std::max(max_q, std::abs(closed_form(t1)));
  }
  expect_case({"C-integration", "C exact modal integration, half-sine pulse, Δt = 1e-3 s: largest error / peak q",
               0.0, max_difference / max_q, "", 1e-5, false, Reference::ClosedForm,
               "SDOF under a half-sine pulse (Chopra §3.2, §4.8)", 2});
  EXPECT_LT(max_newmark_difference / max_q, 2e-7);
}

// Source: closed form for a step load on an SDOF, q = F/ω² [1 − e^{−ζωt}(cos ω_d t
// + ζω/ω_d sin ω_d t)]. Δt = 1e-6 s, 10⁶ steps (ω Δt = 6.3e-5, where the textbook
// closed-form coefficients lose most digits). Tolerance 1e-9 relative to F/ω².
TEST(StructureExactIntegration, StaticLoadConvergesWithoutDrift) {
  const double omega = 2.0 * M_PI * 10.0, zeta = 0.2, force = 3.0;
  qs::ExactModalIntegrator exact(one(omega * omega), one(2 * zeta * omega), 1e-6);
  Eigen::VectorXd q = one(0), v = one(0), f = one(force);
  for (int n = 0; n < 1000000; ++n) exact.step(q, v, f, f);
  const double t = 1.0, wd = omega * std::sqrt(1 - zeta * zeta);
  const double expected =
      force / (omega * omega) * (1 - std::exp(-zeta * omega * t) * (std::cos(wd * t) + zeta * omega / wd * std::sin(wd * t)));
  const double static_value = force / (omega * omega);
  std::printf("[drift, static] q(1 s) = %.15e, closed form %.15e, F/w^2 = %.15e\n", q(0), expected, static_value);
  // 1e-9: 10⁶ steps of rounding (≈ 10⁶·ε = 2e-10) with a factor 5.
  expect_case({"C-integration", "C exact integration, step load, Δt = 1e-6 s, 10⁶ steps: q(1 s) / (F/ω²)",
               expected / static_value, q(0) / static_value, "", 1e-9, false, Reference::ClosedForm,
               "SDOF step response (Chopra §4.3)", 10});
  EXPECT_NEAR(q(0), static_value, 1e-5 * static_value);  // e^{-ζωt} = 3.5e-6 left of the transient
}

// Free vibration, undamped: q = cos ωt must keep its amplitude over 10⁶ steps of
// 1e-6 s (ten periods). Tolerance 1e-9 on amplitude and phase.
TEST(StructureExactIntegration, FreeVibrationKeepsAmplitude) {
  const double omega = 2.0 * M_PI * 10.0;
  qs::ExactModalIntegrator exact(one(omega * omega), one(0.0), 1e-6);
  Eigen::VectorXd q = one(1.0), v = one(0.0), f = one(0.0);
  for (int n = 0; n < 1000000; ++n) exact.step(q, v, f, f);
  const double amplitude = std::sqrt(q(0) * q(0) + v(0) * v(0) / (omega * omega));
  std::printf("[drift, free] amplitude after 1e6 steps = %.15f, q = %.15f (exact %.15f)\n", amplitude, q(0),
              std::cos(omega * 1.0));
  expect_case({"C-integration", "C exact integration, free vibration, 10⁶ steps of 1e-6 s: amplitude", 1.0, amplitude,
               "", 1e-9, false, Reference::ClosedForm, "undamped free vibration q = cos ωt", 12});
  EXPECT_NEAR(q(0), std::cos(omega * 1.0), 1e-9);
}

// Rigid-body mode (ω = 0) and over-/critically damped modes: exact against the
// closed forms for a constant load F over one long and many short steps.
TEST(StructureExactIntegration, RigidBodyAndOverdampedModes) {
  const double force = 2.0;
  {
    qs::ExactModalIntegrator rigid(one(0.0), one(0.0), 1e-3);
    Eigen::VectorXd q = one(0.5), v = one(0.1), f = one(force);
    for (int n = 0; n < 1000; ++n) rigid.step(q, v, f, f);
    EXPECT_NEAR(q(0), 0.5 + 0.1 + 0.5 * force, 1e-12);
    EXPECT_NEAR(v(0), 0.1 + force, 1e-12);
  }
  for (double zeta : {1.0, 3.0}) {
    const double omega = 5.0;
    for (double dt : {1e-5, 0.5}) {  // series and exponential branches
      qs::ExactModalIntegrator mode(one(omega * omega), one(2 * zeta * omega), dt);
      Eigen::VectorXd q = one(0), v = one(0), f = one(force);
      const int steps = static_cast<int>(std::lround(2.0 / dt));
      for (int n = 0; n < steps; ++n) mode.step(q, v, f, f);
      double expected;
      const double t = 2.0;
      if (zeta == 1.0) {
        expected = force / (omega * omega) * (1 - std::exp(-omega * t) * (1 + omega * t));
      } else {
        const double s = omega * std::sqrt(zeta * zeta - 1), a = zeta * omega;
        expected = force / (omega * omega) * (1 - std::exp(-a * t) * (std::cosh(s * t) + a / s * std::sinh(s * t)));
      }
      EXPECT_NEAR(q(0), expected, 1e-10 * force / (omega * omega)) << "zeta " << zeta << " dt " << dt;
    }
  }
}

// Source: docs/validation.md D1, Newmark average acceleration period elongation
// T̄/T = ωΔt / (2 atan(ωΔt/2)): Δt/T = 0.05 → 1.00817, 0.10 → 1.03207, 0.20 → 1.12003.
// Measured from the discrete solution: an undamped free vibration satisfies
// q_{n+1} + q_{n−1} = 2 cos(φ) q_n with φ = 2π Δt / T̄. Tolerance 1e-5 (table rounding).
TEST(StructureNewmark, PeriodElongation) {
  const double omega = 2.0 * M_PI, period = 1.0;
  const double table[3][2] = {{0.05, 1.00817}, {0.10, 1.03207}, {0.20, 1.12003}};
  for (const auto& row : table) {
    const double dt = row[0] * period;
    qs::NewmarkModalIntegrator newmark(one(omega * omega), one(0.0), dt);
    Eigen::VectorXd q = one(1.0), v = one(0.3), a = one(-omega * omega), f = one(0.0);
    const double q0 = q(0);
    newmark.step(q, v, a, f);
    const double q1 = q(0);
    newmark.step(q, v, a, f);
    const double q2 = q(0);
    const double phase = std::acos((q2 + q0) / (2.0 * q1));
    const double elongation = 2.0 * M_PI * dt / phase / period;
    const double wdt = omega * dt;
    EXPECT_NEAR(elongation, wdt / (2 * std::atan(wdt / 2)), 1e-12) << "dt/T " << row[0];
    EXPECT_NEAR(elongation, row[1], 1e-5) << "dt/T " << row[0];
  }
}

// Source: docs/validation.md D2 (Chopra's half-sine pulse, Newmark average acceleration,
// Δt = 0.1 s): m = 0.2533, k = 10, ζ = 0.05, p = 10 sin(πt/0.6) for t ≤ 0.6 s.
// In modal form f = p/m. Tolerance 1e-4 in.
TEST(StructureNewmark, ChopraHalfSinePulse) {
  const double m = 0.2533, k = 10.0, zeta = 0.05, omega = std::sqrt(k / m);
  qs::NewmarkModalIntegrator newmark(one(omega * omega), one(2 * zeta * omega), 0.1);
  const auto p = [](double t) { return t <= 0.6 + 1e-12 ? 10.0 * std::sin(M_PI * t / 0.6) : 0.0; };
  Eigen::VectorXd q = one(0), v = one(0), a = one(p(0) / m);
  const double expected[] = {0.04367, 0.23262, 0.61207, 1.08254, 1.43095, 1.42308, 0.96218, 0.19078};
  for (int n = 1; n <= 8; ++n) {
    newmark.step(q, v, a, one(p(0.1 * n) / m));
    EXPECT_NEAR(q(0), expected[n - 1], 1e-4) << "t = " << 0.1 * n;
  }
}

// Source: closed form for the bilinear kinematic-hardening loop: a symmetric cycle
// of amplitude d_a > d_y dissipates E = 4 f_y (1 − r)(d_a − d_y) (area of the
// parallelogram). Tolerance 1e-9 relative (the loop is piecewise linear).
TEST(StructureHysteresis, BilinearEnergyPerCycle) {
  qs::HysteresisParameters p;
  p.kind = qs::HysteresisKind::bilinear;
  p.initial_stiffness = 2e8;
  p.yield_force = 1e6;
  p.post_yield_ratio = 0.1;
  qs::HysteresisSpring spring(p);
  const double dy = p.yield_deformation(), amplitude = 4.0 * dy;
  // Load to +d_a, then three full cycles; integrate f dd with the trapezoid rule
  // (exact on each linear piece when the steps hit the corners; fine steps here).
  const int steps_per_quarter = 4000;
  double d = 0, f = 0;
  const auto move_to = [&](double target, double* energy) {
    const double start = d;
    for (int s = 1; s <= steps_per_quarter; ++s) {
      const double next = start + (target - start) * s / steps_per_quarter;
      const double f_next = spring.trial(next).force;
      spring.commit();
      if (energy) *energy += 0.5 * (f + f_next) * (next - d);
      d = next;
      f = f_next;
    }
  };
  move_to(amplitude, nullptr);
  const double expected = 4 * p.yield_force * (1 - p.post_yield_ratio) * (amplitude - dy);
  for (int cycle = 0; cycle < 3; ++cycle) {
    double energy = 0;
    move_to(-amplitude, &energy);
    move_to(amplitude, &energy);
    // The trapezoid rule errs only at the loop's four corners, by about
    // k0(1−r)·s²/8 each (s the step, d_a/2000): 1.7e-7 of E; bound 1e-6.
    expect_case({"C-integration", "C bilinear spring, energy per cycle " + std::to_string(cycle + 1), expected, energy,
                 "J", 1e-6, true, Reference::ClosedForm, "4·f_y(1−r)(d_a−d_y), the loop's area", 6});
  }
}

// Takeda-type loop: cycles of growing amplitude; the unloading stiffness must fall
// as k0 (d_y/d_max)^α (Otani 1974) and the loops must dissipate energy; the peak
// force of a repeated cycle returns to the skeleton (peak-oriented reloading).
TEST(StructureHysteresis, TakedaStiffnessDegrades) {
  qs::HysteresisParameters p;
  p.kind = qs::HysteresisKind::takeda;
  p.initial_stiffness = 2e8;
  p.yield_force = 1e6;
  p.post_yield_ratio = 0.05;
  p.unloading_exponent = 0.4;
  qs::HysteresisSpring spring(p);
  const double dy = p.yield_deformation();
  double d = 0, f = 0;
  const auto move_to = [&](double target, double* energy) {
    const int steps = 2000;
    const double start = d;
    for (int s = 1; s <= steps; ++s) {
      const double next = start + (target - start) * s / steps;
      const double f_next = spring.trial(next).force;
      spring.commit();
      if (energy) *energy += 0.5 * (f + f_next) * (next - d);
      d = next;
      f = f_next;
    }
  };
  double previous_unloading = p.initial_stiffness;
  for (double ductility : {2.0, 4.0, 8.0}) {
    move_to(ductility * dy, nullptr);
    const double skeleton = p.yield_force + p.post_yield_ratio * p.initial_stiffness * (ductility - 1) * dy;
    EXPECT_NEAR(f, skeleton, 1e-6 * skeleton);
    // Unloading stiffness from the trial tangent just after the reversal.
    const auto response = spring.trial(d - 1e-3 * dy);
    spring.revert();
    const double expected_unloading = p.initial_stiffness * std::pow(1.0 / ductility, p.unloading_exponent);
    EXPECT_NEAR(response.tangent, expected_unloading, 1e-9 * expected_unloading);
    EXPECT_LT(response.tangent, previous_unloading);
    previous_unloading = response.tangent;
    double energy = 0;
    move_to(-ductility * dy, &energy);
    move_to(ductility * dy, &energy);
    EXPECT_GT(energy, 0.0);
    EXPECT_NEAR(f, skeleton, 1e-6 * skeleton);  // returns to the previous peak
    std::printf("[takeda] ductility %.0f: unloading stiffness %.4e N/m (k0 %.1e), loop energy %.4e J\n", ductility,
                response.tangent, p.initial_stiffness, energy);
  }
}
