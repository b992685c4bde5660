#include "structure/modal_integration.hpp"

#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quakerail::structure {
namespace {

/// Below this value of max(ω Δt, c Δt) the power series is used. The series terms
/// fall at least as fast as x^k / k! there, so ~25 terms reach round-off.
constexpr double kSeriesLimit = 1.0;

ExactStepCoefficients series_coefficients(double omega_squared, double c, double t) {
  // T_k = h_k t^k / k! with h_0 = 0, h_1 = 1, h_{k+2} = −c h_{k+1} − ω² h_k.
  double t_prev = 0.0, t_curr = t;  // T_0, T_1
  double h = 0.0, h_dot_times_t = 0.0, sum_over_k1 = 0.0, sum_over_k2 = 0.0, sum_over_k1k2 = 0.0,
         sum_k_over_k1 = 0.0;
  // Accumulate k = 0 (T_0 = 0 contributes nothing) then k = 1, 2, ...
  for (int k = 1; k < 200; ++k) {
    const double tk = t_curr;
    h += tk;
    sum_over_k1 += tk / (k + 1);
    sum_over_k2 += tk / (k + 2);
    sum_over_k1k2 += tk / ((k + 1.0) * (k + 2.0));
    sum_k_over_k1 += tk * k / (k + 1.0);
    // T_{k+1} from T_k and T_{k-1}.
    const double t_next = -c * t * tk / (k + 1) - omega_squared * t * t * t_prev / (k * (k + 1.0));
    h_dot_times_t += t_next * (k + 1);  // ḣ t = Σ_k T_{k+1} (k+1), the k = 0 term is T_1
    t_prev = tk;
    t_curr = t_next;
    if (k > 3 && std::abs(t_curr) + std::abs(t_prev) <= 1e-18 * std::abs(h)) break;
  }
  h_dot_times_t += t;  // k = 0 term: T_1 · 1
  const double h_dot = h_dot_times_t / t;
  ExactStepCoefficients k{};
  k.q_from_q = h_dot + c * h;
  k.q_from_v = h;
  k.v_from_q = -omega_squared * h;
  k.v_from_v = h_dot;
  // Load f(τ) = f0 (1 − τ/Δt) + f1 τ/Δt convolved with h(Δt − τ) and ḣ(Δt − τ).
  const double h2_over_t = t * sum_over_k2;  // H2/Δt = Δt Σ T_k/(k+2)
  k.q_from_f0 = h2_over_t;
  k.q_from_f1 = t * sum_over_k1k2;  // H1 − H2/Δt
  k.v_from_f0 = sum_k_over_k1;      // h − H1/Δt
  k.v_from_f1 = sum_over_k1;        // H1/Δt
  return k;
}

ExactStepCoefficients exponential_coefficients(double omega_squared, double c, double dt) {
  // Non-dimensional time s = r t with r = max(ω, c): y = [q, q̇/r, f/r², d(f/r²)/ds].
  const double r = std::max(std::sqrt(omega_squared), c);
  const double step = r * dt;
  Eigen::Matrix4d augmented = Eigen::Matrix4d::Zero();
  augmented(0, 1) = 1.0;
  augmented(1, 0) = -omega_squared / (r * r);
  augmented(1, 1) = -c / r;
  augmented(1, 2) = 1.0;
  augmented(2, 3) = 1.0;
  const Eigen::Matrix4d e = (augmented * step).exp();
  ExactStepCoefficients k{};
  k.q_from_q = e(0, 0);
  k.q_from_v = e(0, 1) / r;
  k.q_from_f0 = (e(0, 2) - e(0, 3) / step) / (r * r);
  k.q_from_f1 = e(0, 3) / (step * r * r);
  k.v_from_q = r * e(1, 0);
  k.v_from_v = e(1, 1);
  k.v_from_f0 = (e(1, 2) - e(1, 3) / step) / r;
  k.v_from_f1 = e(1, 3) / (step * r);
  return k;
}

}  // namespace

ExactStepCoefficients exact_step_coefficients(double omega_squared, double damping_coefficient, double time_step) {
  if (!(time_step > 0.0)) throw std::invalid_argument("exact modal integration: time step must be positive");
  if (!(omega_squared >= 0.0) || !(damping_coefficient >= 0.0))
    throw std::invalid_argument("exact modal integration: ω² and damping must be non-negative");
  const double x = std::max(std::sqrt(omega_squared), damping_coefficient) * time_step;
  return x <= kSeriesLimit ? series_coefficients(omega_squared, damping_coefficient, time_step)
                           : exponential_coefficients(omega_squared, damping_coefficient, time_step);
}

ExactModalIntegrator::ExactModalIntegrator(const Eigen::VectorXd& omega_squared,
                                           const Eigen::VectorXd& damping_coefficients, double time_step)
    : omega_squared_(omega_squared), damping_(damping_coefficients), time_step_(time_step) {
  if (omega_squared.size() != damping_coefficients.size())
    throw std::invalid_argument("exact modal integration: ω² and damping sizes differ");
  coefficients_.reserve(static_cast<std::size_t>(omega_squared.size()));
  for (Eigen::Index i = 0; i < omega_squared.size(); ++i)
    coefficients_.push_back(exact_step_coefficients(omega_squared(i), damping_coefficients(i), time_step));
}

void ExactModalIntegrator::step(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v,
                                const Eigen::Ref<const Eigen::VectorXd>& f0,
                                const Eigen::Ref<const Eigen::VectorXd>& f1) const {
  const auto n = static_cast<Eigen::Index>(coefficients_.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const ExactStepCoefficients& k = coefficients_[static_cast<std::size_t>(i)];
    const double qi = q(i), vi = v(i);
    q(i) = k.q_from_q * qi + k.q_from_v * vi + k.q_from_f0 * f0(i) + k.q_from_f1 * f1(i);
    v(i) = k.v_from_q * qi + k.v_from_v * vi + k.v_from_f0 * f0(i) + k.v_from_f1 * f1(i);
  }
}

void ExactModalIntegrator::acceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                        const Eigen::Ref<const Eigen::VectorXd>& f,
                                        Eigen::Ref<Eigen::VectorXd> a) const {
  a = f - damping_.cwiseProduct(v) - omega_squared_.cwiseProduct(q);
}

// Newmark average acceleration (β = 1/4, γ = 1/2; Chopra Table 5.4.2).
namespace {
constexpr double kBeta = 0.25, kGamma = 0.5;
}

NewmarkModalIntegrator::NewmarkModalIntegrator(const Eigen::VectorXd& omega_squared,
                                               const Eigen::VectorXd& damping_coefficients, double time_step)
    : omega_squared_(omega_squared), damping_(damping_coefficients), time_step_(time_step) {
  if (!(time_step > 0.0)) throw std::invalid_argument("Newmark modal integration: time step must be positive");
  const double dt = time_step;
  inverse_effective_stiffness_ =
      (omega_squared.array() + kGamma / (kBeta * dt) * damping_coefficients.array() + 1.0 / (kBeta * dt * dt)).inverse();
}

void NewmarkModalIntegrator::step(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v,
                                  Eigen::Ref<Eigen::VectorXd> a, const Eigen::Ref<const Eigen::VectorXd>& f1) const {
  const double dt = time_step_;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double c = damping_(i);
    const double q0 = q(i), v0 = v(i), a0 = a(i);
    const double load = f1(i) + (q0 / (kBeta * dt * dt) + v0 / (kBeta * dt) + (0.5 / kBeta - 1.0) * a0) +
                        c * (kGamma / (kBeta * dt) * q0 + (kGamma / kBeta - 1.0) * v0 +
                             dt * (kGamma / (2.0 * kBeta) - 1.0) * a0);
    const double q1 = load * inverse_effective_stiffness_(i);
    const double a1 = (q1 - q0) / (kBeta * dt * dt) - v0 / (kBeta * dt) - (0.5 / kBeta - 1.0) * a0;
    q(i) = q1;
    v(i) = v0 + dt * ((1.0 - kGamma) * a0 + kGamma * a1);
    a(i) = a1;
  }
}

}  // namespace quakerail::structure
