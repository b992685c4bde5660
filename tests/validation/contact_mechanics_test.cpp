// docs/validation.md A (contact mechanics, A1–A4) and the post-derailment impact
// law (docs/model-contact.md, "Post-derailment contact").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "contact/creep.hpp"
#include "contact/hertz.hpp"
#include "contact/post_derailment.hpp"
#include "contact/wheel_rail.hpp"
#include "support/validation_record.hpp"

using namespace quakerail::contact;

// A1 [published]: r = 0.43 m rolling, rail crown 0.30 m, flat wheel transverse,
// N = 70 kN, E = 210 GPa (and 206 GPa), ν = 0.3: Hertz's ellipse from Johnson,
// Contact Mechanics (1985) §4.2 with the elliptic integrals, values as tabulated
// in docs/validation.md A1. Tolerance 1 %: the published values carry 4 digits.
TEST(ContactValidation, A1HertzWheelOnRail) {
  using quakerail::testing::expect_case;
  using quakerail::testing::Reference;
  const double n = 70e3;
  const std::string source = "Hertz (Johnson 1985 §4.2), r 0.43 m on a 0.30 m crown, 70 kN";
  auto row = [&](const std::string& id, double expected, double obtained, const std::string& unit) {
    expect_case({"A1", id, expected, obtained, unit, 0.01, true, Reference::ClosedForm, source});
  };
  const HertzSolution h = solve_hertz(1 / (2 * 0.43), 1 / (2 * 0.30), 210e9, 0.3);
  row("A1 Hertz, a (longitudinal)", 6.153, h.semi_axis_a * std::cbrt(n) * 1e3, "mm");
  row("A1 Hertz, b (lateral)", 4.841, h.semi_axis_b * std::cbrt(n) * 1e3, "mm");
  row("A1 Hertz, a/b", 1.271, h.semi_axis_a / h.semi_axis_b, "");
  row("A1 Hertz, approach δ", 0.0831, h.approach(n) * 1e3, "mm");
  row("A1 Hertz, p0", 1122, h.peak_pressure(n) / 1e6, "MPa");
  // dN/dδ = 3N/(2δ) for δ ∝ N^(2/3): the closed form of the tangent stiffness.
  row("A1 Hertz, tangent stiffness 3N/(2δ)", 1.5 * n / 0.0831e-3, h.tangent_stiffness(n), "N/m");
  const HertzSolution h206 = solve_hertz(1 / (2 * 0.43), 1 / (2 * 0.30), 206e9, 0.3);
  row("A1 with E = 206 GPa, a", 6.192, h206.semi_axis_a * std::cbrt(n) * 1e3, "mm");
  row("A1 with E = 206 GPa, b", 4.872, h206.semi_axis_b * std::cbrt(n) * 1e3, "mm");
  row("A1 with E = 206 GPa, δ", 0.0841, h206.approach(n) * 1e3, "mm");
}

// Equal curvatures give Hertz's sphere: a = b = (3NR/(4E*))^(1/3), δ = a²/R (exact, 1e-9).
TEST(ContactValidation, HertzSphereLimit) {
  const double r = 0.5, n = 1e4, e = 2.1e11, nu = 0.3, e_star = e / (2 * (1 - nu * nu));
  const HertzSolution h = solve_hertz(1 / (2 * r), 1 / (2 * r), e, nu);
  const double a = std::cbrt(3 * n * r / (4 * e_star));
  EXPECT_NEAR(h.semi_axis_a * std::cbrt(n), a, 1e-9 * a);
  EXPECT_NEAR(h.approach(n), a * a / r, 1e-9 * a * a / r);
}

// A2: Kalker's table at ν = 0.25 (Kalker 1990, Table E.3, as copied in Vollebregt's
// CONTACT, src/m_hertz.f90; docs/model-contact.md, "Creep forces"), rows at table
// points: the code must return the table's entries, 1e-9 (round-off); one row per
// coefficient, its largest deviation over the nine points.
TEST(ContactValidation, A2KalkerTableAtNuQuarter) {
  using quakerail::testing::expect_case;
  using quakerail::testing::Reference;
  struct R { double g, c11, c22, c23, c33; };
  const R a_over_b[] = {{0.1, 3.31, 2.52, 0.473, 8.28}, {0.5, 3.62, 3.01, 0.929, 1.93}, {1.0, 4.12, 3.67, 1.47, 1.19},
                        {0.3, 3.44, 2.75, 0.715, 2.96}, {0.8, 3.91, 3.41, 1.25, 1.37}};
  const R b_over_a[] = {{0.9, 4.22, 3.81, 1.59, 1.11}, {0.5, 5.10, 4.90, 2.62, 0.819}, {0.1, 11.7, 12.8, 14.6, 0.526},
                        {0.2, 7.78, 8.14, 6.63, 0.601}};
  double worst[4] = {0, 0, 0, 0};
  auto check = [&](const R& r, double g) {
    const auto c = kalker_coefficients(g, 0.25);
    const double d[4] = {c.c11 - r.c11, c.c22 - r.c22, c.c23 - r.c23, c.c33 - r.c33};
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(d[i], 0.0, 1e-9) << "g " << g << ", coefficient " << i;
      if (std::abs(d[i]) > std::abs(worst[i])) worst[i] = d[i];
    }
  };
  for (const auto& r : a_over_b) check(r, r.g);
  for (const auto& r : b_over_a) check(r, 1 / r.g);
  const char* names[4] = {"C11", "C22", "C23", "C33"};
  for (int i = 0; i < 4; ++i)
    expect_case({"A2", std::string("A2 Kalker ν = 0.25, ") + names[i] + " − table, largest of 9 points", 0.0, worst[i], "",
                 1e-9, false, Reference::Published, "Kalker (1990) table E.3, a/b = 0.1–1 and b/a = 0.1–0.9"});
}

// Interpolation: linear in g between rows, ν = 0.3 lies between the 0.25 and 0.5 columns.
TEST(ContactValidation, A2KalkerInterpolation) {
  const auto mid = kalker_coefficients(0.55, 0.25);
  EXPECT_NEAR(mid.c11, 0.5 * (3.62 + 3.72), 1e-9);
  const auto q = kalker_coefficients(1.0, 0.25), h = kalker_coefficients(1.0, 0.5), p = kalker_coefficients(1.0, 0.3);
  EXPECT_NEAR(p.c11, q.c11 + 0.2 * (h.c11 - q.c11), 1e-9);
  EXPECT_GT(p.c22, q.c22);
  EXPECT_LT(p.c22, h.c22);
  // a/b = 1 and b/a = 1 rows coincide (continuity across the two halves of the table).
  const auto just_below = kalker_coefficients(0.9999999, 0.3), just_above = kalker_coefficients(1.0000001, 0.3);
  EXPECT_NEAR(just_below.c33, just_above.c33, 1e-5);
}

// Limits g = a/b → 0 (Kalker): C11 → π²/(4(1−ν)), C22 → π²/4, g·C33 → π²/(16(1−ν)).
// The table ends at g = 0.1, where the asymptote need not hold yet; the check is that
// every column approaches its limit as g goes 0.2 → 0.1 (strictly closer), and the
// distances at g = 0.1 are printed for the record.
TEST(ContactValidation, A2KalkerSmallGLimits) {
  const double pi2 = M_PI * M_PI;
  for (double nu : {0.0, 0.25, 0.5}) {
    const auto c1 = kalker_coefficients(0.1, nu), c2 = kalker_coefficients(0.2, nu);
    const double l11 = pi2 / (4 * (1 - nu)), l22 = pi2 / 4, l33 = pi2 / (16 * (1 - nu));
    std::printf("A2 g=0.1 nu=%.2f: C11 %.3f (limit %.3f) C22 %.3f (limit %.3f) g*C33 %.4f (limit %.4f)\n", nu, c1.c11,
                l11, c1.c22, l22, 0.1 * c1.c33, l33);
    EXPECT_LT(std::abs(c1.c11 - l11), std::abs(c2.c11 - l11)) << nu;
    EXPECT_LT(std::abs(c1.c22 - l22), std::abs(c2.c22 - l22)) << nu;
    EXPECT_LT(std::abs(0.1 * c1.c33 - l33), std::abs(0.2 * c2.c33 - l33)) << nu;
  }
}

// A3: Shen–Hedrick–Elkins saturation (Shen, Hedrick & Elkins 1983), its check
// points typed to 4 digits: tolerance 5e-5, half a unit of the last digit.
TEST(ContactValidation, A3SaturationCheckPoints) {
  using quakerail::testing::expect_case;
  using quakerail::testing::Reference;
  const std::string source = "Shen, Hedrick & Elkins (1983), x − x²/3 + x³/27, 1 from x = 3";
  for (const auto& [x, published] : {std::pair{0.5, 0.4213}, {1.0, 0.7037}, {2.0, 0.9630}, {3.0, 1.0}}) {
    char id[64];
    std::snprintf(id, sizeof id, "A3 Shen–Hedrick–Elkins, x = %g", x);
    expect_case({"A3", id, published, shen_hedrick_elkins(x), "", 5e-5, false, Reference::Published, source});
  }
  EXPECT_NEAR(shen_hedrick_elkins(7.0), 1.0, 1e-12);
}

// A4: Nadal through the contact law. The left wheel of the Shinkansen profile is put
// on its flange (single-point contact), with a positive angle of attack
// (ψ = 0.02 rad) so the flange slides downwards relative to the rail and the
// saturated creep force on the wheel acts up the flange: the climbing limit.
// Q/P, read from the forces the law returns, must equal Nadal's
// (tan γ − μ)/(1 + μ tan γ), evaluated here at the typed angle; tolerance 1e-3.
// 70°: the profile's straight flange face. 68° and 60°: the profile has no
// such face; they lie on its flange-root fillet (R15 against the rail's R13
// gauge corner), where the contact angle rises with d_y, so the wheel is put
// at the d_y where the table's contact angle is that value (bisection).
namespace {

struct NadalRun {
  double q_over_p = NAN, q_over_p_right = NAN, gamma = NAN;
};

NadalRun nadal_through_the_law(double mu, double gamma_target) {
  WheelRailParameters p;
  p.friction = mu;
  auto table = ContactGeometryTable::build(make_shinkansen_arc_wheel(), make_jis60_rail(), TrackGauge{}, p);
  double d_y = table.flangeway_clearance() + 0.002;  // on the straight 70° face
  ContactGeometry g;
  if (gamma_target < 69.9 * M_PI / 180) {
    // The fillet lies within 0.6 mm past the clearance (angle 42° → 70°).
    double lo = table.flangeway_clearance(), hi = table.flangeway_clearance() + 0.0006;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      table.lookup(mid, g);
      (g[kFlangeZone].exists && g[kFlangeZone].contact_angle > gamma_target ? hi : lo) = mid;
    }
    d_y = 0.5 * (lo + hi);
  }
  table.lookup(d_y, g);
  NadalRun out;
  EXPECT_TRUE(g[kFlangeZone].exists);
  if (!g[kFlangeZone].exists) return out;
  // The tread stays clear of the rail under the 0.1 mm approach on the flange.
  EXPECT_FALSE(g[kTreadZone].exists && g[kTreadZone].rise > g[kFlangeZone].rise - 1.2e-4);
  WheelRailContact contact(std::move(table), p);
  WheelRailKinematics k;
  k.d_y = d_y;
  k.d_z = g[kFlangeZone].rise - 1e-4;  // 0.1 mm vertical approach on the flange only
  k.speed = 10.0;
  k.spin = k.speed / g[kFlangeZone].rolling_radius;  // no longitudinal creep at the flange
  k.yaw = 0.02;
  k.side = +1;
  WheelRailForces f;
  contact.evaluate(k, f);
  EXPECT_TRUE(f.flange_contact);
  EXPECT_EQ(f.normal_force[kTreadZone], 0.0);
  out.gamma = g[kFlangeZone].contact_angle;
  out.q_over_p = f.rail_lateral_force / f.rail_vertical_force;
  // The mirrored right wheel.
  k.side = -1;
  k.yaw = -0.02;
  WheelRailForces right;
  contact.evaluate(k, right);
  out.q_over_p_right = right.rail_lateral_force / right.rail_vertical_force;
  return out;
}

}  // namespace

TEST(ContactValidation, A4NadalOnTheFlange) {
  using quakerail::testing::expect_case;
  using quakerail::testing::Reference;
  struct Case { double degrees, mu; const char* where; };
  for (const Case c : {Case{70, 0.30, "flange face"}, Case{70, 0.36, "flange face"}, Case{68, 0.25, "flange root"},
                       Case{60, 0.40, "flange root"}}) {
    const double gamma = c.degrees * M_PI / 180;
    const NadalRun run = nadal_through_the_law(c.mu, gamma);
    const double nadal = (std::tan(gamma) - c.mu) / (1 + c.mu * std::tan(gamma));
    std::printf("A4 %g deg (%s), mu = %.2f: table angle %.4f deg, Q/P = %.5f, Nadal %.5f\n", c.degrees, c.where, c.mu,
                run.gamma * 180 / M_PI, run.q_over_p, nadal);
    EXPECT_NEAR(run.gamma, gamma, c.degrees == 70 ? 0.1 * M_PI / 180 : 1e-6);
    char id[96];
    std::snprintf(id, sizeof id, "A4 Nadal Q/P, %g° (%s), μ = %.2f", c.degrees, c.where, c.mu);
    expect_case({"A4", id, nadal, run.q_over_p, "", 1e-3, false, Reference::ClosedForm,
                 "Nadal (1908), (tan γ − μ)/(1 + μ tan γ)", 5});
    EXPECT_NEAR(run.q_over_p_right, run.q_over_p, 1e-12) << "the mirrored right wheel";
  }
}

// Static load: δ_Z from static_vertical_approach carries the load (relative 1e-6).
TEST(ContactValidation, StaticVerticalApproachCarriesLoad) {
  WheelRailContact contact(ContactGeometryTable::build(make_shinkansen_arc_wheel(), make_jis60_rail(), TrackGauge{},
                                                       WheelRailParameters{}),
                           WheelRailParameters{});
  const double load = 60e3;
  WheelRailKinematics k;
  k.d_z = -contact.static_vertical_approach(load);
  WheelRailForces f;
  contact.evaluate(k, f);
  std::printf("static: delta_Z = %.4f mm at %.0f N\n", -k.d_z * 1e3, load);
  EXPECT_NEAR(f.vertical, load, 1e-6 * load);
  EXPECT_GT(-k.d_z, 0.05e-3);
  EXPECT_LT(-k.d_z, 0.12e-3);
}

// The rail on its fastening, in series with the contact (docs/model.md §3
// "Wheel–rail contact before derailment", rail fastening in series).
// Source: springs in series. At the static wheel load on the tread, the total
// vertical approach is the Hertz approach plus the rail's deflection on its
// vertical spring (and the small lateral part through the contact angle): the
// law must return the load for δ_Z = δ_Hertz(P) + e·C·e·H/cos γ, and the rail
// deflection P/k_z; the incremental stiffness dP/dδ_Z is the series value
// 1/(1/k_Hertz + 1/k_z) to the contact angle's share. Tolerances 1e-6 (the
// series solve converges to 1e-12) and 0.5 % (finite differences, γ ≈ 2°).
TEST(ContactValidation, FastenerInSeriesWithTheTread) {
  WheelRailParameters rigid, soft;
  const double k_y = 50e6, k_z = 140e6;
  soft.rail_lateral_compliance = 1 / k_y;
  soft.rail_vertical_compliance = 1 / k_z;
  const auto table = ContactGeometryTable::build(make_shinkansen_arc_wheel(), make_jis60_rail(), TrackGauge{}, rigid);
  WheelRailContact on_rigid(table, rigid), on_soft(table, soft);
  const double load = 60e3;
  ContactGeometry g;
  table.lookup(0.0, g);
  const double gamma = g[kTreadZone].contact_angle, H = load / std::cos(gamma);
  const double series = (std::sin(gamma) * std::sin(gamma) / k_y + std::cos(gamma) * std::cos(gamma) / k_z) * H;
  WheelRailKinematics k;
  k.d_z = -(on_rigid.static_vertical_approach(load) + series / std::cos(gamma));
  WheelRailForces f;
  on_soft.evaluate(k, f);
  std::printf("fastener: gamma %.3f deg, rail deflection %.4f mm (P/k_z %.4f mm), %d Newton iterations\n",
              gamma * 180 / M_PI, -1e3 * f.rail_deflection_vertical, 1e3 * load / k_z, f.fastener_iterations);
  using quakerail::testing::expect_case;
  using quakerail::testing::Reference;
  const std::string source = "springs in series: Hertz approach + rail deflection, k_y 50, k_z 140 MN/m";
  expect_case({"A-fastener", "Fastener, tread at 60 kN: load carried at δ_Hertz + spring deflection", load / 1e3,
               f.vertical / 1e3, "kN", 1e-6, true, Reference::ClosedForm, source});
  expect_case({"A-fastener", "Fastener, tread: rail head vertical deflection P/k_z", 1e3 * load / k_z,
               -1e3 * f.rail_deflection_vertical, "mm", 1e-6, true, Reference::ClosedForm, source});
  expect_case({"A-fastener", "Fastener, tread: rail head lateral deflection sin γ·H/k_y", 1e3 * std::sin(gamma) * H / k_y,
               1e3 * f.rail_deflection_lateral, "mm", 1e-6 * 1e3 * load / k_y, false, Reference::ClosedForm, source});
  EXPECT_GT(f.fastener_iterations, 0);
  EXPECT_LT(f.fastener_iterations, 20);
  // Incremental stiffness at the static load.
  auto vertical_at = [&](const WheelRailContact& c, double d_z) {
    WheelRailKinematics kk = k;
    kk.d_z = d_z;
    WheelRailForces ff;
    c.evaluate(kk, ff);
    return ff.vertical;
  };
  const double h = 1e-7;
  const double k_soft = (vertical_at(on_soft, k.d_z - h) - vertical_at(on_soft, k.d_z + h)) / (2 * h);
  const double d_rigid = -on_rigid.static_vertical_approach(load);
  const double k_hertz = (vertical_at(on_rigid, d_rigid - h) - vertical_at(on_rigid, d_rigid + h)) / (2 * h);
  const double expected = 1 / (1 / k_hertz + 1 / k_z);
  std::printf("fastener: Hertz %.4g N/m, in series with %.4g N/m: %.4g (expected %.4g)\n", k_hertz, k_z, k_soft,
              expected);
  // Tolerance 0.5 %: the series value leaves out the 2° contact angle's lateral share.
  expect_case({"A-fastener", "Fastener, tread: incremental stiffness, 1/(1/k_Hertz + 1/k_z)", expected, k_soft, "N/m",
               5e-3, true, Reference::ClosedForm, "springs in series, k_Hertz = dP/dδ of the rigid law"});
  // A support 10⁶ times stiffer gives the rigid law back.
  WheelRailParameters stiff;
  stiff.rail_lateral_compliance = 1e-6 / k_y;
  stiff.rail_vertical_compliance = 1e-6 / k_z;
  WheelRailContact on_stiff(table, stiff);
  EXPECT_NEAR(vertical_at(on_stiff, d_rigid), load, 1e-4 * load);
}

// On the flange, the lateral restraint takes the flange force in series: for
// the same lateral overlap the soft rail gives way and the force is lower, by
// the series law along the flange normal: H_soft = H_rigid(δ − e·C·e·H_soft).
TEST(ContactValidation, FastenerInSeriesWithTheFlange) {
  WheelRailParameters rigid, soft;
  soft.rail_lateral_compliance = 1 / 50e6;
  soft.rail_vertical_compliance = 1 / 140e6;
  const auto table = ContactGeometryTable::build(make_shinkansen_arc_wheel(), make_jis60_rail(), TrackGauge{}, rigid);
  WheelRailContact on_rigid(table, rigid), on_soft(table, soft);
  const double d_y = table.flangeway_clearance() + 0.002;
  ContactGeometry g;
  table.lookup(d_y, g);
  ASSERT_TRUE(g[kFlangeZone].exists);
  WheelRailKinematics k;
  k.d_y = d_y;
  k.d_z = g[kFlangeZone].rise - 2e-4;
  k.speed = 10.0;
  k.spin = k.speed / g[kFlangeZone].rolling_radius;
  WheelRailForces fr, fs;
  on_rigid.evaluate(k, fr);
  on_soft.evaluate(k, fs);
  ASSERT_TRUE(fs.flange_contact);
  const double gamma = g[kFlangeZone].contact_angle;
  const double a = std::sin(gamma) * std::sin(gamma) / 50e6 + std::cos(gamma) * std::cos(gamma) / 140e6;
  const double H = fs.normal_force[kFlangeZone];
  EXPECT_LT(H, fr.normal_force[kFlangeZone]);
  // The same law at the approach reduced by the rail's yield.
  const double hertz_approach = fr.normal_approach[kFlangeZone] - a * H;
  EXPECT_NEAR(fs.normal_approach[kFlangeZone], hertz_approach, 1e-12);
  const double relative = hertz_approach / g[kFlangeZone].hertz_constant;
  quakerail::testing::expect_case({"A-fastener", "Fastener, 70° flange: H against the Hertz law at the reduced approach",
                                   1e-3 * relative * std::sqrt(relative), 1e-3 * H, "kN", 1e-9, true,
                                   quakerail::testing::Reference::ClosedForm,
                                   "springs in series along the flange normal, H = (δ_Hertz/c)^(3/2)"});
  std::printf("fastener on the flange (%.1f deg): H %.1f kN on a rigid rail, %.1f kN on its fastening; the rail "
              "head moves %.3f mm to the field side\n",
              gamma * 180 / M_PI, 1e-3 * fr.normal_force[kFlangeZone], 1e-3 * H, 1e3 * fs.rail_deflection_lateral);
  EXPECT_GT(fs.rail_deflection_lateral, 0.0);
}

namespace {
const ContactGeometryTable& derail_table() {
  static const ContactGeometryTable t =
      ContactGeometryTable::build(make_shinkansen_arc_wheel(), make_jis60_rail(), TrackGauge{}, WheelRailParameters{});
  return t;
}
}  // namespace

// Post-derailment (docs/model-contact.md, "Post-derailment contact"): a wheel resting
// on the slab at 1 mm penetration, at rest, gives k·δ (exact to 1e-9 relative: no
// friction at zero slip).
TEST(ContactValidation, PostDerailmentSlabSpring) {
  PostDerailmentContact c(derail_table());
  WheelRailKinematics k;
  k.d_y = 0.15;  // well beyond the rail on the field side
  double lowest = 1;
  for (double e = derail_table().wheel_back_face(); e < derail_table().wheel_rim_face(); e += 1e-4)
    lowest = std::min(lowest, derail_table().wheel_height(e));
  k.d_z = c.parameters().slab_top - lowest - 1e-3;
  WheelRailForces f;
  c.evaluate(k, f);
  EXPECT_NEAR(f.vertical, c.parameters().stiffness * 1e-3, 1e-3 * c.parameters().stiffness * 1e-3);
  EXPECT_NEAR(f.lateral, 0.0, 1e-6);
  EXPECT_FALSE(f.normal_force[kFlangeZone] > 0);
}

// Drop test: the effective mass falls on the slab at 1 m/s; the rebound speed over
// the impact speed must equal the set restitution 0.3 (tolerance 0.01, time step).
TEST(ContactValidation, PostDerailmentRestitution) {
  PostDerailmentContact c(derail_table());
  const double m = c.parameters().effective_mass;
  WheelRailKinematics k;
  k.d_y = 0.15;
  double lowest = 1;
  for (double e = derail_table().wheel_back_face(); e < derail_table().wheel_rim_face(); e += 1e-4)
    lowest = std::min(lowest, derail_table().wheel_height(e));
  const double touch = c.parameters().slab_top - lowest;
  k.d_z = touch + 1e-4;
  k.d_z_rate = -1.0;
  WheelRailForces f;
  const double dt = 2e-7;
  bool touched = false;
  for (int step = 0; step < 200000; ++step) {
    c.evaluate(k, f);
    if (f.in_contact) touched = true;
    k.d_z_rate += dt * f.vertical / m;  // semi-implicit Euler, no gravity
    k.d_z += dt * k.d_z_rate;
    if (touched && k.d_z > touch + 1e-5) break;
  }
  std::printf("drop test: restitution %.4f (set %.2f), damping %.4g N s/m\n", k.d_z_rate, c.parameters().restitution,
              c.damping());
  EXPECT_NEAR(k.d_z_rate / 1.0, 0.3, 0.01);
}

// Lateral impact: the back face of a field-side derailed wheel pushed 1 mm into the
// rail's field side, wheel well below the rail top: the smaller penetration is lateral.
TEST(ContactValidation, PostDerailmentLateralImpactOnRailSide) {
  const auto& t = derail_table();
  PostDerailmentContact c(t);
  const double rail_right = t.rail_centreline() - t.nominal_half_spacing() + c.parameters().rail_head_width / 2;
  WheelRailKinematics k;
  k.d_y = rail_right - t.wheel_back_face() - 1e-3;
  k.d_z = -0.1;
  WheelRailForces f;
  c.evaluate(k, f);
  EXPECT_NEAR(f.lateral, c.parameters().stiffness * 1e-3, 1e-3 * c.parameters().stiffness * 1e-3);
  EXPECT_NEAR(f.rail_lateral_force, -f.lateral, 1e-9);
}

