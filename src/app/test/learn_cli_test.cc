// `mbl learn`, `mbl demo record` and `mbl run --driver learned` end to end.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "run_mbl.h"  // (same folder: these tests link no mbl library)

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

using Result = mbl::test::MblResult;
Result Mbl(const std::string& args) { return mbl::test::RunMbl(args); }

std::string Temp(const std::string& name) { return mbl::test::TempPath(name); }

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(LearnCli, DemoLearnAndDriveWithTheTable) {
  const std::string demo = Temp("cli.demo"), table = Temp("cli.q"), curve = Temp("cli.csv");
  Result r = Mbl("demo record --seconds 20 -o " + demo);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Read(demo).rfind("mbl-demos 1\n", 0), 0u);
  r = Mbl("learn --qtable " + table + " --steps 20000 --demos " + demo + " --curve " + curve + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["steps"], 20000);
  EXPECT_GT(j["demo_transitions"].get<int>(), 0);
  EXPECT_EQ(Read(curve).rfind("steps,sim_hours,time_ratio,failure_rate\n", 0), 0u);
  EXPECT_EQ(Read(table).rfind("mbl-qtable 1\n", 0), 0u);
  r = Mbl("learn eval --qtable " + table + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto e = nlohmann::json::parse(r.out);
  EXPECT_EQ(e["physics_learned"]["failure_rate"], 0.0);
  EXPECT_LT(e["physics_learned"]["mean_time_s"].get<double>(), e["physics_cautious"]["mean_time_s"].get<double>());
  r = Mbl("run --driver learned --qtable " + table + " --time-limit 20 --json");
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.out;
  EXPECT_NO_THROW({
    const auto run = nlohmann::json::parse(r.out);
    EXPECT_TRUE(run.is_object());
  });
}

TEST(LearnCli, LearnedDriverFindsTheCanFasterWithoutCollisions) {
  const std::string table = Temp("nav.q");
  ASSERT_EQ(Mbl("learn --qtable " + table + " --steps 100000 --seed 1").code, 0);
  const std::string scene = std::string(MBL_SOURCE_DIR) + "/worlds/eval/square1.sim --seed 1 --json";
  const Result cautious = Mbl("run " + scene + " --driver cautious"),
               learned = Mbl("run " + scene + " --driver learned --qtable " + table);
  ASSERT_EQ(cautious.code, 0) << cautious.out;
  ASSERT_EQ(learned.code, 0) << learned.out;
  const auto c = nlohmann::json::parse(cautious.out), l = nlohmann::json::parse(learned.out);
  EXPECT_LE(l["ground_truth_goal_distance_m"].get<double>(), 0.5);
  EXPECT_EQ(l["collisions"], 0);
  EXPECT_LT(l["sim_time_s"].get<double>(), c["sim_time_s"].get<double>());
}

// Navigation drives with the shipped table unless told otherwise, and that table is exactly what
// its recorded command learns (after a change to the learner: run it again into tables/driver.q,
// and re-measure the evaluation in the README).
TEST(LearnCli, RunsDriveWithTheShippedTableWhichItsCommandReproduces) {
  const std::string shipped = std::string(MBL_SOURCE_DIR) + "/tables/driver.q", table = Temp("driver.q");
  ASSERT_EQ(Mbl("learn --qtable " + table + " --steps 200000 --seed 1").code, 0);
  EXPECT_EQ(Read(table), Read(shipped)) << "tables/driver.q is not what mbl learn --steps 200000 --seed 1 gives";
  const std::string scene = std::string(MBL_SOURCE_DIR) + "/worlds/eval/square5.sim --seed 2 --json";
  const Result by_default = Mbl("run " + scene), given = Mbl("run " + scene + " --driver learned --qtable " + shipped),
               cautious = Mbl("run " + scene + " --driver cautious");
  ASSERT_EQ(by_default.code, 0) << by_default.out;
  ASSERT_EQ(given.code, 0) << given.out;
  ASSERT_EQ(cautious.code, 0) << cautious.out;
  auto a = nlohmann::json::parse(by_default.out), b = nlohmann::json::parse(given.out),
       c = nlohmann::json::parse(cautious.out);
  for (auto* j : {&a, &b, &c}) j->erase("wall_time_s"), j->erase("real_time_factor");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(LearnCli, BadFilesExit2WithTheirPlace) {
  const std::string bad = Temp("bad.q");
  std::ofstream(bad) << "mbl-qtable 1\nstates rings 2 sectors x\n";
  Result r = Mbl("run --driver learned --qtable " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.q:2:"), std::string::npos) << r.out;
  EXPECT_EQ(Mbl("run --driver cautious --qtable " + bad).code, 2);  // a table the driver would not use
  EXPECT_EQ(Mbl("run --driver fast --qtable " + bad).code, 2);
  const std::string demo = Temp("bad.demo");
  std::ofstream(demo) << "mbl-demos 1\n1 2 3\n";
  r = Mbl("learn --qtable " + Temp("x.q") + " --steps 10 --demos " + demo);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.demo:2:"), std::string::npos) << r.out;
  EXPECT_EQ(Mbl("learn --steps 10").code, 2);  // no --qtable
  r = Mbl("learn --sim --relabel 8 --qtable " + Temp("x.q"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--relabel"), std::string::npos) << r.out;
}

TEST(LearnCli, ExperimentComparesTheArms) {
  // Two seeds, 3,000 steps: hindsight + demonstrations reach 1.1 x T*_grid with every test goal
  // (about 1,100 steps), plain Q-learning does not (about 11,500).
  const std::string dir = Temp("experiment");
  const Result r = Mbl("learn experiment --seeds 2 --steps 3000 --eval-every 250 -o " + dir + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* arm : {"plain", "replay", "replay+demos", "hindsight", "hindsight+demos"}) {
    ASSERT_TRUE(j.contains(arm)) << arm;
    EXPECT_EQ(j[arm]["steps_to_1_1"].size(), 2u) << arm;
  }
  EXPECT_TRUE(j["plain"]["median_steps_to_1_1"].is_null());
  ASSERT_FALSE(j["hindsight+demos"]["median_steps_to_1_1"].is_null());
  EXPECT_LE(j["hindsight+demos"]["median_steps_to_1_1"].get<double>(), 2500);
  const std::string summary = Read(dir + "/summary.md");
  EXPECT_NE(summary.find("| hindsight+demos | 2/2 |"), std::string::npos) << summary;
  EXPECT_EQ(Read(dir + "/median.csv").rfind("steps,plain_ratio,plain_failure,replay_ratio", 0), 0u);
}

}  // namespace
