#pragma once
// Shared by the libFuzzer targets: the readers under test take file paths, so
// an input is written to one scratch file per process (in TMPDIR) and read back.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace quakerail::fuzz {

/// A scratch path ending in `extension` ("" for none), unique per process.
inline std::string scratch_path(const std::string& extension) {
  const char* dir = std::getenv("TMPDIR");
  std::string base = dir && *dir ? dir : "/tmp";
  return base + "/quakerail-fuzz-" + std::to_string(getpid()) + extension;
}

/// Writes the input to `path` (replacing what was there).
inline void write_input(const std::string& path, const uint8_t* data, size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();  // the fuzzing set-up is broken, not the reader
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

}  // namespace quakerail::fuzz
