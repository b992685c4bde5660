#include "geometry/triangle_mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/constants.hpp"
#include "common/error.hpp"

namespace quakerail::geometry {

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

double TriangleMesh::signed_volume() const {
  double six_volume = 0.0;
  for (const auto& t : triangles)
    six_volume += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  return six_volume / 6.0;
}

double TriangleMesh::area() const {
  double twice_area = 0.0;
  for (const auto& t : triangles)
    twice_area += (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  return twice_area / 2.0;
}

void compute_vertex_normals(TriangleMesh& mesh) {
  mesh.normals.assign(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    // The cross product's length is twice the area: an area-weighted sum.
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (int k = 0; k < 3; ++k) mesh.normals[t[k]] += n;
  }
  for (auto& n : mesh.normals) {
    const double length = n.norm();
    n = length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::UnitZ();
  }
}

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& pose) {
  TriangleMesh moved = mesh;
  for (auto& v : moved.vertices) v = pose * v;
  for (auto& n : moved.normals) n = pose.linear() * n;
  return moved;
}

namespace {

// assimp 5.2's PLY reader loops without end on a header that never closes
// (found by fuzzing): check the header ourselves before handing the file over.
void check_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  // A PLY file's first line is "ply".
  if (in.gcount() < 4 || magic[0] != 'p' || magic[1] != 'l' || magic[2] != 'y' || (magic[3] != '\n' && magic[3] != '\r'))
    return;
  if (magic[3] == '\r') in.get();
  constexpr std::size_t kMaxHeaderLines = 10000;
  std::string line;
  int number = 1;
  for (std::size_t i = 0; i < kMaxHeaderLines && std::getline(in, line); ++i) {
    ++number;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (line == "end_header") return;
  }
  throw InputError({path, number}, "PLY header: expected a line 'end_header' closing the header, found " +
                                       std::string(in ? "none in the first 10000 lines" : "end of file"));
}

}  // namespace

static void check_mesh_file(const std::string& path, double scale) {
  const SourceLocation where{path, 0};
  std::error_code error;
  if (!std::filesystem::exists(path, error))
    throw InputError(where, "mesh file: expected an existing file, found none");
  if (!std::filesystem::is_regular_file(path, error))
    throw InputError(where, "mesh file: expected a regular file, found a directory or special file");
  if (!std::ifstream(path, std::ios::binary))
    throw InputError(where, "mesh file: expected a readable file, found one that cannot be opened");
  if (std::filesystem::file_size(path, error) == 0)
    throw InputError(where, "empty mesh: expected triangles, found an empty file");
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw InputError(where, "mesh scale: expected a positive factor, found " + std::to_string(scale));

  // Only the formats we document: assimp's other importers are not needed and
  // some abort on malformed files (the OFF reader, found by fuzzing).
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".obj" && extension != ".stl" && extension != ".ply" && extension != ".gltf" && extension != ".glb")
    throw InputError(where, "mesh file: expected an OBJ, STL, PLY or glTF file (.obj, .stl, .ply, .gltf, .glb), found '" +
                                (extension.empty() ? std::string("no extension") : extension) + "'");
  check_ply_header(path);

}

TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options) {
  const SourceLocation where{path, 0};
  check_mesh_file(path, options.scale);

  Assimp::Importer importer;
  importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, static_cast<float>(options.crease_angle_deg));
  // Drop points and lines after triangulation; bake node transforms into vertices.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags = aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
                         aiProcess_PreTransformVertices | aiProcess_SortByPType | aiProcess_FindDegenerates |
                         aiProcess_ValidateDataStructure;  // rejects bad indices before the steps that assert on them
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr) {
    std::string reason = importer.GetErrorString();
    throw InputError(where, "mesh file: expected a mesh assimp can read (OBJ, STL, glTF, PLY), found an unreadable "
                            "file (" + reason + ")");
  }

  TriangleMesh mesh;
  mesh.source = path;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    if (!(part->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int offset = static_cast<int>(mesh.vertices.size());
    for (unsigned i = 0; i < part->mNumVertices; ++i) {
      const aiVector3D& v = part->mVertices[i];
      mesh.vertices.emplace_back(options.scale * v.x, options.scale * v.y, options.scale * v.z);
      if (part->mNormals != nullptr) {
        Eigen::Vector3d n(part->mNormals[i].x, part->mNormals[i].y, part->mNormals[i].z);
        const double length = n.norm();
        mesh.normals.push_back(length > 0.0 && std::isfinite(length) ? Eigen::Vector3d(n / length)
                                                                      : Eigen::Vector3d::Zero());
      } else {
        mesh.normals.push_back(Eigen::Vector3d::Zero());
      }
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]), offset + static_cast<int>(face.mIndices[1]),
                                  offset + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty())
    throw InputError(where, "empty mesh: expected triangles, found none (" + std::to_string(scene->mNumMeshes) +
                                " meshes without faces)");
  // A zero normal (none in the file for this part, or degenerate) is recomputed.
  bool missing_normals = false;
  for (const auto& n : mesh.normals) missing_normals |= n.isZero();
  if (missing_normals) {
    TriangleMesh with_normals = mesh;
    compute_vertex_normals(with_normals);
    for (std::size_t i = 0; i < mesh.normals.size(); ++i)
      if (mesh.normals[i].isZero()) mesh.normals[i] = with_normals.normals[i];
  }
  return mesh;
}

}  // namespace quakerail::geometry

namespace quakerail::geometry {

PolygonMesh load_polygon_mesh(const std::string& path, double scale) {
  const SourceLocation where{path, 0};
  check_mesh_file(path, scale);
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // No triangulation: the faces are kept as written (quadrangles become shells).
  const unsigned flags = aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices | aiProcess_SortByPType |
                         aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr)
    throw InputError(where, std::string("mesh file: expected a mesh assimp can read (OBJ, STL, glTF, PLY), found an "
                                        "unreadable file (") + importer.GetErrorString() + ")");
  PolygonMesh mesh;
  mesh.source = path;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh.vertices.size());
    for (unsigned i = 0; i < part->mNumVertices; ++i)
      mesh.vertices.emplace_back(scale * part->mVertices[i].x, scale * part->mVertices[i].y, scale * part->mVertices[i].z);
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      std::vector<int> indices;
      for (unsigned k = 0; k < face.mNumIndices; ++k) indices.push_back(offset + static_cast<int>(face.mIndices[k]));
      if (indices.size() >= 3) mesh.faces.push_back(std::move(indices));
    }
  }
  if (mesh.faces.empty()) throw InputError(where, "mesh file: expected faces, found none");
  return mesh;
}

}  // namespace quakerail::geometry
