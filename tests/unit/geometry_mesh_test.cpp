// Unit tests of the triangle mesh and its assimp loader, and of the project's meshes/.
#include "geometry/triangle_mesh.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.hpp"

using namespace quakerail;
using namespace quakerail::geometry;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "quakerail_geometry_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

template <class F>
InputError expect_input_error(F&& load) {
  try {
    load();
  } catch (const InputError& error) {
    return error;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError({}, "none");
}

// A unit cube [0,1]^3, faces counter-clockwise from outside, as OBJ quads.
const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
    "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";

const std::string kMeshes = std::string(QUAKERAIL_SOURCE_DIR) + "/meshes/";

}  // namespace

TEST(GeometryMesh, LoadsObjQuadsAsTriangles) {
  MeshLoadOptions options;
  options.scale = 2.0;
  const TriangleMesh cube = load_mesh(write_file("cube.obj", kCubeObj), options);
  EXPECT_EQ(cube.triangle_count(), 12u);
  EXPECT_EQ(cube.normals.size(), cube.vertices.size());
  EXPECT_NEAR(cube.signed_volume(), 8.0, 1e-12);
  EXPECT_NEAR(cube.area(), 24.0, 1e-12);
  EXPECT_TRUE(cube.bounds().min().isApprox(Eigen::Vector3d::Zero()));
  EXPECT_TRUE(cube.bounds().max().isApprox(Eigen::Vector3d(2, 2, 2)));
  // Creases are kept: every normal is a face normal of the cube.
  for (const auto& n : cube.normals) EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0, 1e-9);
}

TEST(GeometryMesh, LoadsAsciiStl) {
  const std::string stl =
      "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n"
      " endfacet\nendsolid t\n";
  const TriangleMesh mesh = load_mesh(write_file("triangle.stl", stl));
  ASSERT_EQ(mesh.triangle_count(), 1u);
  EXPECT_NEAR(mesh.area(), 0.5, 1e-12);
  EXPECT_TRUE(mesh.normals[0].isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(GeometryMesh, LoadsAsciiPly) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n2 0 0\n2 1 0\n0 1 0\n4 0 1 2 3\n";
  const TriangleMesh mesh = load_mesh(write_file("quad.ply", ply));
  EXPECT_EQ(mesh.triangle_count(), 2u);
  EXPECT_NEAR(mesh.area(), 2.0, 1e-12);
}

TEST(GeometryMesh, LoadsGltfWithEmbeddedBuffer) {
  // One triangle (0,0,0), (1,0,0), (0,1,0): float positions and uint16 indices in a data URI.
  const std::string gltf = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
  "nodes":[{"mesh":0,"translation":[0,0,5]}],
  "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
  "buffers":[{"byteLength":44,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA="}],
  "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],
  "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
               {"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  const TriangleMesh mesh = load_mesh(write_file("triangle.gltf", gltf));
  ASSERT_EQ(mesh.triangle_count(), 1u);
  EXPECT_NEAR(mesh.area(), 0.5, 1e-6);
  // The node's translation is baked into the vertices.
  EXPECT_NEAR(mesh.bounds().min().z(), 5.0, 1e-6);
}

TEST(GeometryMesh, MissingFileIsAnError) {
  const InputError error = expect_input_error([] { load_mesh("no/such/mesh.obj"); });
  EXPECT_EQ(error.where().file, "no/such/mesh.obj");
  EXPECT_EQ(error.message(), "mesh file: expected an existing file, found none");
}

TEST(GeometryMesh, EmptyFileIsAnError) {
  const InputError error = expect_input_error([] { load_mesh(write_file("empty.obj", "")); });
  EXPECT_EQ(error.message(), "empty mesh: expected triangles, found an empty file");
  const InputError no_faces = expect_input_error([] { load_mesh(write_file("points.obj", "v 0 0 0\nv 1 0 0\n")); });
  EXPECT_NE(no_faces.message().find("expected"), std::string::npos);
}

TEST(GeometryMesh, UnreadableFileIsAnError) {
  const InputError error =
      expect_input_error([] { load_mesh(write_file("garbage.stl", std::string("\x01\x02\x03 not a mesh", 15))); });
  EXPECT_NE(error.message().find("mesh file: expected a mesh assimp can read"), std::string::npos);
  const InputError directory = expect_input_error([] { load_mesh(std::filesystem::temp_directory_path().string()); });
  EXPECT_EQ(directory.message(), "mesh file: expected a regular file, found a directory or special file");
}

TEST(GeometryMesh, TransformMovesVerticesAndNormals) {
  const TriangleMesh cube = load_mesh(write_file("cube2.obj", kCubeObj));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(10, 0, 0));
  pose.rotate(Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitZ()));
  const TriangleMesh moved = transformed(cube, pose);
  EXPECT_NEAR(moved.signed_volume(), 1.0, 1e-12);
  EXPECT_NEAR(moved.bounds().min().x(), 9.0, 1e-12);
  for (std::size_t i = 0; i < cube.normals.size(); ++i)
    EXPECT_TRUE(moved.normals[i].isApprox(pose.linear() * cube.normals[i]));
}

// The project's meshes: closed, facing outwards, with their documented dimensions.
TEST(GeometryProjectMeshes, CarBodyDimensions) {
  const TriangleMesh body = load_mesh(kMeshes + "car_body.obj");
  const Eigen::AlignedBox3d box = body.bounds();
  EXPECT_NEAR(box.sizes().x(), 25.0, 1e-4);
  EXPECT_NEAR(box.sizes().y(), 3.38, 1e-4);
  // Origin at the CG, 1.712 m above rail: roof at 3.60 − 1.712 m.
  EXPECT_NEAR(box.max().z(), 3.60 - 1.712, 1e-3);
  EXPECT_GT(body.signed_volume(), 0.0);
}

TEST(GeometryProjectMeshes, WheelsetDimensions) {
  const TriangleMesh wheelset = load_mesh(kMeshes + "wheelset.obj");
  const Eigen::AlignedBox3d box = wheelset.bounds();
  // Flange tip radius 0.46 m about the axle centre (origin); tread 0.43 m.
  EXPECT_NEAR(box.max().z(), 0.46, 2e-3);
  EXPECT_NEAR(box.min().z(), -0.46, 2e-3);
  EXPECT_GT(wheelset.signed_volume(), 0.0);
}

TEST(GeometryProjectMeshes, DeckAndBogieAreClosedAndOutwards) {
  for (const char* name : {"viaduct_deck.obj", "bogie_frame.obj", "rails.obj"}) {
    const TriangleMesh mesh = load_mesh(kMeshes + name);
    EXPECT_GT(mesh.signed_volume(), 0.0) << name;
  }
  const TriangleMesh deck = load_mesh(kMeshes + "viaduct_deck.obj");
  EXPECT_NEAR(deck.bounds().max().z(), 2.40, 1e-6);  // wall top above rail top
  EXPECT_NEAR(deck.bounds().max().y(), 2.30, 1e-6);  // wall outer face
}
