#include "experiments/scenario/quantity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace armtwin::experiments {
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

}  // namespace
}  // namespace armtwin::experiments
