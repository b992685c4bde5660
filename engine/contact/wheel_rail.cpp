// Pre-derailment wheel–rail force law (paper §3.1, MODEL.md §3).
//
// Kinematics. The right wheel is mirrored onto a left wheel (y → −y), which keeps
// the frame right-handed: lateral quantities become field-positive, and the axial
// components of angular quantities flip, so the mirrored yaw is s·ψ, the mirrored
// yaw rate s·ψ̇, the mirrored roll s·φ (= `roll`), the spin Ω stays. In that frame,
// with R at (0, 0, 0) on the wheelset and the contact point P at (0, η_c, r0 − r)
// from R, the wheel material velocity at P relative to the rail is
//   v_x = V − ψ̇'·(b0 + η_c) − Ω·r                      (R lies b0 from the centre)
//   v_η = ḋ_y − V·ψ' + φ̇'·(r − r0)                    (heading ψ' turns the rolling direction)
//   v_z = ḋ_z + φ̇'·η_c
// and the creepages in the contact plane (tangent t = (cos γ', sin γ'), normal on
// the wheel n = (−sin γ', cos γ') in (η, z), γ' = γ + roll) are
//   ξ_x = v_x/V,  ξ_y = (v_η cos γ' + v_z sin γ')/V,  ξ_sp = (ψ̇' cos γ' − Ω sin γ')/V.
// Kalker's linear law with G_s = E/(2(1+ν)) and the Hertz ellipse a, b gives F_x,
// F_t, M_n on the wheel; Shen–Hedrick–Elkins scales them so |(F_x, F_t)| ≤ μH.
#include <algorithm>
#include <cmath>

#include "contact/creep.hpp"
#include "contact/wheel_rail.hpp"

namespace quakerail::contact {

WheelRailContact::WheelRailContact(ContactGeometryTable table, WheelRailParameters parameters)
    : table_(std::move(table)), parameters_(parameters) {}

const ContactGeometryTable& WheelRailContact::table() const { return table_; }
const WheelRailParameters& WheelRailContact::parameters() const { return parameters_; }

void WheelRailContact::evaluate(const WheelRailKinematics& k, WheelRailForces& out) const {
  out = WheelRailForces{};
  ContactGeometry geometry;
  table_.lookup(k.d_y, geometry);
  const double s = k.side >= 0 ? 1.0 : -1.0;
  const double yaw = s * k.yaw, yaw_rate = s * k.yaw_rate;  // mirrored onto a left wheel
  const double r0 = table_.gauge().nominal_rolling_radius;
  const double shear_modulus = parameters_.young_modulus / (2 * (1 + parameters_.poisson_ratio));
  const double speed = std::max(std::abs(k.speed), 1e-3);  // creepages undefined at standstill
  double mx = 0, mz_mirrored = 0;
  for (int zone = 0; zone < kContactZones; ++zone) {
    const ContactZoneGeometry& g = geometry[zone];
    if (!g.exists) continue;
    const double eta_c = g.lateral_position;
    // δ_Z (paper eq. 3): the wheel surface at the contact point rises by roll·η_c.
    const double vertical_approach = g.rise - k.d_z - k.roll * eta_c;
    const double angle = g.contact_angle + k.roll;
    const double ca = std::cos(angle), sa = std::sin(angle);
    if (zone == kTreadZone) out.vertical_approach = vertical_approach;
    // A wheel above the rail is clear whatever the angle: near a vertical flange
    // face cos γ' can change sign, and the product would fake a penetration.
    if (vertical_approach <= 0 || ca <= 0) continue;
    const double approach = vertical_approach * ca;
    const double relative = approach / g.hertz_constant;
    double normal = relative * std::sqrt(relative);  // (δ/G)^(3/2)
    if (parameters_.normal_damping > 0) {
      const double approach_rate =
          (table_.rise_slope(zone, k.d_y) * k.d_y_rate - k.d_z_rate - k.roll_rate * eta_c) * ca;
      normal = std::max(0.0, normal + parameters_.normal_damping * approach_rate);
    }
    out.normal_force[zone] = normal;
    out.normal_approach[zone] = approach;
    if (normal <= 0) continue;
    out.in_contact = true;
    if (zone == kFlangeZone) out.flange_contact = true;

    // Creepages (derivation above).
    const double r = g.rolling_radius;
    const double v_x = k.speed - yaw_rate * (k.half_spacing + eta_c) - k.spin * r;
    const double v_eta = k.d_y_rate - k.speed * yaw + k.roll_rate * (r - r0);
    const double v_z = k.d_z_rate + k.roll_rate * eta_c;
    const double xi_x = v_x / speed;
    const double xi_y = (v_eta * ca + v_z * sa) / speed;
    const double xi_sp = (yaw_rate * ca - k.spin * sa) / speed;

    const double cube = std::cbrt(normal);
    const double a = g.semi_axis_a * cube, b = g.semi_axis_b * cube, ab = a * b;
    const double ab_15 = ab * std::sqrt(ab);  // (ab)^(3/2)
    double f_x = -shear_modulus * ab * g.c11 * xi_x;
    double f_t = -shear_modulus * ab * g.c22 * xi_y - shear_modulus * ab_15 * g.c23 * xi_sp;
    double m_n = shear_modulus * ab_15 * g.c23 * xi_y - shear_modulus * ab * ab * g.c33 * xi_sp;
    const double linear = std::sqrt(f_x * f_x + f_t * f_t);
    const double limit = parameters_.friction * normal;
    if (linear > 0 && limit > 0) {
      const double scale = limit * shen_hedrick_elkins(linear / limit) / linear;
      f_x *= scale;
      f_t *= scale;
      m_n *= scale;
    } else if (limit <= 0) {
      f_x = f_t = m_n = 0;
    }
    // Project onto the field-positive track frame; moments about R.
    const double f_eta = f_t * ca - normal * sa;
    const double f_z = f_t * sa + normal * ca;
    const double arm_eta = eta_c, arm_z = r0 - r;
    out.longitudinal += f_x;
    out.lateral += f_eta;
    out.vertical += f_z;
    mx += arm_eta * f_z - arm_z * f_eta;
    // moment about z: x-arm is 0; the spin moment acts about n, whose z part is cos γ'.
    mz_mirrored += -arm_eta * f_x + m_n * ca;
    // (Its η part, −sin γ', is a moment about the axle direction: it only alters the
    // spin torque, which the prescribed Ω absorbs.)
  }
  out.roll_moment = mx;
  out.yaw_moment = s * mz_mirrored;  // back to the track frame's sense
  out.rail_lateral_force = -out.lateral;
  out.rail_vertical_force = out.vertical;
}

double WheelRailContact::static_vertical_approach(double wheel_load) const {
  ContactGeometry g;
  table_.lookup(0.0, g);
  const ContactZoneGeometry& t = g[kTreadZone];
  if (!t.exists || wheel_load <= 0) return 0.0;
  const double ca = std::cos(t.contact_angle);
  const double normal = wheel_load / ca;  // vertical component of H carries the load
  return t.hertz_constant * std::pow(normal, 2.0 / 3.0) / ca;
}

}  // namespace quakerail::contact
