#include "structure/model.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <sstream>

#include "structure/assembly.hpp"

namespace quakerail::structure {

const char* dof_name(Dof dof) {
  static const char* names[] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  return names[static_cast<int>(dof)];
}

int StructureModel::add_node(int id, const Eigen::Vector3d& position, SourceLocation where) {
  const int existing = find_node(id);
  if (existing >= 0)
    throw InputError(where, "node " + std::to_string(id) + " is defined twice (first at " +
                                nodes[static_cast<std::size_t>(existing)].where.to_string() + ")");
  if (!position.allFinite())
    throw InputError(where, "node " + std::to_string(id) + " has a non-finite coordinate");
  nodes.push_back({id, position, std::move(where)});
  return static_cast<int>(nodes.size()) - 1;
}

void StructureModel::add_material(Material material) { materials.push_back(std::move(material)); }
void StructureModel::add_beam_section(BeamSection section) { beam_sections.push_back(std::move(section)); }
void StructureModel::add_shell_section(ShellSection section) { shell_sections.push_back(std::move(section)); }

void StructureModel::add_support(int node_id, std::initializer_list<Dof> dofs, SourceLocation where) {
  Support support;
  support.node = node_id;
  support.where = std::move(where);
  if (dofs.size() == 0) support.fixed.fill(true);
  for (Dof dof : dofs) support.fixed[static_cast<std::size_t>(dof)] = true;
  supports.push_back(std::move(support));
}

void StructureModel::add_equal_dof(int leader, int follower, std::initializer_list<Dof> dofs,
                                   SourceLocation where) {
  EqualDofConstraint constraint;
  constraint.leader = leader;
  constraint.follower = follower;
  constraint.where = std::move(where);
  for (Dof dof : dofs) constraint.tied[static_cast<std::size_t>(dof)] = true;
  constraints.push_back(std::move(constraint));
}

int StructureModel::find_node(int id) const {
  // Linear scan is fine for the builder's duplicate check at small sizes; large
  // models go through assemble(), which builds a hash map once.
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].id == id) return static_cast<int>(i);
  return -1;
}

int StructureModel::node_index(int id, const SourceLocation& referrer) const {
  const int index = find_node(id);
  if (index < 0) throw InputError(referrer, "unknown node " + std::to_string(id));
  return index;
}

const Material& StructureModel::material(const std::string& name, const SourceLocation& referrer) const {
  for (const auto& m : materials)
    if (m.name == name) return m;
  throw InputError(referrer, "unknown material '" + name + "'");
}

const BeamSection& StructureModel::beam_section(const std::string& name, const SourceLocation& referrer) const {
  for (const auto& s : beam_sections)
    if (s.name == name) return s;
  throw InputError(referrer, "unknown beam section '" + name + "'");
}

const ShellSection& StructureModel::shell_section(const std::string& name, const SourceLocation& referrer) const {
  for (const auto& s : shell_sections)
    if (s.name == name) return s;
  throw InputError(referrer, "unknown shell section '" + name + "'");
}

void validate(const StructureModel& model) {
  const AssembledSystem system = assemble(model);  // throws for element-level problems
  if (system.dofs.equation_count == 0)
    throw InputError(model.where, "the structure has no free degree of freedom");

  // Zero mass: no translational mass at all (a massless structure has no modes).
  double translational_mass = 0.0;
  for (int d = 0; d < 3; ++d)
    translational_mass += system.influence.col(d).dot(system.mass * system.influence.col(d));
  if (!(translational_mass > 0.0))
    throw InputError(model.where,
                     "the structure has zero mass: give materials a positive density or add lumped masses");

  if (model.supports.empty()) return;  // a free structure is allowed (rigid-body modes)

  // Mechanism: with supports, K must be positive definite. A zero or negative pivot
  // of the LDLᵀ factorisation (relative to the DOF's own diagonal) names a DOF that
  // nothing restrains.
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor(system.stiffness);
  const Eigen::VectorXd diagonal = system.stiffness.diagonal();
  const auto& pivots = factor.vectorD();
  const auto& inverse_permutation = factor.permutationPinv().indices();
  constexpr double kRelativePivotTolerance = 1e-10;
  for (Eigen::Index k = 0; k < pivots.size(); ++k) {
    const int equation = inverse_permutation(k);
    const double reference = std::abs(diagonal(equation));
    if (factor.info() != Eigen::Success || !(pivots(k) > kRelativePivotTolerance * reference)) {
      const auto [node_index, dof] = system.dofs.owner[static_cast<std::size_t>(equation)];
      const Node& node = model.nodes[static_cast<std::size_t>(node_index)];
      std::ostringstream message;
      message << "the structure is a mechanism (singular stiffness): DOF " << dof_name(dof) << " of node "
              << node.id << " is not restrained by the elements and supports";
      throw InputError(node.where, message.str());
    }
  }
}

}  // namespace quakerail::structure
