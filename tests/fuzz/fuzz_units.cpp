// libFuzzer target: the unit parser ("300 km/h", "3.8 m/s^2", "16.9 tonf") and
// the command-line override parser. Any input must give a value or an error.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "common/error.hpp"
#include "common/units.hpp"
#include "scene/document.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  using namespace quakerail;
  try {
    parse_quantity(text);
  } catch (const std::invalid_argument&) {
  }
  static constexpr Dimension kExpected[] = {dim::none,      dim::length,   dim::velocity, dim::acceleration,
                                            dim::force,     dim::stiffness, dim::angle,   dim::rotational_damping,
                                            dim::frequency, dim::mass};
  for (const Dimension& d : kExpected) {
    try {
      parse_quantity(text, d);
    } catch (const std::invalid_argument&) {
    }
  }
  try {
    scene::parse_override(text);
  } catch (const InputError&) {
  }
  return 0;
}
