#pragma once
// Time integration of uncoupled modal equations
//     q̈_i + c_i q̇_i + ω_i² q_i = f_i(t),   c_i = 2 ζ_i ω_i,
// with f_i varying linearly over each step.
//
// ExactModalIntegrator: the piecewise-exact recurrence (N.C. Nigam & P.C. Jennings,
// BSSA 59 (1969) 909–922; Chopra, Dynamics of Structures, §5.2):
//   q_{n+1} = A q_n + B v_n + C f_n + D f_{n+1},  v_{n+1} = A' q_n + B' v_n + C' f_n + D' f_{n+1}.
// The coefficients come from the impulse response h (h(0) = 0, ḣ(0) = 1) and its
// integrals H1 = ∫h, H2 = ∫h s ds over the step. For small ω Δt and c Δt they are
// summed as power series (no cancellation, exact for ω = 0 and any ζ); otherwise
// from the matrix exponential of the augmented, non-dimensional system (valid for
// ζ < 1, = 1 and > 1 alike). Both are accurate to round-off, so a static load
// converges to f/ω² and a free vibration keeps its amplitude over 10⁶ steps.
//
// NewmarkModalIntegrator: Newmark-β, β = 1/4, γ = 1/2 (average acceleration) on the
// same equations, for comparison.
//
// Both are allocation-free per step: coefficients per mode are computed once.
#include <Eigen/Core>
#include <vector>

namespace quakerail::structure {

/// Step coefficients of one mode (exact scheme).
struct ExactStepCoefficients {
  double q_from_q, q_from_v, q_from_f0, q_from_f1;
  double v_from_q, v_from_v, v_from_f0, v_from_f1;
};

/// Coefficients for one mode: ω² = omega_squared, c = damping_coefficient (2ζω).
ExactStepCoefficients exact_step_coefficients(double omega_squared, double damping_coefficient, double time_step);

class ExactModalIntegrator {
 public:
  ExactModalIntegrator(const Eigen::VectorXd& omega_squared, const Eigen::VectorXd& damping_coefficients,
                       double time_step);
  /// Advances q, v (in place) over one step with loads f0 at the start and f1 at
  /// the end of the step. No allocation.
  void step(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v, const Eigen::Ref<const Eigen::VectorXd>& f0,
            const Eigen::Ref<const Eigen::VectorXd>& f1) const;
  /// q̈ = f − c q̇ − ω² q (no allocation).
  void acceleration(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                    const Eigen::Ref<const Eigen::VectorXd>& f, Eigen::Ref<Eigen::VectorXd> a) const;
  double time_step() const { return time_step_; }
  int mode_count() const { return static_cast<int>(coefficients_.size()); }

 private:
  std::vector<ExactStepCoefficients> coefficients_;
  Eigen::VectorXd omega_squared_, damping_;
  double time_step_;
};

class NewmarkModalIntegrator {
 public:
  NewmarkModalIntegrator(const Eigen::VectorXd& omega_squared, const Eigen::VectorXd& damping_coefficients,
                         double time_step);
  /// Advances q, v, a (in place; a must hold the acceleration at the start of the
  /// step, e.g. from the equation of motion at t = 0) to the load f1 at the end.
  void step(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> a,
            const Eigen::Ref<const Eigen::VectorXd>& f1) const;
  double time_step() const { return time_step_; }

 private:
  Eigen::VectorXd omega_squared_, damping_, inverse_effective_stiffness_;
  double time_step_;
};

}  // namespace quakerail::structure
