#include "delta/supervision/touchdown_detector.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace delta::supervision {
namespace {

TouchdownSignals OnTheFloor() {
  TouchdownSignals s;
  s.height_m = 0.005;
  s.v_z_mps = 0.01;
  s.imu_at_rest = true;
  s.thrust_ratio = 0.85;
  return s;
}

// Runs the detector at 100 Hz on the same signals; the time of the decision, or -1.
double DecidedAfter(TouchdownDetector& d, const TouchdownSignals& s, double seconds, std::string* why = nullptr) {
  for (double t = 0.0; t <= seconds + 1e-9; t += 0.01) {
    if (d.Update(core::Time::AtSeconds(t), s, why)) return t;
  }
  return -1.0;
}

TEST(TouchdownDetectorTest, AllSignalsAgreeForTheDuration) {
  TouchdownDetector d;
  std::string why;
  EXPECT_NEAR(DecidedAfter(d, OnTheFloor(), 1.0, &why), 0.3, 0.011);
  EXPECT_THAT(why, ::testing::HasSubstr("thrust at 85 % of hover"));
}

TEST(TouchdownDetectorTest, EachSignalAloneVetoesTheQuickDecision) {
  auto high = OnTheFloor();
  high.height_m = 0.2;  // hovering above the floor, at rest and with a low thrust reading
  auto moving = OnTheFloor();
  moving.v_z_mps = -0.3;
  auto shaking = OnTheFloor();
  shaking.imu_at_rest = false;
  for (const auto& s : {high, moving, shaking}) {
    TouchdownDetector d;
    EXPECT_LT(DecidedAfter(d, s, 5.0), 0.0);
  }
}

TEST(TouchdownDetectorTest, ThrustThatDoesNotFallDelaysAndIsNamed) {
  auto s = OnTheFloor();
  s.thrust_ratio = 1.0;  // a model far off: the floor carries weight the controller still lifts
  TouchdownDetector d;
  std::string why;
  EXPECT_NEAR(DecidedAfter(d, s, 5.0, &why), 2.0, 0.011);
  EXPECT_THAT(why, ::testing::HasSubstr("but thrust still at 100 % of hover"));
}

TEST(TouchdownDetectorTest, AnInterruptionRestartsTheWait) {
  TouchdownDetector d;
  const auto floor = OnTheFloor();
  auto bounce = floor;
  bounce.v_z_mps = 0.3;
  for (double t = 0.0; t < 0.25; t += 0.01) EXPECT_FALSE(d.Update(core::Time::AtSeconds(t), floor, nullptr));
  EXPECT_FALSE(d.Update(core::Time::AtSeconds(0.25), bounce, nullptr));
  double decided = -1;
  for (double t = 0.26; t < 1.0 && decided < 0; t += 0.01) {
    if (d.Update(core::Time::AtSeconds(t), floor, nullptr)) decided = t;
  }
  EXPECT_NEAR(decided, 0.56, 0.011);
}

}  // namespace
}  // namespace delta::supervision
