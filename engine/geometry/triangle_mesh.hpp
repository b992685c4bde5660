#pragma once
// Triangle meshes of bodies and structures (car body, bogie, wheelset, deck and
// walls), loaded from files through assimp (OBJ, STL, glTF, PLY, and what else
// assimp reads). Coordinates are in metres in the mesh's own frame; a scene
// places the mesh with a pose.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace quakerail::geometry {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;  ///< m, mesh frame
  std::vector<Eigen::Vector3d> normals;   ///< unit vertex normals, one per vertex
  std::vector<Eigen::Vector3i> triangles; ///< vertex indices, counter-clockwise seen from outside
  std::string source;                     ///< file it came from, for messages

  std::size_t vertex_count() const { return vertices.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }
  /// Axis-aligned bounds in the mesh frame (empty box for an empty mesh).
  Eigen::AlignedBox3d bounds() const;
  /// Signed enclosed volume (m^3) by the divergence theorem; positive for a
  /// closed mesh whose triangles face outwards.
  double signed_volume() const;
  /// Total surface area (m^2).
  double area() const;
};

/// A mesh with its faces as written (any number of vertices per face), for
/// finite elements made from a surface mesh (quadrangles → shells).
struct PolygonMesh {
  std::vector<Eigen::Vector3d> vertices;  ///< m
  std::vector<std::vector<int>> faces;    ///< vertex indices per face
  std::string source;
};

/// Loads the faces of every mesh in the file without triangulating them
/// (identical vertices joined, node transforms applied). Same checks and
/// errors as load_mesh.
PolygonMesh load_polygon_mesh(const std::string& path, double scale = 1.0);

struct MeshLoadOptions {
  double scale = 1.0;  ///< factor from the file's length unit to m (0.001 for a file in mm)
  /// Vertex normals are averaged across an edge only where the faces meet at
  /// less than this angle (deg), so creases stay sharp. Used when the file has
  /// no normals.
  double crease_angle_deg = 50.0;
};

/// Loads every triangle of every mesh in the file (node transforms applied,
/// points and lines dropped) into one mesh. Axes are taken as in the file
/// (glTF files are y-up by convention: place them with a pose).
/// A missing, unreadable or empty file throws InputError naming the file.
TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options = {});

/// Area-weighted vertex normals from the triangles (replaces `normals`).
void compute_vertex_normals(TriangleMesh& mesh);

/// The mesh with every vertex and normal moved by `pose`.
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& pose);

}  // namespace quakerail::geometry
