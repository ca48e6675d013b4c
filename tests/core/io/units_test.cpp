#include <gtest/gtest.h>

#include "core/io/units.h"

namespace caldem {
namespace {

TEST(Units, ParsesTheIssueExamples) {
  EXPECT_DOUBLE_EQ(parse_value("76.5 um", dim::length), 76.5e-6);
  EXPECT_DOUBLE_EQ(parse_value("0.45 GPa", dim::pressure), 0.45e9);
  EXPECT_DOUBLE_EQ(parse_value("2.2 g/cm3", dim::density), 2200.0);
  EXPECT_DOUBLE_EQ(parse_value("5.28e-6 cm/s", dim::velocity), 5.28e-8);
  EXPECT_DOUBLE_EQ(parse_value("13.5e10 N/m3", dim::stiffness_per_area), 13.5e10);
  EXPECT_DOUBLE_EQ(parse_value("710 J/(kg K)", dim::specific_heat), 710.0);
  EXPECT_DOUBLE_EQ(parse_value("1.5 W/m/K", dim::conductivity), 1.5);
  EXPECT_DOUBLE_EQ(parse_value("2000 bar", dim::pressure), 2e8);
  EXPECT_DOUBLE_EQ(parse_value("1 m^3", {3, 0, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(parse_value("3 s^-1", {0, 0, -1, 0}), 3.0);
}

TEST(Units, BareNumbersAreSi) {
  EXPECT_DOUBLE_EQ(parse_value("1e9", dim::pressure), 1e9);
  EXPECT_DOUBLE_EQ(parse_value("-3e-6", dim::length), -3e-6);
}

TEST(Units, WrongDimensionIsRejected) {
  try {
    parse_value("2 GPa", dim::density);
    FAIL() << "no error";
  } catch (const UnitError& e) {
    EXPECT_NE(std::string(e.what()).find("expected m^-3 kg"), std::string::npos) << e.what();
  }
}

TEST(Units, UnknownUnitAndGarbageAreRejected) {
  EXPECT_THROW(parse_value("3 furlongs", dim::length), UnitError);
  EXPECT_THROW(parse_value("abc", dim::length), UnitError);
  EXPECT_THROW(parse_value("3 m^", dim::length), UnitError);
  EXPECT_THROW(parse_value("3 (m", dim::length), UnitError);
}

}  // namespace
}  // namespace caldem
