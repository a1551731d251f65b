// The calibration's fit and what it writes: a step response made by the model with known
// figures is fitted back to them; the profile keeps its comments and gets one calibration.
#include "ros2/calibrate.h"

#include <gtest/gtest.h>

#include "ros2/profile.h"

namespace mbl::ros2 {
namespace {

/// 1 s of `command` from rest, then 0.8 s of rest, at 50 Hz, with the odometry the model moves.
std::vector<CalibrationSample> Step(double command, bool turning, double accel, double lag) {
  std::vector<CalibrationSample> s;
  for (int i = 0; i <= 90; ++i) {
    const double c = i < 50 ? command : 0;
    s.push_back({i * 0.02, turning ? Command{0, c, {}} : Command{c, 0, {}}, {}, {}});
  }
  const std::vector<double> steps = ModelSteps(s, turning, accel, lag);
  for (size_t i = 1; i < s.size(); ++i) {
    s[i].odometry = s[i - 1].odometry;
    if (turning) {
      s[i].odometry.theta += steps[i - 1];
    } else {
      s[i].odometry.x += steps[i - 1];
    }
  }
  return s;
}

TEST(Calibrate, AStepResponseIsFittedBackToItsFigures) {
  for (const auto& [accel, lag] : {std::pair{0.8, 0.08}, {1.5, 0.0}, {3.0, 0.03}}) {
    const StepFit f = FitStep(Step(0.3, false, accel, lag), false);
    EXPECT_NEAR(f.accel, accel, 0.02 * accel) << accel << " " << lag;
    EXPECT_NEAR(f.lag, lag, 0.002) << accel << " " << lag;
    EXPECT_LT(f.rms, 1e-4);
  }
  const StepFit t = FitStep(Step(2.0, true, DegToRad(500), 0.05), true);
  EXPECT_NEAR(t.accel, DegToRad(500), DegToRad(10));
  EXPECT_NEAR(t.gain, 1, 0.01);
}

TEST(Calibrate, TheProfileKeepsItsCommentsAndGetsOneCalibration) {
  const std::string text =
      "# my robot\nrobot: s4y.robi\npsds: {PSD_FRONT: f, PSD_LEFT: l, PSD_RIGHT: r}\n"
      "calibration:\n  max_accel: 9\n# the end\n";
  Ros2Profile p;
  p.robot.source = "builtin:robots/s4y.robi";
  Calibration c;
  c.max_accel = 0.8;
  c.max_turn_accel = DegToRad(500);
  c.motor_lag = 0.08;
  c.deadband = 0.03;
  const std::string out = WithCalibration(text, p, c);
  EXPECT_NE(out.find("# my robot\n"), std::string::npos) << out;
  EXPECT_NE(out.find("# the end\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("max_accel: 9"), std::string::npos) << out;
  EXPECT_EQ(out.find("calibration:"), out.rfind("calibration:")) << out;
  EXPECT_NE(out.find("robot: builtin:robots/s4y.robi\n"), std::string::npos) << out;
  const Ros2Profile back = ParseRos2Profile(out, "out.yaml");
  ASSERT_TRUE(back.calibration);
  EXPECT_DOUBLE_EQ(back.robot.max_accel, 0.8);
  EXPECT_NEAR(back.calibration->motor_lag, 0.08, 1e-9);
  EXPECT_NEAR(back.calibration->deadband, 0.03, 1e-9);
}

}  // namespace
}  // namespace mbl::ros2
