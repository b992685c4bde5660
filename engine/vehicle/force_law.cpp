#include "vehicle/force_law.hpp"

#include <algorithm>
#include <cmath>

namespace quakerail::vehicle {

double blowoff_damper_force(double rate, double c1, double c2, double blowoff_force) {
  const double blowoff_rate = blowoff_force / c1;
  const double magnitude = std::abs(rate);
  const double f = magnitude <= blowoff_rate ? c1 * magnitude : blowoff_force + c2 * (magnitude - blowoff_rate);
  return std::copysign(f, rate);
}

namespace {

double piecewise(const ForceLaw& law, double x) {
  const auto& d = law.table_deflection;
  const auto& f = law.table_force;
  const size_t n = d.size();
  size_t i = 0;
  if (x <= d[0]) i = 0;
  else if (x >= d[n - 1]) i = n - 2;
  else i = static_cast<size_t>(std::upper_bound(d.begin(), d.end(), x) - d.begin()) - 1;
  i = std::min(i, n - 2);
  const double t = (x - d[i]) / (d[i + 1] - d[i]);
  return f[i] + t * (f[i + 1] - f[i]);
}

// Maxwell element: k_s (Δ − u_d) = c(u̇_d), with the stroke u_d advanced by
// backward Euler over the step. The damper law is piecewise linear and
// monotone, so the scalar equation is solved exactly branch by branch.
double maxwell(const ForceLaw& law, double deformation, double stroke_start, double dt, double* stroke_end) {
  const double k = law.stiffness, c1 = law.damping, c2 = law.damping_after, fb = law.blowoff_force;
  const double drive = k * (deformation - stroke_start);  // spring force if the damper did not move
  double rate = drive / (c1 + k * dt);
  const double blowoff_rate = fb / c1;
  if (std::abs(rate) > blowoff_rate) {
    const double magnitude = (std::abs(drive) - fb + c2 * blowoff_rate) / (c2 + k * dt);
    rate = std::copysign(magnitude, drive);
  }
  const double stroke = stroke_start + rate * dt;
  if (stroke_end) *stroke_end = stroke;
  return k * (deformation - stroke);
}

}  // namespace

double ForceLaw::reference_stiffness() const {
  switch (kind) {
    case LawKind::Linear: return stiffness;
    case LawKind::PiecewiseLinear: {
      // Slope of the segment containing zero deflection.
      const auto& d = table_deflection;
      size_t i = 0;
      while (i + 2 < d.size() && d[i + 1] <= 0.0) ++i;
      return (table_force[i + 1] - table_force[i]) / (d[i + 1] - d[i]);
    }
    default: return 0.0;
  }
}

double ForceLaw::reference_damping() const {
  switch (kind) {
    case LawKind::Linear: return damping;
    case LawKind::BlowOffDamper: return damping;
    default: return 0.0;
  }
}

double evaluate_law(const ForceLaw& law, double deformation, double rate, double history, double dt,
                    double* history_trial) {
  if (history_trial) *history_trial = history;
  switch (law.kind) {
    case LawKind::Linear: return law.stiffness * deformation + law.damping * rate;
    case LawKind::PiecewiseLinear: return piecewise(law, deformation);
    case LawKind::Stopper: {
      const double excess = std::abs(deformation) - law.gap;
      return excess > 0.0 ? std::copysign(law.stiffness * excess, deformation) : 0.0;
    }
    case LawKind::BlowOffDamper:
      return blowoff_damper_force(rate, law.damping, law.damping_after, law.blowoff_force);
    case LawKind::Maxwell: return maxwell(law, deformation, history, dt, history_trial);
  }
  return 0.0;
}

}  // namespace quakerail::vehicle
