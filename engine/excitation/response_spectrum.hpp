#pragma once
// Elastic response spectrum of an acceleration record: the peak response of
// linear single-degree-of-freedom oscillators ü + 2ζω u̇ + ω² u = −a_g(t).
// The time stepping is exact for an excitation that is linear between samples
// (Nigam & Jennings 1969; Chopra, Dynamics of Structures, §5.2, Table 5.2.1),
// so the only approximation is the linear interpolation of the record itself.
#include <span>
#include <vector>

namespace quakerail::excitation {

/// Exact one-step map of ü + 2ζω u̇ + ω² u = p(t) for p linear over the step:
///   u₁ = A u₀ + B u̇₀ + C p₀ + D p₁,  u̇₁ = A' u₀ + B' u̇₀ + C' p₀ + D' p₁.
/// p is a force per unit mass (m/s^2). Requires ω > 0, 0 ≤ ζ < 1, step > 0.
class PiecewiseLinearOscillator {
 public:
  PiecewiseLinearOscillator(double natural_frequency, double damping_ratio, double step);
  /// Advances (u, u̇) over one step with p going linearly from p0 to p1.
  void advance(double& displacement, double& velocity, double p0, double p1) const {
    const double u = displacement, v = velocity;
    displacement = a_ * u + b_ * v + c_ * p0 + d_ * p1;
    velocity = a_prime_ * u + b_prime_ * v + c_prime_ * p0 + d_prime_ * p1;
  }
  double step() const { return step_; }

 private:
  double step_;
  double a_, b_, c_, d_, a_prime_, b_prime_, c_prime_, d_prime_;
};

/// Peak response of one oscillator to a record.
struct SpectralResponse {
  double period = 0.0;                 ///< T_n (s)
  double damping_ratio = 0.0;          ///< ζ (−)
  double peak_deformation = 0.0;       ///< D = max|u| (m)
  double pseudo_velocity = 0.0;        ///< V = ω D (m/s)
  double pseudo_acceleration = 0.0;    ///< A = ω² D (m/s^2)
  double peak_total_acceleration = 0.0;///< max|ü + a_g| (m/s^2)
  double time_of_peak_deformation = 0.0;  ///< s from the record's first sample
};

/// Response of an oscillator at rest at the first sample to the record
/// `ground_acceleration` (m/s^2, evenly spaced by `step` s), over the record's
/// duration. Steps are subdivided (exactly: the input stays linear) so that the
/// peak is sought at least every T_n/100.
SpectralResponse spectral_response(std::span<const double> ground_acceleration, double step,
                                   double period, double damping_ratio);

/// spectral_response for each period.
std::vector<SpectralResponse> response_spectrum(std::span<const double> ground_acceleration,
                                                double step, std::span<const double> periods,
                                                double damping_ratio);

}  // namespace quakerail::excitation
