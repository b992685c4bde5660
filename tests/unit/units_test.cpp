#include "common/units.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace quakerail;

TEST(Units, ConvertsSceneUnitsToSI) {
  EXPECT_NEAR(parse_quantity("300 km/h", dim::velocity), 300.0 / 3.6, 1e-12);
  EXPECT_NEAR(parse_quantity("3.8 m/s^2", dim::acceleration), 3.8, 1e-12);
  EXPECT_NEAR(parse_quantity("7 cm", dim::length), 0.07, 1e-15);
  EXPECT_NEAR(parse_quantity("1 Hz", dim::frequency), 1.0, 1e-15);
  EXPECT_NEAR(parse_quantity("16.9 tonf", dim::force), 16.9e3 * 9.80665, 1e-9);
  EXPECT_NEAR(parse_quantity("20 kN*s/m", dim::damping), 2e4, 1e-9);
  EXPECT_NEAR(parse_quantity("20 kN\xC2\xB7s/m", dim::damping), 2e4, 1e-9);
  EXPECT_NEAR(parse_quantity("107.6 t*m^2", dim::inertia), 107.6e3, 1e-9);
  EXPECT_NEAR(parse_quantity("2 MN*m/rad", dim::rotational_stiffness), 2e6, 1e-9);
  EXPECT_NEAR(parse_quantity("0.319 g", dim::acceleration), 0.319 * 9.80665, 1e-12);
  EXPECT_NEAR(parse_quantity("70 deg", dim::angle), 70.0 * 3.14159265358979323846 / 180.0, 1e-12);
  EXPECT_NEAR(parse_quantity("206 GPa", dim::pressure), 206e9, 1e-3);
  EXPECT_NEAR(parse_quantity("1e-4 s", dim::time), 1e-4, 1e-18);
  EXPECT_NEAR(parse_quantity("0.5 /m", dim::per_length), 0.5, 1e-15);
}

TEST(Units, BareNumbersAreSI) { EXPECT_DOUBLE_EQ(parse_quantity("83.3", dim::velocity), 83.3); }

TEST(Units, WrongDimensionNamesWhatWasExpected) {
  try {
    parse_quantity("3 kg", dim::velocity);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected a speed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3 kg"), std::string::npos) << e.what();
  }
}

TEST(Units, RejectsGarbage) {
  EXPECT_THROW(parse_quantity("fast", dim::velocity), std::invalid_argument);
  EXPECT_THROW(parse_quantity("", dim::length), std::invalid_argument);
  EXPECT_THROW(parse_quantity("3 furlongs", dim::length), std::invalid_argument);
  EXPECT_THROW(parse_quantity("3 m/", dim::length), std::invalid_argument);
  EXPECT_THROW(parse_quantity("nan", dim::length), std::invalid_argument);
  EXPECT_THROW(parse_quantity("inf m", dim::length), std::invalid_argument);
  EXPECT_THROW(parse_quantity("1 m^99", dim::length), std::invalid_argument);
}
