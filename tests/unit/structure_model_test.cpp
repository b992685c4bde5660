// Unit tests of the structure module: model checks (error paths with message and
// location), assembly, modal quantities, rail lines, output, springs.
#include <gtest/gtest.h>

#include <sstream>

#include "structure/assembly.hpp"
#include "structure/generators.hpp"
#include "structure/modal.hpp"
#include "structure/output.hpp"

namespace qs = quakerail::structure;
using qs::Dof;
using quakerail::InputError;
using quakerail::SourceLocation;

namespace {

SourceLocation line(int n) { return {"scenes/bridge.xml", n}; }

qs::StructureModel small_frame() {
  qs::StructureModel model;
  model.where = line(1);
  model.add_material({"concrete", 30e9, 0.2, 2500.0, line(2)});
  model.add_beam_section({"b", 0.5, 0.04, 0.03, 0.05, 0.0, 0.0, false, line(3)});
  model.add_node(1, {0, 0, 0}, line(4));
  model.add_node(2, {0, 0, 5}, line(5));
  model.add_node(3, {6, 0, 5}, line(6));
  model.add_node(4, {6, 0, 0}, line(7));
  model.add_beam({{1, 2}, "concrete", "b", std::nullopt, line(8)});
  model.add_beam({{2, 3}, "concrete", "b", std::nullopt, line(9)});
  model.add_beam({{3, 4}, "concrete", "b", std::nullopt, line(10)});
  model.add_support(1, {}, line(11));
  model.add_support(4, {}, line(12));
  return model;
}

template <typename F>
void expect_input_error(F&& f, int expected_line, const std::string& fragment) {
  try {
    f();
    FAIL() << "expected an InputError containing '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, expected_line) << e.what();
    EXPECT_EQ(e.where().file, "scenes/bridge.xml");
    EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(StructureModel, ValidFrameValidates) { EXPECT_NO_THROW(qs::validate(small_frame())); }

TEST(StructureModel, MechanismIsReported) {
  auto model = small_frame();
  model.supports.pop_back();
  model.add_support(4, {Dof::uz}, line(12));  // a roller: the frame sways freely? no: node 1 is clamped
  EXPECT_NO_THROW(qs::validate(model));
  // Pins at both feet with a hinge-free portal is fine; a beam on two rollers is not.
  qs::StructureModel beam = small_frame();
  beam.beams.clear();
  beam.supports.clear();
  beam.add_beam({{2, 3}, "concrete", "b", std::nullopt, line(9)});
  beam.add_support(2, {Dof::uz}, line(11));
  beam.add_support(3, {Dof::uz}, line(12));
  expect_input_error([&] { qs::validate(beam); }, 5, "mechanism");
}

TEST(StructureModel, ZeroMassIsReported) {
  auto model = small_frame();
  model.materials[0].density = 0.0;
  expect_input_error([&] { qs::validate(model); }, 1, "zero mass");
}

TEST(StructureModel, MissingMaterialIsReported) {
  auto model = small_frame();
  model.beams[1].material = "steel";
  expect_input_error([&] { qs::validate(model); }, 9, "unknown material 'steel'");
}

TEST(StructureModel, RepeatedNodeIsReported) {
  auto model = small_frame();
  model.add_shell({{1, 2, 2, 3}, "concrete", "s", line(20)});
  expect_input_error([&] { qs::validate(model); }, 20, "node 2 more than once");
}

TEST(StructureModel, NonPositiveThicknessIsReported) {
  auto model = small_frame();
  model.add_shell_section({"s", 0.0, line(21)});
  model.add_shell({{1, 2, 3, 4}, "concrete", "s", line(22)});
  expect_input_error([&] { qs::validate(model); }, 21, "thickness must be positive");
}

TEST(StructureModel, NonPositiveSectionValueIsReported) {
  auto model = small_frame();
  model.beam_sections[0].inertia_y = -1.0;
  expect_input_error([&] { qs::validate(model); }, 3, "I_y must be positive");
}

TEST(StructureModel, UnknownNodeAndDuplicateNodeAreReported) {
  auto model = small_frame();
  model.add_truss({{1, 99}, "concrete", 0.01, line(30)});
  expect_input_error([&] { qs::validate(model); }, 30, "unknown node 99");
  expect_input_error([&] { model.add_node(2, {1, 1, 1}, line(31)); }, 31, "node 2 is defined twice");
}

TEST(StructureModel, BadSpringParametersAreReported) {
  auto model = small_frame();
  qs::HysteresisParameters law;
  law.initial_stiffness = 1e7;
  law.yield_force = -1.0;
  model.add_nonlinear_spring({2, std::nullopt, Dof::ux, law, line(40)});
  expect_input_error([&] { qs::validate(model); }, 40, "yield force must be positive");
}

TEST(StructureAssembly, SymmetricMatricesAndTotalMass) {
  auto model = small_frame();
  model.add_mass({3, 1000.0, Eigen::Vector3d::Zero(), line(50)});
  const auto system = qs::assemble(model);
  EXPECT_EQ(system.dofs.equation_count, 12);  // two free nodes × 6
  const Eigen::MatrixXd k = system.stiffness, m = system.mass;
  EXPECT_LT((k - k.transpose()).norm(), 1e-9 * k.norm());
  EXPECT_LT((m - m.transpose()).norm(), 1e-12 * m.norm());
  // Free-DOF translational mass: the beam between nodes 2 and 3 fully, the
  // columns partly (their consistent mass couples to the fixed feet).
  const double x_mass = system.influence.col(0).dot(m * system.influence.col(0));
  EXPECT_GT(x_mass, 2500.0 * 0.5 * 6 + 1000.0);
  EXPECT_LT(x_mass, 2500.0 * 0.5 * 16 + 1000.0);
}

TEST(StructureAssembly, TrussAndSolidNodesDropUnusedRotations) {
  qs::StructureModel model;
  model.add_material({"steel", 210e9, 0.3, 7850.0, {}});
  model.add_node(1, {0, 0, 0});
  model.add_node(2, {1, 0, 0});
  model.add_truss({{1, 2}, "steel", 1e-3, {}});
  model.add_support(1);
  model.add_support(2, {Dof::uy, Dof::uz});
  const auto system = qs::assemble(model);
  EXPECT_EQ(system.dofs.equation_count, 1);
  EXPECT_NO_THROW(qs::validate(model));
  const auto basis = qs::modal_analysis(model, {.mode_count = 1});
  // One DOF: k = EA/L, m = ρAL/3 (consistent) → ω² = 3E/(ρL²).
  EXPECT_NEAR(basis.eigenvalues(0), 3 * 210e9 / 7850.0, 1e-9 * 3 * 210e9 / 7850.0);
}

TEST(StructureAssembly, EqualDofConstraintSharesTheEquation) {
  auto model = small_frame();
  model.add_node(5, {6, 0, 5}, line(60));
  model.beams[1].nodes = {2, 5};  // girder ends on node 5, tied to the column top 3 in translations
  model.add_equal_dof(3, 5, {Dof::ux, Dof::uy, Dof::uz}, line(61));
  const auto system = qs::assemble(model);
  EXPECT_EQ(system.dofs.equation(2, Dof::uz), system.dofs.equation(4, Dof::uz));
  EXPECT_NE(system.dofs.equation(2, Dof::ry), system.dofs.equation(4, Dof::ry));
  EXPECT_NO_THROW(qs::validate(model));  // a pinned girder on the portal is not a mechanism
}

TEST(StructureModal, MassNormalisedAndParticationSumsToTotalMass) {
  qs::Material material{"c", 30e9, 0.2, 2500.0, {}};
  qs::BeamSection section{"s", 1.0, 0.1, 0.1, 0.15, 0.0, 0.0, false, {}};
  auto model = qs::make_beam_line(10.0, 10, material, section);
  model.add_support(1);
  const auto system = qs::assemble(model);
  const auto basis = qs::modal_analysis(system, {.mode_count = system.dofs.equation_count - 2});
  // φᵀMφ = 1 (checked via the full-DOF shapes compressed back to equations).
  Eigen::MatrixXd phi(system.dofs.equation_count, basis.mode_count());
  for (std::size_t s = 0; s < system.dofs.equation_of.size(); ++s)
    if (system.dofs.equation_of[s] >= 0) phi.row(system.dofs.equation_of[s]) = basis.shapes.row(static_cast<Eigen::Index>(s));
  const Eigen::MatrixXd gram = phi.transpose() * system.mass * phi;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff(), 1e-8);
  // Nearly all modes: the effective masses add up to (almost) the total mass.
  for (int d = 0; d < 3; ++d) EXPECT_GT(basis.effective_mass.col(d).sum(), 0.98 * basis.total_mass(d));
}

TEST(StructureModal, CutoffFrequencyAndRayleighDamping) {
  qs::GirderBridgeParameters bridge;
  const auto model = qs::make_girder_bridge(bridge);
  qs::ModalDamping damping;
  damping.rayleigh_mass = 0.5;
  damping.rayleigh_stiffness = 1e-3;
  const auto basis = qs::modal_analysis(model, {.mode_count = 2, .cutoff_frequency = 50.0}, damping);
  ASSERT_GT(basis.mode_count(), 2);
  EXPECT_LE(basis.frequencies.maxCoeff(), 50.0);
  for (int i = 0; i < basis.mode_count(); ++i) {
    const double w = basis.circular_frequencies(i);
    EXPECT_NEAR(basis.damping_ratios(i), 0.5 / (2 * w) + 1e-3 * w / 2, 1e-12);
  }
}

TEST(StructureModal, RailLineFollowsTheBeam) {
  qs::GirderBridgeParameters bridge;
  auto model = qs::make_girder_bridge(bridge);
  const auto basis = qs::modal_analysis(model, {.mode_count = 6});
  std::vector<int> chain;
  for (int i = 1; i <= bridge.elements + 1; ++i) chain.push_back(i);
  const Eigen::Vector3d offset(0, 0.7175, 1.0);  // left rail, 1 m above the axis
  qs::RailLine rail(model, chain, offset);
  EXPECT_NEAR(rail.length(), bridge.span, 1e-12);
  // At a node, the rail displacement is u + θ × r.
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(basis.mode_count(), 1.0, 2.0);
  const auto node = basis.node_displacement(5, q);
  const Eigen::Vector3d expected = node.head<3>() + node.tail<3>().cross(offset);
  EXPECT_LT((rail.displacement(basis, bridge.span * 5 / bridge.elements, q) - expected).norm(), 1e-12 * expected.norm());
  // Between nodes, the first vertical mode (a sine) is interpolated to Hermite accuracy.
  int vertical = -1;
  for (int i = 0; i < basis.mode_count() && vertical < 0; ++i)
    if (basis.effective_mass(i, 2) > 0.5 * basis.total_mass(2)) vertical = i;
  ASSERT_GE(vertical, 0);
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(basis.mode_count());
  unit(vertical) = 1.0;
  const double mid = basis.node_displacement(bridge.elements / 2, unit)(2);
  const double s = 0.37 * bridge.span;
  EXPECT_NEAR(rail.displacement(basis, s, unit).z(), mid * std::sin(M_PI * s / bridge.span), 1e-4 * std::abs(mid));
}

TEST(StructureOutput, CsvAndVtk) {
  auto model = small_frame();
  const auto basis = qs::modal_analysis(model, {.mode_count = 3});
  std::ostringstream csv, vtk;
  qs::write_modes_csv(csv, basis);
  qs::write_modes_vtk(vtk, model, basis);
  EXPECT_NE(csv.str().find("mode,frequency_hz"), std::string::npos);
  const std::string table = csv.str();
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 4);
  EXPECT_NE(vtk.str().find("POINTS 4 double"), std::string::npos);
  EXPECT_NE(vtk.str().find("CELLS 3 9"), std::string::npos);
  EXPECT_NE(vtk.str().find("VECTORS mode_3 double"), std::string::npos);
}

TEST(StructureHysteresis, TrialCommitRevertAndRestore) {
  qs::HysteresisParameters law;
  law.kind = qs::HysteresisKind::takeda;
  law.initial_stiffness = 1e7;
  law.yield_force = 1e4;
  law.post_yield_ratio = 0.1;
  qs::HysteresisSpring spring(law);
  spring.trial(5e-3);
  spring.commit();
  const qs::HysteresisState saved = spring.committed_state();
  const double f1 = spring.trial(-2e-3).force;
  spring.revert();
  EXPECT_DOUBLE_EQ(spring.committed_state().force, saved.force);
  EXPECT_DOUBLE_EQ(spring.trial(-2e-3).force, f1);  // same trial from the same state
  spring.commit();
  qs::HysteresisSpring copy(law);
  copy.restore(saved);
  EXPECT_DOUBLE_EQ(copy.trial(-2e-3).force, f1);
}

#include "structure/modal_integration.hpp"

// The two evaluations of the exact step coefficients (power series below
// max(ωΔt, cΔt) = 1, matrix exponential above) agree where they meet.
TEST(StructureIntegration, SeriesAndExponentialBranchesAgree) {
  for (double zeta : {0.0, 0.05, 0.7, 1.0, 2.0}) {
    const double omega = 10.0, c = 2 * zeta * omega;
    const double x_limit = 1.0 / std::max(omega, c);
    const auto below = qs::exact_step_coefficients(omega * omega, c, x_limit * (1 - 1e-12));
    const auto above = qs::exact_step_coefficients(omega * omega, c, x_limit * (1 + 1e-12));
    const double* a = &below.q_from_q;
    const double* b = &above.q_from_q;
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(a[i], b[i], 1e-11 * (std::abs(a[i]) + 1e-30)) << "zeta " << zeta << " coefficient " << i;
  }
}

TEST(StructureGenerators, ViaductIsAValidStructure) {
  qs::ViaductParameters p;
  p.blocks = 2;
  std::vector<int> centre;
  const auto model = qs::make_viaduct(p, {}, &centre);
  EXPECT_NO_THROW(qs::validate(model));
  EXPECT_EQ(centre.size(), 2u * (p.spans_per_block * p.slab_elements_per_span + 1));
  const auto basis = qs::modal_analysis(model, {.mode_count = 6});
  // The lowest mode of a rigid-frame block on 8 m columns is a sway mode:
  // lateral or longitudinal participation dominates the vertical one.
  EXPECT_GT(std::max(basis.effective_mass(0, 0), basis.effective_mass(0, 1)), basis.effective_mass(0, 2));
  EXPECT_GT(basis.frequencies(0), 0.5);
  EXPECT_LT(basis.frequencies(0), 10.0);
}
