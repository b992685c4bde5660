#pragma once
// Quantities with units, as written in scene files ("300 km/h", "3.8 m/s^2",
// "7 cm", "16.9 tonf"), converted to SI once at parse time.
#include <array>
#include <string>
#include <string_view>

namespace quakerail {

/// Physical dimension as exponents of length, mass, time and plane angle.
struct Dimension {
  int length = 0, mass = 0, time = 0, angle = 0;
  constexpr bool operator==(const Dimension&) const = default;
  std::string to_string() const;  // e.g. "m/s^2"
};

namespace dim {
inline constexpr Dimension none{};
inline constexpr Dimension length{1, 0, 0, 0};
inline constexpr Dimension mass{0, 1, 0, 0};
inline constexpr Dimension time{0, 0, 1, 0};
inline constexpr Dimension angle{0, 0, 0, 1};
inline constexpr Dimension velocity{1, 0, -1, 0};
inline constexpr Dimension acceleration{1, 0, -2, 0};
inline constexpr Dimension frequency{0, 0, -1, 0};
inline constexpr Dimension force{1, 1, -2, 0};
inline constexpr Dimension stiffness{0, 1, -2, 0};               // N/m
inline constexpr Dimension damping{0, 1, -1, 0};                 // N·s/m
inline constexpr Dimension rotational_stiffness{2, 1, -2, -1};   // N·m/rad
inline constexpr Dimension rotational_damping{2, 1, -1, -1};     // N·m·s/rad
inline constexpr Dimension inertia{2, 1, 0, 0};                  // kg·m^2
inline constexpr Dimension pressure{-1, 1, -2, 0};               // Pa
inline constexpr Dimension density{-3, 1, 0, 0};                 // kg/m^3
inline constexpr Dimension per_length{-1, 0, 0, 0};              // 1/m (curvature)
inline constexpr Dimension area{2, 0, 0, 0};                     // m^2
inline constexpr Dimension second_moment{4, 0, 0, 0};            // m^4 (section inertia)
inline constexpr Dimension moment{2, 1, -2, 0};                  // N·m
inline constexpr Dimension mass_per_length{-1, 1, 0, 0};         // kg/m
}  // namespace dim

/// A parsed quantity: value in SI and its dimension.
struct Quantity {
  double si = 0.0;
  Dimension dimension;
};

/// Parses "<number> [unit expression]"; a bare number is taken in SI.
/// Unit expressions combine known units with '*', '·', '/', '^n' ("kN*s/m",
/// "t*m^2", "m/s^2", "MN·m/rad"). Throws std::invalid_argument with a message
/// that says what was found and what was expected.
Quantity parse_quantity(std::string_view text);

/// Parses and checks the dimension; "g" means standard gravity when an
/// acceleration is expected (and gram otherwise).
double parse_quantity(std::string_view text, Dimension expected);

/// Human name of a dimension for messages ("a speed", "an acceleration").
std::string describe(Dimension d);
/// An example value for messages ("300 km/h").
std::string example_value(Dimension d);

}  // namespace quakerail
