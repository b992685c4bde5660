#include "solver/newmark.hpp"

#include <cmath>

#include "common/error.hpp"

namespace quakerail::solver {

NewmarkIntegrator::NewmarkIntegrator(Eigen::VectorXd mass_diagonal, Eigen::MatrixXd reference_damping,
                                     Eigen::MatrixXd reference_stiffness, NewmarkSettings settings)
    : mass_(std::move(mass_diagonal)),
      damping_(std::move(reference_damping)),
      stiffness_(std::move(reference_stiffness)),
      settings_(settings) {
  const int n = static_cast<int>(mass_.size());
  QUAKERAIL_CHECK(settings_.time_step > 0.0, "time step must be positive");
  for (int level = 0; level <= settings_.max_subdivisions; ++level) {
    const double dt = settings_.time_step / std::ldexp(1.0, level);
    const double a0 = 1.0 / (settings_.beta * dt * dt), a1 = settings_.gamma / (settings_.beta * dt);
    Eigen::MatrixXd effective = stiffness_ + a1 * damping_;
    effective.diagonal() += a0 * mass_;
    factorised_.emplace_back(effective);
  }
  saved_x_.assign(settings_.max_subdivisions + 1, Eigen::VectorXd::Zero(n));
  saved_v_ = saved_x_;
  saved_a_ = saved_x_;
  x_iterate_ = v_iterate_ = a_iterate_ = x_previous_ = force_ = rhs_ = inertia_ = damping_history_ =
      Eigen::VectorXd::Zero(n);
  residual_ = residual_perturbed_ = x_perturbed_ = v_perturbed_ = a_perturbed_ = newton_step_ = Eigen::VectorXd::Zero(n);
  jacobian_ = Eigen::MatrixXd::Zero(n, n);
  newton_lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
}

void NewmarkIntegrator::initial_acceleration(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                                             Eigen::VectorXd& a, const ForceFunction& force) {
  force(t, settings_.time_step, x, v, force_);
  a = force_.cwiseQuotient(mass_);
}

StepReport NewmarkIntegrator::substep(int level, double t, Eigen::VectorXd& x, Eigen::VectorXd& v,
                                      Eigen::VectorXd& a, const ForceFunction& force) {
  const double dt = settings_.time_step / std::ldexp(1.0, level);
  const double beta = settings_.beta, gamma = settings_.gamma;
  const double a0 = 1.0 / (beta * dt * dt), a1 = gamma / (beta * dt), a2 = 1.0 / (beta * dt),
               a3 = 1.0 / (2.0 * beta) - 1.0, a4 = gamma / beta - 1.0, a5 = dt / 2.0 * (gamma / beta - 2.0);
  const double t_end = t + dt;
  // Terms of the Newmark recurrence that depend only on the start of the step.
  inertia_ = (a0 * x + a2 * v + a3 * a).cwiseProduct(mass_);
  damping_history_.noalias() = damping_ * (a1 * x + a4 * v + a5 * a);
  // Predictor: constant acceleration.
  x_iterate_ = x + dt * v + 0.5 * dt * dt * a;
  StepReport report;
  auto kinematics = [&](const Eigen::VectorXd& xi, Eigen::VectorXd& vi, Eigen::VectorXd& ai) {
    ai = a0 * (xi - x) - a2 * v - a3 * a;
    vi = v + dt * ((1.0 - gamma) * a + gamma * ai);
  };
  // Converged when the iterate moves by less than tolerance × the step's own
  // change, with a floor of 1 µm (or µrad) so that a body at rest converges.
  auto converged = [&](double change) {
    return change <= settings_.tolerance * std::max((x_iterate_ - x).lpNorm<Eigen::Infinity>(), 1e-6);
  };
  int it = 0;
  // Fixed point on the nonlinear remainder, with the factorised reference matrix.
  for (; it < std::min(settings_.fixed_point_iterations, settings_.max_iterations) && !report.converged; ++it) {
    kinematics(x_iterate_, v_iterate_, a_iterate_);
    force(t_end, dt, x_iterate_, v_iterate_, force_);
    rhs_ = force_ + inertia_ + damping_history_;
    rhs_.noalias() += stiffness_ * x_iterate_;
    rhs_.noalias() += damping_ * v_iterate_;
    x_previous_ = x_iterate_;
    x_iterate_ = factorised_[level].solve(rhs_);
    report.iterations = it + 1;
    if (!x_iterate_.allFinite()) {
      report.finite = false;
      return report;
    }
    report.converged = converged((x_iterate_ - x_previous_).lpNorm<Eigen::Infinity>());
  }
  // Newton on R(x) = M·a(x) − Q(x, v(x)) with a Jacobian by finite differences,
  // computed once per step (modified Newton).
  bool have_jacobian = false;
  for (; it < settings_.max_iterations && !report.converged; ++it) {
    kinematics(x_iterate_, v_iterate_, a_iterate_);
    force(t_end, dt, x_iterate_, v_iterate_, force_);
    residual_ = a_iterate_.cwiseProduct(mass_) - force_;
    if (!have_jacobian) {
      const int n = static_cast<int>(x.size());
      for (int j = 0; j < n; ++j) {
        const double h = 1e-8 * std::max(1.0, std::abs(x_iterate_[j]));
        x_perturbed_ = x_iterate_;
        x_perturbed_[j] += h;
        kinematics(x_perturbed_, v_perturbed_, a_perturbed_);
        force(t_end, dt, x_perturbed_, v_perturbed_, force_);
        residual_perturbed_ = a_perturbed_.cwiseProduct(mass_) - force_;
        jacobian_.col(j) = (residual_perturbed_ - residual_) / h;
      }
      newton_lu_.compute(jacobian_);
      have_jacobian = true;
    }
    newton_step_ = newton_lu_.solve(residual_);
    // Backtracking: accept the largest fraction of the step that does not
    // increase the residual (contact forces are non-smooth).
    const double residual_norm = residual_.norm();
    double fraction = 1.0;
    x_previous_ = x_iterate_;
    for (int cut = 0; cut < 6; ++cut) {
      x_iterate_ = x_previous_ - fraction * newton_step_;
      kinematics(x_iterate_, v_iterate_, a_iterate_);
      force(t_end, dt, x_iterate_, v_iterate_, force_);
      residual_perturbed_ = a_iterate_.cwiseProduct(mass_) - force_;
      const double trial_norm = residual_perturbed_.norm();
      if (std::isfinite(trial_norm) && trial_norm <= residual_norm) break;
      fraction *= 0.5;
    }
    newton_step_ *= fraction;
    report.iterations = it + 1;
    if (!x_iterate_.allFinite()) {
      report.finite = false;
      return report;
    }
    report.converged = converged(newton_step_.lpNorm<Eigen::Infinity>());
  }
  if (!report.converged) return report;
  a_iterate_ = a0 * (x_iterate_ - x) - a2 * v - a3 * a;
  v = v + dt * ((1.0 - gamma) * a + gamma * a_iterate_);
  a = a_iterate_;
  x = x_iterate_;
  return report;
}

StepReport NewmarkIntegrator::advance(int level, double& t, Eigen::VectorXd& x, Eigen::VectorXd& v,
                                      Eigen::VectorXd& a, const ForceFunction& force,
                                      const CommitFunction& commit) {
  const double dt = settings_.time_step / std::ldexp(1.0, level);
  saved_x_[level] = x;
  saved_v_[level] = v;
  saved_a_[level] = a;
  StepReport report = substep(level, t, x, v, a, force);
  if (report.converged) {
    t += dt;
    commit();
    report.subdivisions = level;
    return report;
  }
  if (level >= settings_.max_subdivisions) {
    report.subdivisions = level;
    return report;
  }
  // Retry as two half steps.
  x = saved_x_[level];
  v = saved_v_[level];
  a = saved_a_[level];
  int total_iterations = report.iterations;
  int deepest = level + 1;
  for (int half = 0; half < 2; ++half) {
    StepReport r = advance(level + 1, t, x, v, a, force, commit);
    total_iterations += r.iterations;
    deepest = std::max(deepest, r.subdivisions);
    if (!r.converged) {
      r.iterations = total_iterations;
      return r;
    }
  }
  report.converged = true;
  report.iterations = total_iterations;
  report.subdivisions = deepest;
  return report;
}

StepReport NewmarkIntegrator::step(double& t, Eigen::VectorXd& x, Eigen::VectorXd& v, Eigen::VectorXd& a,
                                   const ForceFunction& force, const CommitFunction& commit) {
  return advance(0, t, x, v, a, force, commit);
}

}  // namespace quakerail::solver
