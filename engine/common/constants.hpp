#pragma once
namespace quakerail {
/// Standard gravity (m/s^2), used for g and tonf.
inline constexpr double kStandardGravity = 9.80665;
inline constexpr double kPi = 3.14159265358979323846;
}  // namespace quakerail
