// Inputs the fuzzers (tests/fuzz, tools/fuzz.sh) found to crash or hang a
// reader, kept in tests/data/fuzz/<reader>/: each must now give a clear
// InputError (or read), quickly. New findings dropped there are picked up.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "contact/profile.hpp"
#include "excitation/ground_motion.hpp"
#include "excitation/records.hpp"
#include "geometry/triangle_mesh.hpp"
#include "scene/document.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kFindings = fs::path(QUAKERAIL_SOURCE_DIR) / "tests" / "data" / "fuzz";

std::vector<fs::path> findings(const std::string& reader) {
  std::vector<fs::path> out;
  if (fs::is_directory(kFindings / reader))
    for (const auto& e : fs::directory_iterator(kFindings / reader)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// The error message, or "" when the input was read.
template <class Read>
std::string error_of(Read read) {
  try {
    read();
  } catch (const quakerail::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FuzzRegression, PlyHeaderWithoutEndHeaderIsAnInputErrorNotAHang) {
  // assimp 5.2 loops for ever on this file (a PLY header that never closes).
  const std::string path = (kFindings / "mesh" / "ply-header-not-closed.ply").string();
  const std::string message = error_of([&] { quakerail::geometry::load_mesh(path); });
  EXPECT_NE(message.find(path + ":"), std::string::npos) << message;
  EXPECT_NE(message.find("PLY header: expected a line 'end_header' closing the header"), std::string::npos) << message;
}

TEST(FuzzRegression, UndocumentedMeshFormatsAreRefusedBeforeAssimp) {
  // assimp's OFF reader builds a face that its triangulation then aborts on.
  const std::string path = (kFindings / "mesh" / "off-face-index-garbage.off").string();
  const std::string message = error_of([&] { quakerail::geometry::load_mesh(path); });
  EXPECT_NE(message.find("mesh file: expected an OBJ, STL, PLY or glTF file (.obj, .stl, .ply, .gltf, .glb), "
                         "found '.off'"),
            std::string::npos)
      << message;
}

TEST(FuzzRegression, VeryLongRecordHeaderLineIsReadNotAStackOverflow) {
  // std::regex recursed once per character of a long header line (60 000 overflowed
  // the stack under AddressSanitizer; two million do without it).
  const fs::path path = fs::temp_directory_path() / "quakerail-long-header.dat";
  std::ofstream(path) << "# 3 points at equal spacing of " << std::string(2000000, '0') << " sec\n0.1 0.2 0.3\n";
  quakerail::excitation::RecordOptions options;
  options.unit_to_si = 1.0;
  options.step = 0.01;
  const std::string message = error_of([&] { quakerail::excitation::read_record(path.string(), options); });
  EXPECT_TRUE(message.empty() || message.find(": error: ") != std::string::npos) << message;
  fs::remove(path);
}

TEST(FuzzRegression, HeaderPointCountBeyondLongIsAnInputError) {
  // std::stol threw std::out_of_range (uncaught) for 20 digits.
  quakerail::excitation::RecordOptions options;
  options.unit_to_si = 1.0;
  for (const char* name : {"count-beyond-long.dat", "npts-beyond-long.AT2"}) {
    const std::string path = (kFindings / "record" / name).string();
    const std::string message = error_of([&] { quakerail::excitation::read_record(path, options); });
    EXPECT_NE(message.find("header point count: expected at most 999999999 points, found 99999999999999999999"),
              std::string::npos)
        << message;
  }
}

TEST(FuzzRegression, ProfileTypeIsCheckedAsANumber) {
  // static_cast<int>(1e30) is undefined behaviour, and 0.5 was taken as type 0 (rail).
  for (const char* name : {"type-1e30.prw", "type-one-half.prw"}) {
    const std::string path = (kFindings / "profile" / name).string();
    const std::string message = error_of([&] { quakerail::contact::read_simpack_profile(path); });
    EXPECT_NE(message.find(path + ":2: error: expected a profile type 0 (rail) or 1 (wheel), found '"),
              std::string::npos)
        << message;
  }
}

TEST(FuzzRegression, EveryMeshFindingReadsOrFailsCleanly) {
  for (const fs::path& p : findings("mesh")) {
    SCOPED_TRACE(p.string());
    const std::string message = error_of([&] { quakerail::geometry::load_mesh(p.string()); });
    if (!message.empty()) {
      EXPECT_NE(message.find(": error: "), std::string::npos) << message;
    }
  }
}

TEST(FuzzRegression, EveryReaderFindingReadsOrFailsCleanly) {
  for (const fs::path& p : findings("scene")) {
    SCOPED_TRACE(p.string());
    std::ifstream in(p, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    error_of([&] { quakerail::scene::read_scene_text(text.str(), p.string(), {}, QUAKERAIL_SOURCE_DIR "/scenes"); });
  }
  for (const fs::path& p : findings("profile")) {
    SCOPED_TRACE(p.string());
    error_of([&] { quakerail::contact::read_simpack_profile(p.string()); });
  }
  for (const fs::path& p : findings("record")) {
    SCOPED_TRACE(p.string());
    quakerail::excitation::RecordOptions options;
    options.unit_to_si = 1.0;
    options.step = 0.01;
    error_of([&] { quakerail::excitation::read_record(p.string(), options); });
  }
}

}  // namespace
