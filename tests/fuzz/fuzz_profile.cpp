// libFuzzer target: the SIMPACK wheel/rail profile reader (.prw/.prr). A profile
// that reads must then interpolate finitely across and beyond its range.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "common/error.hpp"
#include "contact/profile.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = quakerail::fuzz::scratch_path(".prw");
  quakerail::fuzz::write_input(path, data, size);
  try {
    const quakerail::contact::Profile p = quakerail::contact::read_simpack_profile(path);
    const double a = p.eta_min(), b = p.eta_max();
    for (int i = -2; i <= 22; ++i) {
      const double eta = a + (b - a) * i / 20.0;
      if (!std::isfinite(p.height(eta)) || !std::isfinite(p.slope(eta))) std::abort();
      (void)p.curvature(eta);
    }
  } catch (const quakerail::InputError&) {
  }
  return 0;
}
