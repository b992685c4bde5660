#pragma once
// Placing a rail profile in the per-wheel track cross-section (internal to the
// contact module): lateral y from the track centre, field-positive; z up, rail top 0.
#include "contact/profile.hpp"
#include "contact/wheel_rail.hpp"

namespace quakerail::contact {

struct PlacedRail {
  Profile profile;           ///< inclined rail, y from the track centre (m), z = 0 at its top
  double centreline = 0.0;   ///< y of the rail head centreline (the rail frame's η = 0), m
  double frame_height = 0.0; ///< z of the rail frame's origin (top of the un-inclined head), m
};

PlacedRail place_rail(const Profile& rail, const TrackGauge& gauge);

}  // namespace quakerail::contact
