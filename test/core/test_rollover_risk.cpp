// The side-slope / rollover term of the labels (core/rollover_risk.hpp).
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "trav_costmap/core/rollover_risk.hpp"

using namespace trav_costmap;

namespace {
constexpr double kDeg = M_PI / 180.0;
}

TEST(RolloverRisk, StabilityAngleIsTheSmallerOfRollAndPitch) {
  // Husky-like: half track 0.2855 m, half wheelbase 0.256 m, CoM 0.1886 m above the ground.
  const StabilityGeometry g{0.2855, 0.256, 0.1886};
  EXPECT_NEAR(staticStabilityAngle(g), std::atan(0.256 / 0.1886), 1e-12);
  const StabilityGeometry wide{0.2, 0.5, 0.2};
  EXPECT_NEAR(staticStabilityAngle(wide), M_PI / 4, 1e-12);
  // A higher centre of mass tips earlier.
  EXPECT_LT(staticStabilityAngle({0.2855, 0.256, 0.4}), staticStabilityAngle(g));
}

TEST(RolloverRisk, BadGeometryNamesTheField) {
  try {
    staticStabilityAngle({0.2855, 0.256, 0.0});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("com_height"), std::string::npos) << e.what();
  }
  EXPECT_THROW(staticStabilityAngle({NAN, 0.2, 0.2}), std::invalid_argument);
  EXPECT_THROW(rolloverMargin(0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(rolloverMargin(0.1, M_PI / 2), std::invalid_argument);
}

TEST(RolloverRisk, MarginIsOneOnLevelGroundAndZeroAtTheTippingPoint) {
  const double crit = 50 * kDeg;
  EXPECT_DOUBLE_EQ(rolloverMargin(0.0, crit), 1.0);
  EXPECT_NEAR(rolloverMargin(crit, crit), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(rolloverMargin(60 * kDeg, crit), 0.0);
  EXPECT_DOUBLE_EQ(rolloverMargin(M_PI, crit), 0.0);
  // The static load transfer: tan(20°) / tan(50°) of the weight shifted.
  EXPECT_NEAR(rolloverMargin(20 * kDeg, crit), 1.0 - std::tan(20 * kDeg) / std::tan(crit), 1e-12);
  // Symmetric in the sign of the tilt, and falls monotonically with it.
  EXPECT_DOUBLE_EQ(rolloverMargin(-20 * kDeg, crit), rolloverMargin(20 * kDeg, crit));
  double last = 2.0;
  for (int d = 0; d <= 50; ++d) {
    const double m = rolloverMargin(d * kDeg, crit);
    EXPECT_LT(m, last) << d << " deg";
    last = m;
  }
  EXPECT_TRUE(std::isnan(rolloverMargin(NAN, crit)));
}

TEST(RolloverRisk, LabelIsTheWorseOfBumpinessAndRollover) {
  const double crit = 53.6 * kDeg;
  const std::vector<double> alpha = {0.9, 0.9, 0.2, NAN, 0.9};
  const std::vector<double> up = {1.0, std::cos(35 * kDeg), std::cos(35 * kDeg), 1.0, std::cos(5 * kDeg)};
  const std::vector<double> out = withRolloverRisk(alpha, up, crit);
  ASSERT_EQ(out.size(), alpha.size());
  EXPECT_DOUBLE_EQ(out[0], 0.9);                                    // level: α alone
  EXPECT_NEAR(out[1], rolloverMargin(35 * kDeg, crit), 1e-9);       // steep side slope: the margin
  EXPECT_LT(out[1], 0.5);
  EXPECT_DOUBLE_EQ(out[2], 0.2);                                    // rough and steep: the rougher
  EXPECT_TRUE(std::isnan(out[3]));
  EXPECT_DOUBLE_EQ(out[4], 0.9);                                    // a gentle slope changes nothing
  EXPECT_THROW(withRolloverRisk({0.5}, {}, crit), std::invalid_argument);
}
