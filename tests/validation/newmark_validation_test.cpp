// Validation of the pure-modal solver's time integration
// (engine/solver/newmark.{hpp,cpp}: Newmark-β average acceleration with
// iteration on the total force) on single-degree-of-freedom systems with
// closed-form or published answers (docs/validation.md D, cases D1, D2).
//
// The integrator solves M ẍ = Q(t, x, ẋ) with Q the TOTAL force; here
// Q = p(t) − c ẋ − k x. Its reference matrices (C_ref, K_ref) only speed up the
// iteration and cancel at convergence, so every case runs twice:
//  - "reference": C_ref = c, K_ref = k (the effective matrix is exact, the
//    first iterate is already the Newmark solution);
//  - "zero reference": C_ref = K_ref = 0 (all of c, k is iterated on: the
//    fixed-point path, and the Newton fallback when it is slow).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "newmark/newmark.hpp"
#include "support/validation_record.hpp"

using quakerail::solver::NewmarkIntegrator;
using quakerail::solver::NewmarkSettings;
using quakerail::solver::StepReport;

namespace {

/// m ẍ + c ẋ + k x = p(t) as the integrator sees it.
struct Sdof {
  double mass = 1.0, damping = 0.0, stiffness = 1.0;
  std::function<double(double)> load = [](double) { return 0.0; };
};

enum class Reference { True, Zero };
const char* name(Reference r) { return r == Reference::True ? "reference = true c, k" : "reference = 0"; }

struct History {
  std::vector<double> time, position, velocity;
  int max_iterations = 0;
  long subdivided_steps = 0;
};

/// Integrates `steps` steps from (x0, v0) and returns the samples at every step.
History integrate(const Sdof& s, Reference reference, NewmarkSettings settings, double x0, double v0, long steps) {
  const Eigen::VectorXd mass = Eigen::VectorXd::Constant(1, s.mass);
  const double c_ref = reference == Reference::True ? s.damping : 0.0;
  const double k_ref = reference == Reference::True ? s.stiffness : 0.0;
  NewmarkIntegrator integrator(mass, Eigen::MatrixXd::Constant(1, 1, c_ref), Eigen::MatrixXd::Constant(1, 1, k_ref),
                               settings);
  const NewmarkIntegrator::ForceFunction force = [&s](double t, double, const Eigen::VectorXd& x,
                                                      const Eigen::VectorXd& v, Eigen::VectorXd& q) {
    q.resize(1);
    q[0] = s.load(t) - s.damping * v[0] - s.stiffness * x[0];
  };
  double t = 0.0;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, x0), v = Eigen::VectorXd::Constant(1, v0), a(1);
  integrator.initial_acceleration(t, x, v, a, force);
  History h;
  h.time.reserve(steps + 1);
  h.position.reserve(steps + 1);
  h.velocity.reserve(steps + 1);
  h.time.push_back(t);
  h.position.push_back(x[0]);
  h.velocity.push_back(v[0]);
  for (long n = 0; n < steps; ++n) {
    const StepReport r = integrator.step(t, x, v, a, force, [] {});
    EXPECT_TRUE(r.converged) << "step " << n;
    if (!r.converged) break;
    h.max_iterations = std::max(h.max_iterations, r.iterations);
    if (r.subdivisions > 0) ++h.subdivided_steps;
    h.time.push_back(t);
    h.position.push_back(x[0]);
    h.velocity.push_back(v[0]);
  }
  return h;
}

/// Mean period from the zero crossings of the sampled motion (linear
/// interpolation between samples).
double mean_period_from_zero_crossings(const History& h, int* crossings) {
  std::vector<double> t;
  for (size_t i = 0; i + 1 < h.position.size(); ++i) {
    const double u0 = h.position[i], u1 = h.position[i + 1];
    if ((u0 < 0.0) != (u1 < 0.0)) t.push_back(h.time[i] + (h.time[i + 1] - h.time[i]) * u0 / (u0 - u1));
  }
  *crossings = static_cast<int>(t.size());
  if (t.size() < 3) return 0.0;
  return 2.0 * (t.back() - t.front()) / static_cast<double>(t.size() - 1);
}

}  // namespace

// docs/validation.md D1. Source: the period elongation of the trapezoidal
// (average-acceleration) rule, T̄/T = ωΔt / (2·atan(ωΔt/2)) (e.g. Hughes, The
// Finite Element Method, §9.3; Chopra, Dynamics of Structures, §5.5); table
// values 1.00817, 1.03207, 1.12003 at Δt/T = 0.05, 0.10, 0.20.
//
// Undamped SDOF, m = 1 kg, k = 4π² N/m (T = 1 s), u(0) = 1 m, u̇(0) = 0, run
// for 5000 periods. T̄ is measured from the zero crossings: each crossing's
// linear interpolation errs by less than 0.01·T at Δt/T = 0.2 (less at the
// smaller steps), and only the first and last crossing enter the mean, so the
// measurement error of T̄/T is below 2·0.01/5000 = 4e-6.
// Tolerance on T̄/T: 1e-5 against the closed form (measurement error plus a
// margin); the closed form itself must match the table to its rounding, 5e-6.
//
// No amplitude decay: the average-acceleration rule conserves the energy
// E = ½ m u̇² + ½ k u² of a linear undamped system exactly, so E must stay at
// E(0) over the 5000 periods, up to what the iteration leaves:
//  - reference = true c, k: the first iterate is the Newmark solution, E is
//    conserved to round-off (measured ≤ 8e-13): tolerance 1e-11 relative;
//  - reference = 0: the fixed point x ← x − (a0·m)⁻¹·R(x) contracts by
//    ρ = (ωΔt)²/4 per iteration and stops when the change falls below
//    tol·|Δx|, leaving an error of about ρ/(1−ρ)·tol·|Δx| per step, of one sign;
//    over N steps E can drift by about N·2·tol·ρ/(1−ρ)·ωΔt, which is 1.6e-7 at
//    Δt/T = 0.05 (the largest N) with tol = 1e-10 (measured 5.4e-8): tolerance
//    3e-7 relative, about twice the estimate.
// The iteration tolerance is set to 1e-10 here: with the default 1e-7 the same
// estimate gives a drift of the order of 1e-4 on the fixed-point path over
// these 1e5 steps (measured 0.9e-4 and 1.6e-4 at Δt/T = 0.05 and 0.10), which
// is the iteration's error, not the scheme's. D2 runs the default settings.
TEST(NewmarkValidation, D1PeriodElongationAndNoAmplitudeDecay) {
  struct Case {
    double step_ratio, table;
  };
  const Case cases[] = {{0.05, 1.00817}, {0.10, 1.03207}, {0.20, 1.12003}};
  const double period = 1.0, omega = 2.0 * M_PI / period;
  Sdof s;
  s.mass = 1.0;
  s.stiffness = omega * omega;
  const double periods = 5000;
  for (const Case& c : cases) {
    const double dt = c.step_ratio * period;
    const double closed_form = omega * dt / (2.0 * std::atan(omega * dt / 2.0));
    EXPECT_NEAR(closed_form, c.table, 5e-6) << "closed form vs the D1 table at dt/T = " << c.step_ratio;
    for (Reference reference : {Reference::True, Reference::Zero}) {
      NewmarkSettings settings;
      settings.time_step = dt;
      settings.tolerance = 1e-10;
      const long steps = std::lround(periods / c.step_ratio);
      const History h = integrate(s, reference, settings, 1.0, 0.0, steps);
      ASSERT_EQ(static_cast<long>(h.position.size()), steps + 1);
      int crossings = 0;
      const double ratio = mean_period_from_zero_crossings(h, &crossings) / period;
      const double energy0 = 0.5 * s.stiffness;
      double worst_energy_change = 0.0;
      for (size_t i = 0; i < h.position.size(); ++i) {
        const double e = 0.5 * s.mass * h.velocity[i] * h.velocity[i] + 0.5 * s.stiffness * h.position[i] * h.position[i];
        worst_energy_change = std::max(worst_energy_change, std::abs(e / energy0 - 1.0));
      }
      std::printf("D1 dt/T = %.2f (%s): T'/T expected %.6f (table %.5f), measured %.6f from %d crossings, "
                  "error %.2e; max |E/E0 - 1| = %.2e; max iterations %d, subdivided steps %ld\n",
                  c.step_ratio, name(reference), closed_form, c.table, ratio, crossings, ratio - closed_form,
                  worst_energy_change, h.max_iterations, h.subdivided_steps);
      EXPECT_EQ(h.subdivided_steps, 0);
      EXPECT_GE(crossings, static_cast<int>(2 * periods / closed_form) - 2);
      using quakerail::testing::expect_case;
      char id[128];
      std::snprintf(id, sizeof id, "D1 period elongation T̄/T, Δt/T = %.2f (table %.5f), %s", c.step_ratio, c.table,
                    name(reference));
      expect_case({"D", id, closed_form, ratio, "", 1e-5, false, quakerail::testing::Reference::ClosedForm,
                   "ωΔt/(2·atan(ωΔt/2)) (Hughes §9.3; Chopra §5.5)", 7});
      std::snprintf(id, sizeof id, "D1 largest energy change E/E0 − 1 over 5000 periods, Δt/T = %.2f, %s", c.step_ratio,
                    name(reference));
      expect_case({"D", id, 0.0, worst_energy_change, "", reference == Reference::True ? 1e-11 : 3e-7, false,
                   quakerail::testing::Reference::ClosedForm, "the trapezoidal rule conserves E exactly", 2});
    }
  }
}

// docs/validation.md D2. Source: Chopra, Dynamics of Structures, Example 5.3
// (Newmark average acceleration, the half-sine pulse of Example 5.1); the
// expected values (listed in docs/validation.md D) were re-computed from the
// example's data, not copied from the book.
// m = 0.2533 kip·s²/in, k = 10 kip/in, ζ = 0.05 (c = 2ζ·sqrt(k m)),
// p = 10·sin(πt/0.6) kip for t ≤ 0.6 s and 0 after (the sine is cut at 0.6 s),
// u(0) = u̇(0) = 0, Δt = 0.1 s. Units are the example's (kip, in, s): the
// integrator is unit-agnostic. Tolerance 1e-5 in on u, twice the rounding of
// the five decimals typed (measured ≤ 4.5e-6 in), with the integrator's default
// iteration settings.
TEST(NewmarkValidation, D2ChopraHalfSinePulse) {
  Sdof s;
  s.mass = 0.2533;
  s.stiffness = 10.0;
  s.damping = 2.0 * 0.05 * std::sqrt(s.stiffness * s.mass);
  s.load = [](double t) { return t <= 0.6 ? 10.0 * std::sin(M_PI * t / 0.6) : 0.0; };
  const double expected[8] = {0.04367, 0.23262, 0.61207, 1.08254, 1.43095, 1.42308, 0.96218, 0.19078};
  for (Reference reference : {Reference::True, Reference::Zero}) {
    NewmarkSettings settings;
    settings.time_step = 0.1;
    const History h = integrate(s, reference, settings, 0.0, 0.0, 8);
    ASSERT_EQ(h.position.size(), 9u);
    for (int i = 0; i < 8; ++i) {
      std::printf("D2 (%s): t = %.1f s  u expected %.5f in, got %.5f in, error %+.1e\n", name(reference),
                  h.time[i + 1], expected[i], h.position[i + 1], h.position[i + 1] - expected[i]);
      EXPECT_NEAR(h.time[i + 1], 0.1 * (i + 1), 1e-12);
      char id[96];
      std::snprintf(id, sizeof id, "D2 Chopra half-sine, u at %.1f s, %s", 0.1 * (i + 1), name(reference));
      quakerail::testing::expect_case({"D", id, expected[i], h.position[i + 1], "in", 1e-5, false,
                                       quakerail::testing::Reference::Published,
                                       "Chopra, Dynamics of Structures, Example 5.3 (its data, recomputed to 5 decimals)",
                                       5});
    }
    EXPECT_EQ(h.subdivided_steps, 0) << name(reference);
  }
}
