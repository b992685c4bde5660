#include "structure/hysteresis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quakerail::structure {

const char* hysteresis_parameter_problem(const HysteresisParameters& p) {
  if (!(p.initial_stiffness > 0.0)) return "initial stiffness must be positive";
  if (!(p.yield_force > 0.0)) return "yield force must be positive";
  if (!(p.post_yield_ratio >= 0.0 && p.post_yield_ratio < 1.0))
    return "post-yield stiffness ratio must be in [0, 1)";
  if (!(p.unloading_exponent >= 0.0)) return "unloading exponent must be non-negative";
  return "";
}

HysteresisSpring::HysteresisSpring(const HysteresisParameters& parameters)
    : parameters_(parameters) {
  const std::string problem = hysteresis_parameter_problem(parameters);
  if (!problem.empty()) throw std::invalid_argument("hysteresis spring: " + problem);
  committed_.tangent = parameters.initial_stiffness;
  committed_.peak_positive = parameters.yield_deformation();
  committed_.peak_negative = -parameters.yield_deformation();
  trial_ = committed_;
}

HysteresisResponse HysteresisSpring::trial(double deformation) {
  return parameters_.kind == HysteresisKind::bilinear ? trial_bilinear(deformation)
                                                      : trial_takeda(deformation);
}

double HysteresisSpring::skeleton_force(double d) const {
  const double k0 = parameters_.initial_stiffness;
  const double dy = parameters_.yield_deformation();
  if (std::abs(d) <= dy) return k0 * d;
  return std::copysign(parameters_.yield_force + parameters_.post_yield_ratio * k0 * (std::abs(d) - dy), d);
}

// Bilinear kinematic hardening: elastic predictor, then the force is bounded by the
// two hardening lines f = r k0 d ± (1 − r) f_y (exact for any step size).
HysteresisResponse HysteresisSpring::trial_bilinear(double d) {
  const double k0 = parameters_.initial_stiffness;
  const double r = parameters_.post_yield_ratio;
  const double fy = parameters_.yield_force;
  const double predictor = committed_.force + k0 * (d - committed_.deformation);
  const double upper = r * k0 * d + (1.0 - r) * fy;
  const double lower = r * k0 * d - (1.0 - r) * fy;
  trial_ = committed_;
  trial_.deformation = d;
  if (predictor > upper) {
    trial_.force = upper;
    trial_.tangent = r * k0;
  } else if (predictor < lower) {
    trial_.force = lower;
    trial_.tangent = r * k0;
  } else {
    trial_.force = predictor;
    trial_.tangent = k0;
  }
  return {trial_.force, trial_.tangent};
}

// Takeda-type peak-oriented model. From the committed point (d_c, f_c), moving to d:
//  - while the force opposes the motion, unload with k_u = k0 (d_y/|d_peak|)^α
//    (d_peak: largest excursion on the side of the current force) until f = 0;
//  - then (or when the force already acts in the direction of motion) load along the
//    straight line towards the peak point of that side, and on the skeleton past it.
HysteresisResponse HysteresisSpring::trial_takeda(double d) {
  const double k0 = parameters_.initial_stiffness;
  const double dy = parameters_.yield_deformation();
  const double alpha = parameters_.unloading_exponent;
  trial_ = committed_;
  double d_now = committed_.deformation;
  double f_now = committed_.force;
  double tangent = committed_.tangent;
  const double step = d - d_now;
  if (step == 0.0) return {f_now, tangent};
  const double direction = step > 0.0 ? 1.0 : -1.0;

  if (f_now * direction < 0.0) {
    const double peak = f_now > 0.0 ? committed_.peak_positive : committed_.peak_negative;
    const double k_unload = k0 * std::pow(dy / std::abs(peak), alpha);
    const double d_zero = d_now - f_now / k_unload;  // where the force reaches zero
    if ((d - d_zero) * direction <= 0.0) {
      trial_.deformation = d;
      trial_.force = f_now + k_unload * (d - d_now);
      trial_.tangent = k_unload;
      return {trial_.force, trial_.tangent};
    }
    d_now = d_zero;
    f_now = 0.0;
  }
  // Loading towards the peak point of the side `direction`.
  double& peak = direction > 0.0 ? trial_.peak_positive : trial_.peak_negative;
  const double f_peak = skeleton_force(peak);
  const double run = peak - d_now;
  if (run * direction > 0.0 && (d - peak) * direction <= 0.0) {
    const double k_reload = (f_peak - f_now) / run;
    trial_.force = f_now + k_reload * (d - d_now);
    trial_.tangent = k_reload;
  } else if (run * direction > 0.0 || std::abs(f_now - skeleton_force(d_now)) <= 1e-12 * parameters_.yield_force) {
    // Past the peak (or already on the skeleton): follow the skeleton, new peak.
    trial_.force = skeleton_force(d);
    trial_.tangent = std::abs(d) <= dy ? k0 : parameters_.post_yield_ratio * k0;
    if ((d - peak) * direction > 0.0) peak = d;
  } else {
    // Inside the loop beyond the peak deformation (possible only after an inner
    // unloading): head back to the skeleton with k0, never exceeding it.
    const double f_elastic = f_now + k0 * (d - d_now);
    const double f_skeleton = skeleton_force(d);
    if ((f_elastic - f_skeleton) * direction < 0.0) {
      trial_.force = f_elastic;
      trial_.tangent = k0;
    } else {
      trial_.force = f_skeleton;
      trial_.tangent = parameters_.post_yield_ratio * k0;
      peak = d;
    }
  }
  trial_.deformation = d;
  return {trial_.force, trial_.tangent};
}

}  // namespace quakerail::structure
