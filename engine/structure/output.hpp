#pragma once
// Output of a modal analysis: frequencies and participation as CSV, mode shapes
// for ParaView as a legacy VTK file (ASCII, UNSTRUCTURED_GRID: nodes, cells, one
// displacement vector field per mode; format: "VTK File Formats", Kitware).
#include <ostream>
#include <string>

#include "structure/modal.hpp"
#include "structure/model.hpp"

namespace quakerail::structure {

/// Columns: mode, frequency_hz, omega_rad_s, damping_ratio, participation_x/y/z,
/// effective_mass_x/y/z_kg, effective_mass_ratio_x/y/z.
void write_modes_csv(std::ostream& out, const ModalBasis& basis);
void write_modes_csv(const std::string& path, const ModalBasis& basis);

/// Nodes as points; trusses and beams as lines, shells as quads, solids as
/// hexahedra/tetrahedra, lumped masses as vertices; fields mode_1 … mode_n
/// (translations of each mode shape, mass-normalised).
void write_modes_vtk(std::ostream& out, const StructureModel& model, const ModalBasis& basis);
void write_modes_vtk(const std::string& path, const StructureModel& model, const ModalBasis& basis);

}  // namespace quakerail::structure
