#pragma once
// Kalker's linear creep coefficients and the Shen–Hedrick–Elkins saturation.
namespace quakerail::contact {

struct KalkerCoefficients {
  double c11 = 0, c22 = 0, c23 = 0, c33 = 0;
};

/// Kalker's coefficients for an ellipse of ratio a/b (a longitudinal) and
/// Poisson ratio ν ∈ [0, 0.5]: Kalker's table (ν = 0, 0.25, 0.5), linear in
/// g = a/b (a ≤ b) or g = b/a (a > b) between the table rows (step 0.1) and
/// linear in ν. Outside the table (g < 0.1) the end row is used.
KalkerCoefficients kalker_coefficients(double a_over_b, double poisson_ratio);

/// Shen–Hedrick–Elkins (1983): the ratio F'/(μN) for x = |F_lin|/(μN):
/// x − x²/3 + x³/27 for x ≤ 3, 1 beyond.
double shen_hedrick_elkins(double x);

}  // namespace quakerail::contact
