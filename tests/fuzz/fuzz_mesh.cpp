// libFuzzer target: the mesh import path (assimp → TriangleMesh). The first
// byte picks the file extension (.obj .stl .ply .gltf .glb), which is how
// assimp chooses its importer; the rest is the file. A mesh that loads must
// have valid indices.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/error.hpp"
#include "fuzz_input.hpp"
#include "geometry/triangle_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* const kExtensions[] = {".obj", ".stl", ".ply", ".gltf", ".glb"};
  if (size < 1) return 0;
  static std::string paths[5];
  std::string& path = paths[data[0] % 5];
  if (path.empty()) path = quakerail::fuzz::scratch_path(kExtensions[data[0] % 5]);
  quakerail::fuzz::write_input(path, data + 1, size - 1);
  try {
    const quakerail::geometry::TriangleMesh mesh = quakerail::geometry::load_mesh(path);
    const int n = static_cast<int>(mesh.vertex_count());
    if (mesh.normals.size() != mesh.vertices.size()) std::abort();
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k)
        if (t[k] < 0 || t[k] >= n) std::abort();
    (void)mesh.signed_volume();
    (void)mesh.area();
  } catch (const quakerail::InputError&) {
  }
  return 0;
}
