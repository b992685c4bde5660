// libFuzzer target: the scene reader (XML, includes, overrides, schema
// validation, unit conversion). Includes resolve against the project's scenes/
// directory, so the seed scenes' vehicle include is read as in a real run.
#include <cstdint>
#include <string>

#include "common/error.hpp"
#include "scene/document.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const quakerail::scene::Node scene =
        quakerail::scene::read_scene_text(xml, "fuzz.xml", {}, QUAKERAIL_SOURCE_DIR "/scenes");
    // Walk the tree through the accessors the compile phase uses.
    std::vector<const quakerail::scene::Node*> open{&scene};
    while (!open.empty()) {
      const quakerail::scene::Node* n = open.back();
      open.pop_back();
      (void)n->where().to_string();
      for (const auto& c : n->all_children()) open.push_back(&c);
    }
  } catch (const quakerail::InputError&) {
  }
  return 0;
}
