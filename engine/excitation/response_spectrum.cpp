#include "excitation/response_spectrum.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/constants.hpp"

namespace quakerail::excitation {

PiecewiseLinearOscillator::PiecewiseLinearOscillator(double natural_frequency, double damping_ratio,
                                                     double step)
    : step_(step) {
  if (!(natural_frequency > 0.0) || !(damping_ratio >= 0.0 && damping_ratio < 1.0) || !(step > 0.0))
    throw std::invalid_argument("PiecewiseLinearOscillator: expected ω > 0, 0 ≤ ζ < 1, step > 0; found ω = " +
                                std::to_string(natural_frequency) + ", ζ = " + std::to_string(damping_ratio) +
                                ", step = " + std::to_string(step));
  // Chopra, Table 5.2.1, with m = 1 and k = ω² (p is then a force per unit mass).
  const double w = natural_frequency, z = damping_ratio, dt = step, k = w * w;
  const double root = std::sqrt(1.0 - z * z);
  const double wd = w * root;
  const double e = std::exp(-z * w * dt);
  const double s = std::sin(wd * dt), c = std::cos(wd * dt);
  const double zr = z / root;
  a_ = e * (zr * s + c);
  b_ = e * s / wd;
  c_ = (2.0 * z / (w * dt) +
        e * (((1.0 - 2.0 * z * z) / (wd * dt) - zr) * s - (1.0 + 2.0 * z / (w * dt)) * c)) / k;
  d_ = (1.0 - 2.0 * z / (w * dt) + e * ((2.0 * z * z - 1.0) / (wd * dt) * s + 2.0 * z / (w * dt) * c)) / k;
  a_prime_ = -e * (w / root) * s;
  b_prime_ = e * (c - zr * s);
  c_prime_ = (-1.0 / dt + e * ((w / root + z / (dt * root)) * s + c / dt)) / k;
  d_prime_ = (1.0 - e * (zr * s + c)) / (k * dt);
}

SpectralResponse spectral_response(std::span<const double> ground_acceleration, double step,
                                   double period, double damping_ratio) {
  if (!(period > 0.0)) throw std::invalid_argument("spectral_response: period must be > 0 s");
  const double w = 2.0 * kPi / period;
  // Subdividing a step is exact (the input is linear within it); it only makes
  // the search for the peak finer than the record's sampling.
  const int substeps = std::max(1, static_cast<int>(std::ceil(step / (period / 100.0))));
  const double substep = step / substeps;
  const PiecewiseLinearOscillator oscillator(w, damping_ratio, substep);

  SpectralResponse result;
  result.period = period;
  result.damping_ratio = damping_ratio;
  double u = 0.0, v = 0.0, peak_u = 0.0, peak_total = 0.0, time_of_peak = 0.0;
  for (std::size_t i = 0; i + 1 < ground_acceleration.size(); ++i) {
    const double a0 = ground_acceleration[i], a1 = ground_acceleration[i + 1];
    for (int j = 0; j < substeps; ++j) {
      const double p0 = -(a0 + (a1 - a0) * j / substeps);
      const double p1 = -(a0 + (a1 - a0) * (j + 1) / substeps);
      oscillator.advance(u, v, p0, p1);
      if (std::abs(u) > peak_u) {
        peak_u = std::abs(u);
        time_of_peak = (static_cast<double>(i) + static_cast<double>(j + 1) / substeps) * step;
      }
      // Total acceleration ü + a_g = −(2ζω u̇ + ω² u).
      peak_total = std::max(peak_total, std::abs(2.0 * damping_ratio * w * v + w * w * u));
    }
  }
  result.peak_deformation = peak_u;
  result.pseudo_velocity = w * peak_u;
  result.pseudo_acceleration = w * w * peak_u;
  result.peak_total_acceleration = peak_total;
  result.time_of_peak_deformation = time_of_peak;
  return result;
}

std::vector<SpectralResponse> response_spectrum(std::span<const double> ground_acceleration,
                                                double step, std::span<const double> periods,
                                                double damping_ratio) {
  std::vector<SpectralResponse> spectrum;
  spectrum.reserve(periods.size());
  for (double period : periods)
    spectrum.push_back(spectral_response(ground_acceleration, step, period, damping_ratio));
  return spectrum;
}

}  // namespace quakerail::excitation
