// Inputs the fuzzers (tests/fuzz, tools/fuzz.sh) found to crash or hang a
// reader, kept in tests/data/fuzz/<reader>/: each must now give a clear
// InputError (or read), quickly. New findings dropped there are picked up.
// tests/data/fuzz/scene/ also holds hand-damaged scenes (truncated, wrong
// unit, unknown attribute, out-of-range numbers, a missing include), so that
// the scene reader's corpus is never empty.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <typeinfo>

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

/// The input was read, or refused with an InputError naming the file (and,
/// where `with_line`, a line: "file:line: error: …"); any other exception is a failure.
template <class Read>
void expect_read_or_clean_error(const fs::path& p, bool with_line, Read read) {
  try {
    read();
  } catch (const quakerail::InputError& e) {
    const std::string message = e.what();
    const std::string prefix = p.string() + ":";
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
    if (with_line) {
      EXPECT_GT(e.where().line, 0) << message;
      EXPECT_EQ(message.rfind(prefix + std::to_string(e.where().line) + ": error: ", 0), 0u) << message;
    } else {
      EXPECT_NE(message.find(": error: "), std::string::npos) << message;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << typeid(e).name() << ": " << e.what();
  } catch (...) {
    ADD_FAILURE() << "an exception that is not a std::exception";
  }
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void read_scene_finding(const fs::path& p) {
  quakerail::scene::read_scene_text(text_of(p), p.string(), {}, QUAKERAIL_SOURCE_DIR "/scenes");
}

TEST(FuzzRegression, EveryMeshFindingReadsOrFailsCleanly) {
  const auto inputs = findings("mesh");
  EXPECT_GE(inputs.size(), 2u) << "the mesh findings are missing";
  for (const fs::path& p : inputs) {
    SCOPED_TRACE(p.string());
    expect_read_or_clean_error(p, false, [&] { quakerail::geometry::load_mesh(p.string()); });
  }
}

TEST(FuzzRegression, EveryReaderFindingReadsOrFailsCleanly) {
  const auto scenes = findings("scene"), profiles = findings("profile"), records = findings("record");
  EXPECT_GE(scenes.size(), 1u) << "no scene findings";
  EXPECT_GE(profiles.size(), 1u) << "no profile findings";
  EXPECT_GE(records.size(), 1u) << "no record findings";
  for (const fs::path& p : scenes) {
    SCOPED_TRACE(p.string());
    expect_read_or_clean_error(p, true, [&] { read_scene_finding(p); });
  }
  for (const fs::path& p : profiles) {
    SCOPED_TRACE(p.string());
    expect_read_or_clean_error(p, false, [&] { quakerail::contact::read_simpack_profile(p.string()); });
  }
  for (const fs::path& p : records) {
    SCOPED_TRACE(p.string());
    quakerail::excitation::RecordOptions options;
    options.unit_to_si = 1.0;
    options.step = 0.01;
    expect_read_or_clean_error(p, false, [&] { quakerail::excitation::read_record(p.string(), options); });
  }
}

TEST(FuzzRegression, MalformedScenesAreRefusedAtTheirLine) {
  // Hand-made damage to the fuzzer's seed scene (tests/fuzz/seeds/scene): none
  // of these may be read, each must name the line of the damage.
  const struct {
    const char* file;
    int line;
    const char* says;
  } cases[] = {
      {"truncated-in-an-element.xml", 8, "broken XML"},
      {"speed-in-kilograms.xml", 4, "speed"},
      {"unknown-attribute.xml", 5, "colour"},
      {"speed-beyond-double.xml", 4, "1e999"},
      {"car-count-beyond-long.xml", 4, "99999999999999999999"},
      {"duration-unit-repeated.xml", 11, "unit 's s'"},
      {"include-missing-file.xml", 3, "no-such-vehicle.xml"},
      {"nul-byte-in-attribute.xml", 2, "broken XML"},
      {"empty.xml", 1, "the file is empty"},
  };
  for (const auto& c : cases) {
    const fs::path p = kFindings / "scene" / c.file;
    SCOPED_TRACE(p.string());
    ASSERT_TRUE(fs::exists(p));
    std::string message;
    int line = -1;
    try {
      read_scene_finding(p);
    } catch (const quakerail::InputError& e) {
      message = e.what();
      line = e.where().line;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
      continue;
    }
    ASSERT_FALSE(message.empty()) << "a malformed scene was read";
    EXPECT_EQ(line, c.line) << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << message;
  }
}

}  // namespace
