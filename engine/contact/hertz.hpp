#pragma once
// Hertz theory of elliptic point contact between two bodies of the same elastic
// material (Johnson, Contact Mechanics, 1985, §4.2; Kalker 1990, App. E).
namespace quakerail::contact {

/// Hertz solution per unit load: a = a1·N^(1/3), b = b1·N^(1/3), δ = G·N^(2/3).
struct HertzSolution {
  double semi_axis_a = 0.0;  ///< a1 (m/N^(1/3)), semi-axis along x (longitudinal)
  double semi_axis_b = 0.0;  ///< b1 (m/N^(1/3)), semi-axis along y (lateral)
  double hertz_constant = 0.0;  ///< G (m/N^(2/3))
  double peak_pressure(double normal_force) const;  ///< p0 = 3N/(2πab) (Pa)
  double approach(double normal_force) const;       ///< δ (m)
  double tangent_stiffness(double normal_force) const;  ///< dN/dδ = 1.5·N/δ (N/m)
};

/// Gap h = A·x² + B·y² between the undeformed surfaces: A, B the relative
/// curvatures (1/m, half the sums of principal curvatures), both > 0.
HertzSolution solve_hertz(double curvature_a, double curvature_b, double young_modulus, double poisson_ratio);

/// The fit G = 4.57·R^(−0.149)·1e−8 m/N^(2/3) for a conical tread (R wheel radius, m) [Zhai 2009].
double zhai_hertz_constant(double wheel_radius);

}  // namespace quakerail::contact
