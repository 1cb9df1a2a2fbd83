#include "sim/io/quantity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace armtwin::sim::io {
namespace {

TEST(Quantity, GivenDegreesWhenParsedThenRadians) {
  std::string why;
  const auto v = parse_quantity("30 deg", Dimension::kAngle, &why);
  ASSERT_TRUE(v) << why;
  EXPECT_DOUBLE_EQ(*v, std::numbers::pi / 6.0);
}

TEST(Quantity, GivenEachDimensionWhenParsedThenScaledToSi) {
  std::string why;
  EXPECT_DOUBLE_EQ(*parse_quantity("5 deg/s", Dimension::kAngularRate, &why),
                   5.0 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(*parse_quantity("0.25 ms", Dimension::kTime, &why), 0.25e-3);
  EXPECT_DOUBLE_EQ(*parse_quantity("2 min", Dimension::kTime, &why), 120.0);
  EXPECT_DOUBLE_EQ(*parse_quantity("3 cm", Dimension::kLength, &why), 0.03);
  EXPECT_DOUBLE_EQ(*parse_quantity("-2.58 uT", Dimension::kMagneticField, &why), -2.58);
  EXPECT_DOUBLE_EQ(*parse_quantity("0.5 G", Dimension::kMagneticField, &why), 50.0);
  EXPECT_DOUBLE_EQ(*parse_quantity("+1e3 Hz", Dimension::kFrequency, &why), 1000.0);
}

TEST(Quantity, GivenUnitOfAnotherDimensionWhenParsedThenErrorListsAcceptedUnits) {
  std::string why;
  EXPECT_FALSE(parse_quantity("30 deg/s", Dimension::kAngle, &why));
  EXPECT_NE(why.find("\"deg/s\""), std::string::npos) << why;
  EXPECT_NE(why.find("deg, rad"), std::string::npos) << why;
}

TEST(Quantity, GivenMissingUnitOrNumberWhenParsedThenError) {
  std::string why;
  EXPECT_FALSE(parse_quantity("30", Dimension::kAngle, &why));
  EXPECT_NE(why.find("has no unit"), std::string::npos) << why;
  EXPECT_FALSE(parse_quantity("deg", Dimension::kAngle, &why));
  EXPECT_FALSE(parse_quantity("nan deg", Dimension::kAngle, &why));
  EXPECT_FALSE(parse_quantity("", Dimension::kTime, &why));
}

// GIVEN a finite number whose unit's factor carries it past the largest double (1e307 G = 1e309 uT)
// WHEN parsed THEN it is refused as out of range; one decade lower (1e306 G = 1e308 uT) is read
TEST(Quantity, GivenANumberThatOverflowsInItsUnitWhenParsedThenOutOfRange) {
  std::string why;
  EXPECT_FALSE(parse_quantity("1e307 G", Dimension::kMagneticField, &why));
  EXPECT_NE(why.find("\"1e307 G\" is out of range"), std::string::npos) << why;
  EXPECT_NE(why.find("uT"), std::string::npos) << why;
  EXPECT_DOUBLE_EQ(*parse_quantity("1e306 G", Dimension::kMagneticField, &why), 1e308);
  EXPECT_FALSE(parse_quantity("1e307 min", Dimension::kTime, &why));  // 6e308 s
}

// GIVEN spellings a scenario file uses (g cm^2, mN m) and spellings a chip parameter file uses
// (dps/sqrtHz, ug/sqrts, ppm/K), some written as datasheets write them (micro sign, degree sign,
// root sign, superscript)
// WHEN parsed through the one table
// THEN each is its value in SI, worked out by hand: 1 g cm^2 = 1e-3 kg * 1e-4 m^2 = 1e-7 kg m^2;
// 0.004 deg/s/sqrtHz = 0.004 * pi / 180 rad/s/sqrtHz; 40 ug/sqrts = 40e-6 * 9.80665 m/s^2/sqrts.
TEST(Quantity, GivenSpellingsOfBothFormerTablesWhenParsedThenOneTableGivesTheirSiValues) {
  std::string why;
  const double deg = std::numbers::pi / 180.0;
  EXPECT_DOUBLE_EQ(*parse_quantity("3 g cm^2", Dimension::kInertia, &why), 3e-7) << why;
  EXPECT_DOUBLE_EQ(*parse_quantity("2 mN m", Dimension::kTorque, &why), 2e-3) << why;
  EXPECT_DOUBLE_EQ(*parse_quantity("0.004 dps/sqrtHz", Dimension::kAngularRateDensity, &why),
                   0.004 * deg)
      << why;
  EXPECT_DOUBLE_EQ(
      *parse_quantity("0.004 \xC2\xB0/s/\xE2\x88\x9AHz", Dimension::kAngularRateDensity, &why),
      0.004 * deg)
      << why;
  EXPECT_DOUBLE_EQ(
      *parse_quantity("40 \xC2\xB5g/sqrt(s)", Dimension::kAccelerationRandomWalk, &why),
      40e-6 * 9.80665)
      << why;
  EXPECT_DOUBLE_EQ(*parse_quantity("50 ppm/K", Dimension::kFractionPerKelvin, &why), 50e-6) << why;
  EXPECT_DOUBLE_EQ(*parse_quantity("1.5 A\xC2\xB7m\xC2\xB2", Dimension::kMagneticMoment, &why), 1.5)
      << why;
  EXPECT_DOUBLE_EQ(*parse_quantity("-2.5 \xC2\xB5T", Dimension::kMagneticField, &why), -2.5) << why;
}

// GIVEN a unit of the chips' table asked for as another dimension (a noise density as a rate)
// WHEN parsed THEN it is refused and the message lists the rate's units.
TEST(Quantity, GivenADensityWhereARateIsExpectedWhenParsedThenRefused) {
  std::string why;
  EXPECT_FALSE(parse_quantity("0.004 dps/sqrtHz", Dimension::kAngularRate, &why));
  EXPECT_NE(why.find("deg/s, rad/s, dps"), std::string::npos) << why;
}

}  // namespace
}  // namespace armtwin::sim::io
