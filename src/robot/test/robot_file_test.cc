#include "robot/robot_file.h"

#include <gtest/gtest.h>

#include "robot/text_scan.h"

namespace mbl {
namespace {

std::string Shared(const std::string& name) { return std::string(MBL_THIRD_PARTY_DIR) + "/eyesim/" + name; }

std::string ErrorOf(const std::string& text) {
  try {
    ParseRobi(text, "r.robi");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RobotFile, SharedS4Y) {
  const RobotSpec r = LoadRobi(Shared("S4Y.robi"));
  EXPECT_EQ(r.name, "S4Y");
  EXPECT_DOUBLE_EQ(r.diameter, 0.186);
  EXPECT_DOUBLE_EQ(r.max_speed, 0.6);
  EXPECT_DOUBLE_EQ(r.max_turn, DegToRad(300));
  ASSERT_EQ(r.psds.size(), 3u);
  EXPECT_EQ(r.psds[0].name, "PSD_FRONT");
  EXPECT_EQ(r.psds[0].id, 0);
  EXPECT_DOUBLE_EQ(r.psds[0].position.x, 0.060);
  EXPECT_DOUBLE_EQ(r.psds[0].position.y, 0.020);
  EXPECT_DOUBLE_EQ(r.psds[0].position.z, 0.030);
  EXPECT_DOUBLE_EQ(r.psds[1].angle, DegToRad(90));
  EXPECT_DOUBLE_EQ(r.psds[2].position.y, -0.045);
  EXPECT_DOUBLE_EQ(r.psds[2].angle, DegToRad(-90));
  ASSERT_TRUE(r.camera);
  EXPECT_DOUBLE_EQ(r.camera->position.z, 0.072);
  EXPECT_TRUE(r.camera->pan_servo);
  EXPECT_TRUE(r.camera->tilt_servo);
  EXPECT_DOUBLE_EQ(r.camera->pan_min, DegToRad(-90));
  EXPECT_DOUBLE_EQ(r.camera->pan_max, DegToRad(90));
  EXPECT_DOUBLE_EQ(r.camera->tilt_min, DegToRad(-95));
  EXPECT_DOUBLE_EQ(r.camera->tilt_max, DegToRad(85));
  EXPECT_EQ(r.camera->width, 80);
  EXPECT_EQ(r.camera->height, 60);
  EXPECT_DOUBLE_EQ(r.wheel.diameter, 0.054);
  EXPECT_DOUBLE_EQ(r.wheel.max_rate, DegToRad(3600));
  EXPECT_EQ(r.wheel.ticks_per_rev, 1100);
  EXPECT_DOUBLE_EQ(r.wheel.base, 0.090);
  EXPECT_EQ(r.drive, "DIFFERENTIAL_DRIVE");
  EXPECT_EQ(r.source, Shared("S4Y.robi"));
}

TEST(RobotFile, SharedLabBot) {
  const RobotSpec r = LoadRobi(Shared("LabBot.robi"));
  EXPECT_EQ(r.name, "LabBot2");  // quotes stripped
  EXPECT_DOUBLE_EQ(r.mass, 50);
  ASSERT_EQ(r.psds.size(), 3u);  // the commented-out PSDs are not read
  EXPECT_EQ(r.psds[0].id, 1);
  EXPECT_DOUBLE_EQ(r.psds[0].position.x, 0.030);
  EXPECT_DOUBLE_EQ(r.psds[0].position.z, 0.080);
  EXPECT_EQ(r.psds[2].id, 3);
  EXPECT_DOUBLE_EQ(r.psds[2].angle, DegToRad(-90));
  ASSERT_TRUE(r.camera);
  // LabBot form: maximum pan and tilt, no resolution (so the 160x120 default).
  EXPECT_TRUE(r.camera->pan_servo);
  EXPECT_DOUBLE_EQ(r.camera->pan_max, DegToRad(90));
  EXPECT_DOUBLE_EQ(r.camera->tilt_min, DegToRad(-90));
  EXPECT_DOUBLE_EQ(r.camera->tilt, 0);
  EXPECT_EQ(r.camera->width, 160);
  EXPECT_EQ(r.camera->height, 120);
  EXPECT_DOUBLE_EQ(r.wheel.diameter, 0.045);
  EXPECT_EQ(r.wheel.ticks_per_rev, 540);
  EXPECT_DOUBLE_EQ(r.wheel.base, 0.070);
  EXPECT_DOUBLE_EQ(r.diameter, RobotSpec{}.diameter);  // no diameter line: default
}

TEST(RobotFile, ShippedS4Y) {
  const RobotSpec r = LoadRobi(std::string(MBL_SOURCE_DIR) + "/robots/s4y.robi");
  EXPECT_EQ(r.name, "S4Y");
  EXPECT_DOUBLE_EQ(r.diameter, 0.186);
  EXPECT_DOUBLE_EQ(r.max_speed, 0.6);
  EXPECT_DOUBLE_EQ(r.max_turn, DegToRad(300));
  EXPECT_EQ(r.psds.size(), 3u);
  ASSERT_TRUE(r.camera);
  EXPECT_TRUE(r.camera->pan_servo);
  EXPECT_FALSE(r.camera->tilt_servo);
  EXPECT_DOUBLE_EQ(r.camera->pan, 0);
  EXPECT_DOUBLE_EQ(r.camera->tilt, DegToRad(-5));
  EXPECT_EQ(r.camera->width, 160);
  EXPECT_EQ(r.camera->height, 120);
}

TEST(RobotFile, NumericCameraForms) {
  auto r = ParseRobi("camera 45 0 72 10 -5 80 60\n", "r");  // pan tilt width height
  EXPECT_DOUBLE_EQ(r.camera->pan, DegToRad(10));
  EXPECT_DOUBLE_EQ(r.camera->tilt, DegToRad(-5));
  EXPECT_EQ(r.camera->width, 80);
  EXPECT_FALSE(r.camera->pan_servo);
  r = ParseRobi("camera 45 0 72 0 -20 640 480\n", "r");
  EXPECT_EQ(r.camera->height, 480);
  r = ParseRobi("camera 45 0 72\n", "r");
  EXPECT_DOUBLE_EQ(r.camera->tilt, CameraSpec{}.tilt);
}

TEST(RobotFile, UnknownKeywordsAndCommentsAreIgnored) {
  const RobotSpec r = ParseRobi("# comment\nmodel x.ms3d\nlidar 360 0\n\n  speed 300\naxis 60\n", "r");
  EXPECT_DOUBLE_EQ(r.max_speed, 0.3);
  EXPECT_FALSE(r.camera);
  EXPECT_TRUE(r.psds.empty());
}

TEST(RobotFile, MalformedNumbersNameFileLineColumn) {
  EXPECT_EQ(ErrorOf("name x\ndiameter 18o\n"), "r.robi:2:10: expected robot diameter in mm (a number), got '18o'");
  EXPECT_EQ(ErrorOf("speed\n"), "r.robi:1:6: expected maximum speed in mm/s (a number), got end of line");
  EXPECT_EQ(ErrorOf("\n\npsd PSD_LEFT 56 x 30 90\n"), "r.robi:3:17: expected PSD y in mm (a number), got 'x'");
  EXPECT_EQ(ErrorOf("psd\n"), "r.robi:1:4: expected a PSD name");
  EXPECT_EQ(ErrorOf("camera 45 0 72 SERVO1(-90;90) 0\n"),
            "r.robi:1:16: expected SERVO1(min,max) in degrees, got 'SERVO1(-90;90)'");
  EXPECT_EQ(ErrorOf("camera 45 0 72 SERVO1(-90,9O) 0\n"),
            "r.robi:1:27: expected servo maximum angle in degrees (a number), got '9O'");
  EXPECT_EQ(ErrorOf("wheel 54 3600 1100.5 90\n"),
            "r.robi:1:15: expected encoder ticks per revolution (an integer), got '1100.5'");
  EXPECT_EQ(ErrorOf("turn -3\n"), "r.robi:1:6: maximum turn rate must be positive");
  EXPECT_EQ(ErrorOf("camera 1 2 3 0 0 160 12x\n"),
            "r.robi:1:22: expected camera image height in pixels (or maximum tilt in degrees) (a number), got '12x'");
}

TEST(RobotFile, MissingFile) {
  try {
    LoadRobi("/nonexistent.robi");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent.robi: cannot open file");
  }
}

}  // namespace
}  // namespace mbl
