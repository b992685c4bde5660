#pragma once
// Reader for Gmsh meshes (.msh, ASCII formats 2.2 and 4.1) into a StructureModel:
// nodes, 2-node lines → beams, 4-node quadrangles → shells, 4-node tetrahedra and
// 8-node hexahedra → solids (Gmsh's node order is the one the elements expect).
// Points (and line/surface elements in a solid mesh, which Gmsh writes for
// physical groups) are skipped only when asked; unsupported types are errors
// with the file and line.
#include <Eigen/Core>
#include <string>

#include "structure/model.hpp"

namespace quakerail::structure {

struct GmshOptions {
  std::string material;        ///< of every element
  std::string beam_section;    ///< for lines (empty: lines are an error)
  std::string shell_section;   ///< for quadrangles (empty: quadrangles are an error)
  int id_offset = 0;           ///< added to the file's node ids
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  SourceLocation where;        ///< where the mesh was asked for (for messages about the options)
};

/// Appends the mesh's nodes and elements to `model`. Throws InputError with
/// file:line for malformed files, unsupported versions or element types.
void read_gmsh(const std::string& path, const GmshOptions& options, StructureModel& model);

}  // namespace quakerail::structure
