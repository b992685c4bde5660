#include "contact/hertz.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace quakerail::contact {

double HertzSolution::peak_pressure(double n) const {
  return n > 0 ? 3 * n / (2 * std::numbers::pi * semi_axis_a * semi_axis_b * std::cbrt(n) * std::cbrt(n)) : 0.0;
}
double HertzSolution::approach(double n) const { return n > 0 ? hertz_constant * std::pow(n, 2.0 / 3.0) : 0.0; }
double HertzSolution::tangent_stiffness(double n) const { return n > 0 ? 1.5 * n / approach(n) : 0.0; }

HertzSolution solve_hertz(double curvature_a, double curvature_b, double young_modulus, double poisson_ratio) {
  if (!(curvature_a > 0 && curvature_b > 0))
    throw std::invalid_argument("solve_hertz: curvatures must be positive, got A = " + std::to_string(curvature_a) +
                                ", B = " + std::to_string(curvature_b));
  // With g = minor/major semi-axis ≤ 1, e² = 1 − g² and the major axis along the
  // smaller curvature: (larger/smaller curvature) = (E(e) − g²K(e)) / (g²(K(e) − E(e)))
  // (Johnson eq. 4.39). The ratio falls monotonically from ∞ (g → 0) to 1 (g = 1).
  const double small = std::min(curvature_a, curvature_b), large = std::max(curvature_a, curvature_b);
  const double ratio = large / small;
  auto curvature_ratio = [](double g) {
    if (g >= 1.0) return 1.0;
    const double k = std::sqrt(1 - g * g);
    const double kk = std::comp_ellint_1(k), ee = std::comp_ellint_2(k);
    return (ee - g * g * kk) / (g * g * (kk - ee));
  };
  double lo = 1e-6, hi = 1.0;
  if (ratio > 1.0 + 1e-14) {
    for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      (curvature_ratio(mid) > ratio ? lo : hi) = mid;
    }
  } else {
    lo = hi = 1.0;
  }
  const double g = 0.5 * (lo + hi);
  const double k = std::sqrt(std::max(0.0, 1 - g * g));
  const double kk = std::comp_ellint_1(k), ee = std::comp_ellint_2(k);
  // Contact modulus of two equal bodies: E* = E / (2(1 − ν²)); ρ = 2/(A + B).
  const double e_star = young_modulus / (2 * (1 - poisson_ratio * poisson_ratio));
  const double rho = 2 / (curvature_a + curvature_b);
  // c = sqrt(ab): c³ = 3Nρ E(e) / (4π E* sqrt(g));  δ = 2 b² K(e) / (ρ E(e)), b the minor axis.
  const double c1 = std::cbrt(3 * rho * ee / (4 * std::numbers::pi * e_star * std::sqrt(g)));
  const double major = c1 / std::sqrt(g), minor = c1 * std::sqrt(g);
  HertzSolution s;
  // The major axis lies along the direction of the smaller curvature.
  s.semi_axis_a = curvature_a <= curvature_b ? major : minor;
  s.semi_axis_b = curvature_a <= curvature_b ? minor : major;
  s.hertz_constant = 2 * minor * minor * kk / (rho * ee);
  return s;
}

double zhai_hertz_constant(double wheel_radius) { return 4.57e-8 * std::pow(wheel_radius, -0.149); }

}  // namespace quakerail::contact
