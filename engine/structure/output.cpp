#include "structure/output.hpp"

#include <fstream>
#include <iomanip>
#include <unordered_map>

namespace quakerail::structure {
namespace {
std::ofstream open_for_writing(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError({path, 0}, "cannot open the file for writing");
  out << std::setprecision(10);
  return out;
}
}  // namespace

void write_modes_csv(std::ostream& out, const ModalBasis& basis) {
  out << "mode,frequency_hz,omega_rad_s,damping_ratio,participation_x,participation_y,participation_z,"
         "effective_mass_x_kg,effective_mass_y_kg,effective_mass_z_kg,effective_mass_ratio_x,"
         "effective_mass_ratio_y,effective_mass_ratio_z\n";
  for (int i = 0; i < basis.mode_count(); ++i) {
    out << i + 1 << ',' << basis.frequencies(i) << ',' << basis.circular_frequencies(i) << ','
        << basis.damping_ratios(i);
    for (int d = 0; d < 3; ++d) out << ',' << basis.participation(i, d);
    for (int d = 0; d < 3; ++d) out << ',' << basis.effective_mass(i, d);
    for (int d = 0; d < 3; ++d)
      out << ',' << (basis.total_mass(d) > 0 ? basis.effective_mass(i, d) / basis.total_mass(d) : 0.0);
    out << '\n';
  }
}

void write_modes_csv(const std::string& path, const ModalBasis& basis) {
  auto out = open_for_writing(path);
  write_modes_csv(out, basis);
}

void write_modes_vtk(std::ostream& out, const StructureModel& model, const ModalBasis& basis) {
  std::unordered_map<int, int> index_of;
  for (std::size_t i = 0; i < model.nodes.size(); ++i) index_of[model.nodes[i].id] = static_cast<int>(i);
  struct Cell {
    int vtk_type;
    std::vector<int> points;
  };
  std::vector<Cell> cells;
  const auto indices = [&](const auto& ids) {
    std::vector<int> points;
    for (int id : ids) points.push_back(index_of.at(id));
    return points;
  };
  for (const auto& e : model.trusses) cells.push_back({3, indices(e.nodes)});  // VTK_LINE
  for (const auto& e : model.beams) cells.push_back({3, indices(e.nodes)});
  for (const auto& e : model.shells) cells.push_back({9, indices(e.nodes)});  // VTK_QUAD
  for (const auto& e : model.solids)
    cells.push_back({e.shape == SolidShape::hex8 ? 12 : 10, indices(e.nodes)});  // HEXAHEDRON / TETRA
  for (const auto& m : model.masses) cells.push_back({1, {index_of.at(m.node)}});  // VTK_VERTEX
  std::size_t size = 0;
  for (const auto& c : cells) size += c.points.size() + 1;

  out << "# vtk DataFile Version 3.0\nquakerail structure modes\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  out << "POINTS " << model.nodes.size() << " double\n";
  for (const auto& n : model.nodes) out << n.position.x() << ' ' << n.position.y() << ' ' << n.position.z() << '\n';
  out << "CELLS " << cells.size() << ' ' << size << '\n';
  for (const auto& c : cells) {
    out << c.points.size();
    for (int p : c.points) out << ' ' << p;
    out << '\n';
  }
  out << "CELL_TYPES " << cells.size() << '\n';
  for (const auto& c : cells) out << c.vtk_type << '\n';
  out << "POINT_DATA " << model.nodes.size() << '\n';
  for (int m = 0; m < basis.mode_count(); ++m) {
    out << "VECTORS mode_" << m + 1 << " double\n";
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
      const auto row = static_cast<Eigen::Index>(n) * kDofsPerNode;
      out << basis.shapes(row, m) << ' ' << basis.shapes(row + 1, m) << ' ' << basis.shapes(row + 2, m) << '\n';
    }
  }
}

void write_modes_vtk(const std::string& path, const StructureModel& model, const ModalBasis& basis) {
  auto out = open_for_writing(path);
  write_modes_vtk(out, model, basis);
}

}  // namespace quakerail::structure
