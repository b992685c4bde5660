// Unit tests of the exact piecewise-linear oscillator and the spectrum built on it.
#include "excitation/response_spectrum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/constants.hpp"

using namespace quakerail;
using namespace quakerail::excitation;

TEST(ExcitationOscillator, StepLoadMatchesClosedForm) {
  // u'' + 2ζω u' + ω² u = p0 from rest: u = p0/ω² (1 − e^{−ζωt}(cos ω_D t + ζ/√(1−ζ²) sin ω_D t)).
  const double w = 2.0 * kPi * 1.3, z = 0.05, p0 = 2.0, dt = 0.037;
  const PiecewiseLinearOscillator oscillator(w, z, dt);
  double u = 0.0, v = 0.0;
  const double wd = w * std::sqrt(1.0 - z * z);
  for (int i = 1; i <= 200; ++i) {
    oscillator.advance(u, v, p0, p0);
    const double t = i * dt;
    const double e = std::exp(-z * w * t);
    const double exact = p0 / (w * w) * (1.0 - e * (std::cos(wd * t) + z / std::sqrt(1.0 - z * z) * std::sin(wd * t)));
    const double exact_velocity = p0 / (w * w) * e * (w * w / wd) * std::sin(wd * t);
    ASSERT_NEAR(u, exact, 1e-12) << "t = " << t;
    ASSERT_NEAR(v, exact_velocity, 1e-11) << "t = " << t;
  }
}

TEST(ExcitationOscillator, UndampedRampMatchesClosedForm) {
  // p = r t from rest, ζ = 0: u = r/ω² (t − sin(ωt)/ω).
  const double w = 7.0, r = 3.0, dt = 0.05;
  const PiecewiseLinearOscillator oscillator(w, 0.0, dt);
  double u = 0.0, v = 0.0;
  for (int i = 1; i <= 100; ++i) {
    oscillator.advance(u, v, r * (i - 1) * dt, r * i * dt);
    const double t = i * dt;
    ASSERT_NEAR(u, r / (w * w) * (t - std::sin(w * t) / w), 1e-12);
    ASSERT_NEAR(v, r / (w * w) * (1.0 - std::cos(w * t)), 1e-12);
  }
}

TEST(ExcitationOscillator, RejectsCriticalDamping) {
  EXPECT_THROW(PiecewiseLinearOscillator(1.0, 1.0, 0.01), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinearOscillator(1.0, 0.05, 0.0), std::invalid_argument);
}

TEST(ExcitationSpectrum, ResonantSineGrowsToTheSteadyAmplitude) {
  // Long harmonic base acceleration at the natural frequency: the steady
  // deformation amplitude is a0 / (2ζ ω²).
  const double period = 0.5, z = 0.05, a0 = 1.0, dt = 0.005;
  const double w = 2.0 * kPi / period;
  std::vector<double> a(static_cast<std::size_t>(60.0 / dt) + 1);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = a0 * std::sin(w * i * dt);
  const SpectralResponse response = spectral_response(a, dt, period, z);
  EXPECT_NEAR(response.peak_deformation, a0 / (2.0 * z * w * w), 2e-3 * a0 / (2.0 * z * w * w));
  EXPECT_NEAR(response.pseudo_acceleration, w * w * response.peak_deformation, 1e-12);
  EXPECT_NEAR(response.peak_total_acceleration, a0 * std::sqrt(1.0 + 4.0 * z * z) / (2.0 * z), 0.01 * a0 / (2 * z));
}

TEST(ExcitationSpectrum, StiffOscillatorFollowsTheGround) {
  // T → 0: A → peak ground acceleration.
  std::vector<double> a = {0.0, 1.0, 3.0, -2.0, 0.5, 0.0, 0.0, 0.0};
  const SpectralResponse response = spectral_response(a, 0.02, 0.002, 0.05);
  EXPECT_NEAR(response.peak_total_acceleration, 3.0, 0.05);
}
