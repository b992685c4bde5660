// Validation of the structure module's modal analysis against closed forms and
// the NAFEMS free-vibration benchmarks (docs/validation.md C, cases C1–C3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "structure/generators.hpp"
#include "structure/modal.hpp"
#include "support/validation_record.hpp"

namespace qs = quakerail::structure;
using qs::Dof;
using quakerail::testing::expect_case;
using quakerail::testing::Reference;

namespace {

std::string mode_id(const char* prefix, int mode) { return std::string(prefix) + ", mode " + std::to_string(mode); }

// Beam of case C1 (the beam of C4; docs/validation.md C): L = 25 m, E = 2.87e9 Pa,
// I = 2.90 m⁴, m = 2303 kg/m (A = 1 m², ρ = 2303 kg/m³).
constexpr double kLength = 25.0, kE = 2.87e9, kI = 2.90, kMassPerLength = 2303.0;

double euler_bernoulli_frequency(double beta_l) {
  return beta_l * beta_l / (2.0 * M_PI * kLength * kLength) * std::sqrt(kE * kI / kMassPerLength);
}

enum class Ends { simply_supported, cantilever, fixed_fixed };

// Planar (x–z) bending: ux, uy, rx, rz held at every node so that only vertical
// bending modes remain (for Euler–Bernoulli beams axial motion is uncoupled).
qs::StructureModel c1_beam(Ends ends, int elements, const qs::BeamSection& section, double density) {
  qs::Material material{"steel-like", kE, 0.0, density, {}};
  qs::StructureModel model = qs::make_beam_line(kLength, elements, material, section);
  for (int id = 1; id <= elements + 1; ++id) model.add_support(id, {Dof::ux, Dof::uy, Dof::rx, Dof::rz});
  const int last = elements + 1;
  switch (ends) {
    case Ends::simply_supported:
      model.add_support(1, {Dof::uz});
      model.add_support(last, {Dof::uz});
      break;
    case Ends::cantilever:
      model.add_support(1, {Dof::uz, Dof::ry});
      break;
    case Ends::fixed_fixed:
      model.add_support(1, {Dof::uz, Dof::ry});
      model.add_support(last, {Dof::uz, Dof::ry});
      break;
  }
  return model;
}

qs::BeamSection c1_section() { return {"c1", 1.0, kI, kI, 2 * kI, 0.0, 0.0, false, {}}; }

}  // namespace

// Source: docs/validation.md C1; Euler–Bernoulli f = (βL)²/(2πL²)·sqrt(EI/m) with βL
// from Blevins, Formulas for Natural Frequency and Mode Shape (1979), Table 8-1.
// Tolerance 0.01 %: 40 cubic elements with consistent mass converge as (h/λ)⁴,
// measured ≤ 0.002 % for these modes (a factor 5 above it).
constexpr double kBeamTolerance = 1e-4;
const char* const kBlevins = "Euler–Bernoulli, βL from Blevins (1979) Table 8-1";

TEST(StructureC1, SimplySupportedBeamFrequencies) {
  const auto basis = qs::modal_analysis(c1_beam(Ends::simply_supported, 40, c1_section(), kMassPerLength), {.mode_count = 4});
  const double published[] = {4.778, 19.11, 43.00};
  for (int n = 1; n <= 3; ++n) {
    const double expected = euler_bernoulli_frequency(n * M_PI);
    expect_case({"C1", mode_id("C1 simply supported beam, 40 elements", n), expected, basis.frequencies(n - 1), "Hz",
                 kBeamTolerance, true, Reference::ClosedForm, kBlevins, 5});
    EXPECT_NEAR(expected, published[n - 1], 0.001 * published[n - 1]);  // the table's rounding
  }
}

TEST(StructureC1, CantileverBeamFrequencies) {
  const auto basis = qs::modal_analysis(c1_beam(Ends::cantilever, 40, c1_section(), kMassPerLength), {.mode_count = 5});
  const double beta_l[] = {1.8751, 4.6941, 7.8548, 10.9955};
  for (int n = 0; n < 4; ++n) {
    const double expected = euler_bernoulli_frequency(beta_l[n]);
    expect_case({"C1", mode_id("C1 cantilever", n + 1), expected, basis.frequencies(n), "Hz", kBeamTolerance, true,
                 Reference::ClosedForm, kBlevins, 5});
  }
}

TEST(StructureC1, FixedFixedBeamFrequencies) {
  const auto basis = qs::modal_analysis(c1_beam(Ends::fixed_fixed, 40, c1_section(), kMassPerLength), {.mode_count = 5});
  const double beta_l[] = {4.7300, 7.8532, 10.9956, 14.1372};
  for (int n = 0; n < 4; ++n) {
    const double expected = euler_bernoulli_frequency(beta_l[n]);
    expect_case({"C1", mode_id("C1 fixed–fixed", n + 1), expected, basis.frequencies(n), "Hz", kBeamTolerance, true,
                 Reference::ClosedForm, kBlevins, 5});
  }
}

// Lumped mass converges too (more slowly, as (h/λ)²): 80 elements, 0.5 %.
TEST(StructureC1, SimplySupportedBeamLumpedMass) {
  auto model = c1_beam(Ends::simply_supported, 80, c1_section(), kMassPerLength);
  model.mass_kind = qs::MassMatrixKind::lumped;
  const auto basis = qs::modal_analysis(model, {.mode_count = 4});
  for (int n = 1; n <= 3; ++n) {
    const double expected = euler_bernoulli_frequency(n * M_PI);
    expect_case({"C1", mode_id("C1 simply supported beam, 80 elements, lumped mass", n), expected,
                 basis.frequencies(n - 1), "Hz", 0.005, true, Reference::ClosedForm, kBlevins, 5});
  }
}

// Source: the C1 beam (docs/validation.md C) meshed with hex8 solids (incompatible
// modes) against the simply supported Timoshenko beam's closed form: for
// k = nπ/L, (ρ²I/κG)·ω⁴ − (ρA + ρI·k²·(1 + E/κG))·ω² + EI·k⁴ = 0, the lower root
// (Timoshenko 1921; Han, Benaroya & Wei 1999, J. Sound Vib. 225, eq. 60), shear
// coefficient κ = 10(1+ν)/(12+11ν) = 5/6 at ν = 0 (Cowper 1966). ν = 0 so
// that 1-D beam theory applies (no anticlastic stiffening of the wide
// section). Section 4.35 m × 2 m gives I = 2.90 m⁴; ρ = 2303/8.7 kg/m³; simply
// supported on the neutral axis. Tolerance 2 %: 50×2×4 linear elements (the
// mesh error of a 3-D discretisation, measured up to 0.2 % at mode 3).
TEST(StructureSolidBeam, Hex8AgreesWithTimoshenkoBeamTheory) {
  const double width = 12.0 * kI / 8.0, depth = 2.0, area = width * depth, density = kMassPerLength / area;
  const int nx = 50, ny = 2, nz = 4;
  qs::Material material{"c1-solid", kE, 0.0, density, {}};
  qs::StructureModel solid = qs::make_solid_bar(kLength, width, depth, nx, ny, nz, material);
  const auto id = [&](int i, int j, int k) { return 1 + i + j * (nx + 1) + k * (nx + 1) * (ny + 1); };
  for (int i : {0, nx})
    for (int j = 0; j <= ny; ++j) solid.add_support(id(i, j, nz / 2), {Dof::uz});
  solid.add_support(id(0, ny / 2, nz / 2), {Dof::ux, Dof::uy});
  solid.add_support(id(nx, ny / 2, nz / 2), {Dof::uy});
  const auto solid_basis = qs::modal_analysis(solid, {.mode_count = 20});

  // Vertical bending modes: the neutral-axis centre line moves vertically.
  std::vector<double> solid_vertical;
  for (int m = 0; m < solid_basis.mode_count(); ++m) {
    double uz = 0, uy = 0, uz_max = 0;
    for (int i = 0; i <= nx; ++i) {
      const int node = solid.find_node(id(i, ny / 2, nz / 2));
      uz += std::pow(solid_basis.shapes(node * 6 + 2, m), 2);
      uy += std::pow(solid_basis.shapes(node * 6 + 1, m), 2);
    }
    for (std::size_t n = 0; n < solid.nodes.size(); ++n)
      uz_max = std::max(uz_max, std::abs(solid_basis.shapes(static_cast<Eigen::Index>(n) * 6 + 2, m)));
    if (uz > uy && std::sqrt(uz / (nx + 1)) > 0.3 * uz_max) solid_vertical.push_back(solid_basis.frequencies(m));
  }
  ASSERT_GE(solid_vertical.size(), 3u);

  const double shear_modulus = kE / 2.0, kappa = 5.0 / 6.0;  // ν = 0
  for (int n = 1; n <= 3; ++n) {
    const double k = n * M_PI / kLength;
    const double qa = density * density * kI / (kappa * shear_modulus);
    const double qb = density * area + density * kI * k * k * (1.0 + kE / (kappa * shear_modulus));
    const double qc = kE * kI * std::pow(k, 4);
    const double omega2 = (qb - std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
    const double expected = std::sqrt(omega2) / (2.0 * M_PI);
    expect_case({"C1", mode_id("C1 solid hex8 50×2×4, ν = 0, simply supported", n), expected,
                 solid_vertical[static_cast<std::size_t>(n - 1)], "Hz", 0.02, true, Reference::ClosedForm,
                 "Timoshenko beam, κ = 5/6 (Cowper 1966)", 5});
  }
}

// Source: NAFEMS, Selected Benchmarks for Natural Frequency Analysis (1990),
// test FV12 (free thin square plate 10 × 10 × 0.05 m, E = 200 GPa, ν = 0.3,
// ρ = 8000 kg/m³): modes 7–9 at 1.622, 2.360, 2.922 Hz after six rigid-body
// modes (docs/validation.md C2). Mesh 16 × 16 MITC4. Tolerance 2 %.
TEST(StructureC2, NafemsFv12FreePlate) {
  qs::Material steel{"steel", 200e9, 0.3, 8000.0, {}};
  const auto basis = qs::modal_analysis(qs::make_plate(10.0, 10.0, 16, 16, steel, 0.05), {.mode_count = 12});
  for (int m = 0; m < 6; ++m) EXPECT_LT(basis.frequencies(m), 0.01) << "rigid-body mode " << m + 1;
  const double expected[] = {1.622, 2.360, 2.922};
  for (int n = 0; n < 3; ++n) {
    expect_case({"C2", mode_id("C2 NAFEMS FV12 free plate, 16×16 MITC4", 7 + n), expected[n], basis.frequencies(6 + n),
                 "Hz", 0.02, true, Reference::Published, "NAFEMS (1990), FV12", 5});
  }
}

// Source: Kirchhoff plate, simply supported on all edges: f_mn = (π/2)[(m/a)² +
// (n/b)²]·sqrt(D/(ρh)) (Leissa, Vibration of Plates, NASA SP-160, 1969, §4.1), same
// plate as FV12 (docs/validation.md C3). Mesh 32 × 32 MITC4. Tolerance 2 %.
TEST(StructureC3, SimplySupportedSquarePlate) {
  qs::Material steel{"steel", 200e9, 0.3, 8000.0, {}};
  const int n = 32;
  qs::StructureModel plate = qs::make_plate(10.0, 10.0, n, n, steel, 0.05);
  for (const auto& node : plate.nodes) {
    plate.add_support(node.id, {Dof::ux, Dof::uy, Dof::rz});  // membrane and drilling: uncoupled here
    const double x = node.position.x(), y = node.position.y();
    if (x < 1e-9 || y < 1e-9 || x > 10.0 - 1e-9 || y > 10.0 - 1e-9) plate.add_support(node.id, {Dof::uz});
  }
  const auto basis = qs::modal_analysis(plate, {.mode_count = 8});
  const double d = 200e9 * std::pow(0.05, 3) / (12.0 * (1 - 0.09));
  const double root = std::sqrt(d / (8000.0 * 0.05));
  const int mn[5][2] = {{1, 1}, {1, 2}, {2, 1}, {2, 2}, {1, 3}};
  for (int k = 0; k < 5; ++k) {
    const double expected = M_PI / 2.0 * (std::pow(mn[k][0] / 10.0, 2) + std::pow(mn[k][1] / 10.0, 2)) * root;
    char id[80];
    std::snprintf(id, sizeof id, "C3 simply supported plate, 32×32 MITC4, (m, n) = (%d, %d)", mn[k][0], mn[k][1]);
    expect_case({"C3", id, expected, basis.frequencies(k), "Hz", 0.02, true, Reference::ClosedForm,
                 "Kirchhoff plate (Leissa 1969, §4.1)", 5});
  }
}
