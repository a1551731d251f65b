// `mbl serve --ros2` and `mbl run --robot ros2` as users run them: separate processes talking
// over loopback DDS. Each test has its own DDS domain (tests run two at a time).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "app/test/run_mbl.h"
#include "ros2/test/fake_robot.h"

namespace {

using mbl::test::RunMbl;

/// Starts `mbl ARGS` in the background, stdout and stderr to `log`.
pid_t Spawn(const std::string& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string command = "exec " + mbl::test::MblPath() + " " + args + " >" + log + " 2>&1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The fake robot ticking at 50 Hz of wall time on its own thread.
class Ticking {
 public:
  explicit Ticking(mbl::ros2::test::FakeRobot& fake)
      : thread_([this, &fake] {
          double t = 5000;
          for (int n = 0; !stop_; ++n, t += 0.02) {
            fake.Publish(t, n % 5 == 0);
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
        }) {}
  ~Ticking() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(Ros2Cli, TheGoalModuleFindsTheCanInTheServedDefaultScene) {
  const std::string log = mbl::test::TempPath("serve.log");
  const pid_t serve = Spawn("serve --ros2 --domain 170 --speed 4 --duration 300", log);
  const auto r = RunMbl("run --robot ros2 --domain 170 --json", false);
  kill(serve, SIGINT);
  EXPECT_EQ(Wait(serve), 0) << Read(log);
  ASSERT_EQ(r.code, 0) << r.out << Read(log);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "succeeded");
  EXPECT_LT(j["sim_time_s"].get<double>(), 120);
  EXPECT_GT(j["ros2"]["camera_frames"].get<int>(), 10);
  EXPECT_EQ(j["ros2"]["rejected_messages"], 0);
  // No scene named: nothing to score against (a real robot's run looks the same).
  EXPECT_TRUE(j["ground_truth_success"].is_null());
  EXPECT_NE(Read(log).find("serve: "), std::string::npos);
}

TEST(Ros2Cli, TheServedScenesGroundTruthScoresTheRun) {
  const std::string log = mbl::test::TempPath("serve2.log");
  const pid_t serve = Spawn("serve --ros2 --domain 171 --speed 4 --duration 300", log);
  const auto r = RunMbl("run --robot ros2 --domain 171 --json " MBL_SOURCE_DIR "/worlds/default.sim", false);
  kill(serve, SIGINT);
  Wait(serve);
  ASSERT_EQ(r.code, 0) << r.out << Read(log);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ground_truth_success"], true);
  EXPECT_LT(j["ground_truth_goal_distance_m"].get<double>(), 0.5);
  EXPECT_GT(j["path_length_m"].get<double>(), 1);
}

TEST(Ros2Cli, CommandsReachAPlainDdsRobotWithRos2TypeNamesAndQos) {
  mbl::ros2::test::FakeRobot fake(172);
  std::vector<std::pair<double, double>> twists;
  std::vector<mbl::ros2::test::Endpoint> writers;
  {
    Ticking ticking(fake);
    const std::string log = mbl::test::TempPath("run172.log");
    const pid_t run = Spawn("run --robot ros2 --domain 172 --time-limit 3 --json", log);
    for (int i = 0; i < 500 && writers.size() < 2; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      writers = fake.CommandWriters();
    }
    const int code = Wait(run);
    EXPECT_TRUE(code == 0 || code == 1) << Read(log);
    EXPECT_NE(Read(log).find("\"status\""), std::string::npos) << Read(log);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  twists = fake.Twists();
  ASSERT_EQ(writers.size(), 2u);
  for (const auto& w : writers) {
    if (w.topic == "rt/cmd_vel") {
      EXPECT_EQ(w.type, "geometry_msgs::msg::dds_::Twist_");
    } else {
      EXPECT_EQ(w.topic, "rt/camera_pan/command");
      EXPECT_EQ(w.type, "std_msgs::msg::dds_::Float64_");
    }
    EXPECT_TRUE(w.reliable) << w.topic;  // commands: reliable, as ROS 2's default QoS
  }
  ASSERT_GT(twists.size(), 50u);                       // one per tick for about 3 s
  EXPECT_EQ(twists.back(), std::make_pair(0.0, 0.0));  // and the robot left standing
}

TEST(Ros2Cli, CtrlCStopsTheRobotAndEndsTheRunAborted) {
  mbl::ros2::test::FakeRobot fake(173);
  Ticking ticking(fake);
  const std::string out = mbl::test::TempPath("run173.json");
  const pid_t run = Spawn("run --robot ros2 --domain 173 --json", out);
  for (int i = 0; i < 500 && fake.Twists().size() < 20; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(fake.twists.size(), 20u);
  kill(run, SIGINT);
  EXPECT_EQ(Wait(run), 1);
  const std::string text = Read(out);
  EXPECT_NE(text.find("ros2: interrupted: the robot is stopped"), std::string::npos) << text;
  EXPECT_NE(text.find("\"reason\": \"aborted\""), std::string::npos) << text;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(fake.Twists().back(), std::make_pair(0.0, 0.0));
}

TEST(Ros2Cli, TheLiveConsoleDrivesARos2RobotAndLeavesItStanding) {
  mbl::ros2::test::FakeRobot fake(179);
  Ticking ticking(fake);
  const auto r = RunMbl("console --robot ros2 --domain 179 --port 0 --exit-after 4");
  EXPECT_EQ(r.code, 0) << r.out;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto twists = fake.Twists();
  ASSERT_GT(twists.size(), 50u) << r.out;  // the navigation module drove it, tick by tick
  EXPECT_EQ(twists.back(), std::make_pair(0.0, 0.0));
  EXPECT_EQ(RunMbl("console --robot ros2 --learn --exit-after 1").code, 2);
}

TEST(Ros2Cli, NoRobotMeansExitTwoNamingTheSilentTopics) {
  const std::string profile = mbl::test::TempPath("quick.yaml");
  std::ofstream(profile) << "robot: builtin:robots/s4y.robi\npsds: {PSD_FRONT: psd/front, PSD_LEFT: psd/left, "
                            "PSD_RIGHT: psd/right}\ntimeouts: {start: 1}\n";
  const auto r = RunMbl("run --robot ros2:" + profile + " --domain 174");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("error: ros2: no valid message on rt/odom, rt/psd/front, rt/psd/left, rt/psd/right, "
                       "rt/camera/image_raw, rt/joint_states within 1 s (DDS domain 174)"),
            std::string::npos)
      << r.out;
}

// 3.6.1's calibration against a served robot whose dynamics differ from the defaults (S4Y's
// 1.5 m/s^2, 1200 deg/s^2, no lag, no deadband): the fit recovers them within 10 % (the
// accelerations), 10 ms (lag, camera latency) and 5 mm/s (deadband), and the profile it writes
// loads.
TEST(Ros2Cli, CalibrationRecoversTheServedRobotsDynamics) {
  const std::string truth = mbl::test::TempPath("truth.yaml");
  std::ofstream(truth) << "robot: builtin:robots/s4y.robi\n"
                          "psds: {PSD_FRONT: psd/front, PSD_LEFT: psd/left, PSD_RIGHT: psd/right}\n"
                          "calibration: {max_accel: 0.8, max_turn_accel_deg: 500, motor_lag: 0.08, deadband: 0.03, "
                          "camera_latency: 0.04}\n";
  const std::string log = mbl::test::TempPath("serve175.log");
  const pid_t serve = Spawn("serve " MBL_SOURCE_DIR
                            "/src/ros2/test/scenes/calibration.sim --ros2 --domain 175 --speed 4 "
                            "--noise ideal --profile " +
                                truth,
                            log);
  const std::string out = mbl::test::TempPath("calibrated.yaml");
  const auto r = RunMbl("calibrate --robot ros2 --domain 175 --json -o " + out, false);
  kill(serve, SIGINT);
  Wait(serve);
  ASSERT_EQ(r.code, 0) << r.out << Read(log);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["max_accel_m_s2"].get<double>(), 0.8, 0.08);
  EXPECT_NEAR(j["max_turn_accel_deg_s2"].get<double>(), 500, 50);
  EXPECT_NEAR(j["motor_lag_s"].get<double>(), 0.08, 0.01);
  EXPECT_NEAR(j["deadband_m_s"].get<double>(), 0.03, 0.005);
  EXPECT_NEAR(j["camera_latency_s"].get<double>(), 0.04, 0.01);
  EXPECT_NEAR(j["odometry_scale"].get<double>(), 1, 0.02);  // ideal encoders, measured against the wall
  const std::string text = Read(out);
  EXPECT_NE(text.find("robot: builtin:robots/s4y.robi"), std::string::npos) << text;
  EXPECT_NE(text.find("calibration:"), std::string::npos) << text;
  EXPECT_EQ(RunMbl("serve --ros2 --duration 0.05 --domain 176 --profile " + out).code, 0);
}

TEST(Ros2Cli, CalibrationStopsWhenAWallIsTooNear) {
  const std::string log = mbl::test::TempPath("serve177.log");
  // The robot faces a wall 1 m ahead: the first step forward brings it within 0.85 m.
  const pid_t serve =
      Spawn("serve " MBL_SOURCE_DIR "/src/ros2/test/scenes/calibration.sim --ros2 --domain 177 --speed 4", log);
  const auto r =
      RunMbl("calibrate --robot ros2 --domain 177 --min-distance 0.85 -o " + mbl::test::TempPath("never.yaml"));
  kill(serve, SIGINT);
  Wait(serve);
  EXPECT_EQ(r.code, 1) << r.out << Read(log);
  EXPECT_NE(r.out.find("stopped early: PSD_FRONT reads"), std::string::npos) << r.out;
}

TEST(Ros2Cli, ARunOverRos2IsRecordedForWhyAndPathButNotReplayed) {
  const std::string log = mbl::test::TempPath("serve178.log");
  const pid_t serve = Spawn("serve --ros2 --domain 178 --speed 4 --duration 300", log);
  const std::string rec = mbl::test::TempPath("ros2.mcap");
  const auto r = RunMbl("run --robot ros2 --domain 178 --time-limit 20 --record " + rec);
  kill(serve, SIGINT);
  Wait(serve);
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.out;
  const auto why = RunMbl("why " + rec + " --time 5");
  EXPECT_EQ(why.code, 0) << why.out;
  const std::string svg = mbl::test::TempPath("ros2-path.svg");
  const auto path = RunMbl("path " + rec + " -o " + svg);
  EXPECT_EQ(path.code, 0) << path.out;
  const auto replay = RunMbl("replay " + rec + " --verify");
  EXPECT_EQ(replay.code, 2);
  EXPECT_NE(replay.out.find("recorded on a ROS 2 robot (ros2): there is nothing to simulate again"), std::string::npos)
      << replay.out;
}

TEST(Ros2Cli, BadServeAndRobotOptionsAreRefused) {
  EXPECT_EQ(RunMbl("serve").code, 2);  // which transport?
  auto r = RunMbl("serve --ros2 --speed max");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--speed: a served robot keeps to a clock"), std::string::npos) << r.out;
  r = RunMbl("run --robot ros3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--robot: expected sim, ros2 or ros2:PROFILE, got 'ros3'"), std::string::npos) << r.out;
  r = RunMbl("run --robot ros2 --speed 2");
  EXPECT_EQ(r.code, 2);
  r = RunMbl("run --robot ros2 --domain 300");
  EXPECT_EQ(r.code, 2);
  r = RunMbl("run --robot ros2:/nonexistent.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/nonexistent.yaml"), std::string::npos) << r.out;
}

}  // namespace
