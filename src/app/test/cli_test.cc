// The `mbl` command line as users drive it: exit codes, error messages, JSON fields.
#include <gtest/gtest.h>

#include "run_mbl.h"  // (same folder: these tests link no mbl library)
#include <unistd.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

using Result = mbl::test::MblResult;
Result Mbl(const std::string& args) { return mbl::test::RunMbl(args); }

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = mbl::test::TempPath(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const std::string kExample = std::string(MBL_SOURCE_DIR) + "/tables/example.mbt";

TEST(Cli, HelpListsEveryCommand) {
  const Result r = Mbl("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* cmd : {"check", "select", "monitors", "actions", "scene", "draw", "render", "drive", "run"}) {
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
  }
  EXPECT_EQ(Mbl("select --help").code, 0);
}

TEST(Cli, CheckAcceptsShippedTablesAndRejectsBadOnesWithEveryError) {
  EXPECT_EQ(Mbl("check --vocabulary example " + kExample).code, 0);
  EXPECT_EQ(Mbl("check " + std::string(MBL_SOURCE_DIR) + "/tables/navigation.mbt").code, 0);
  const std::string bad = TempFile("bad.mbt", "# two errors\nMG x 1\nMG 1 1 NOPE\n");
  const Result r = Mbl("check " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(bad + ":2:4: expected an integer level, got 'x'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(bad + ":3:8: unknown monitor 'NOPE'"), std::string::npos) << r.out;
  EXPECT_EQ(Mbl("check /nonexistent.mbt").code, 2);
  EXPECT_EQ(Mbl("check --vocabulary nosuch " + kExample).code, 2);
}

TEST(Cli, SelectPrintsEveryRuleAndCountsDraws) {
  const Result r = Mbl("select --vocabulary example " + kExample +
                       " --set 'BLOCKED_AHEAD,OPEN_LEFT,OPEN_RIGHT,DIST_AHEAD=0.05' --draws 20000 --seed 3 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rules"].size(), 14u);
  EXPECT_EQ(j["draws"], 20000);
  int64_t total = 0;
  for (const auto& rule : j["rules"]) {
    for (const char* field : {"index", "action", "level", "status", "weight", "probability", "count"}) {
      EXPECT_TRUE(rule.contains(field)) << field;
    }
    total += rule["count"].get<int64_t>();
  }
  EXPECT_EQ(total, 20000);
  // RL90 and RR90 compete with equal weight 40 at level 50.
  EXPECT_EQ(j["rules"][4]["action"], "RL90");
  EXPECT_DOUBLE_EQ(j["rules"][4]["probability"].get<double>(), 0.5);
  EXPECT_NEAR(j["rules"][4]["count"].get<double>(), 10000, 500);
  EXPECT_EQ(j["rules"][13]["status"], "applicable");  // MM at level 0 is out-levelled
  // Same seed, same draws.
  EXPECT_EQ(Mbl("select --vocabulary example " + kExample + " --set BLOCKED_AHEAD,OPEN_LEFT,OPEN_RIGHT --draws 50 --seed 9 --json").out,
            Mbl("select --vocabulary example " + kExample + " --set BLOCKED_AHEAD,OPEN_LEFT,OPEN_RIGHT --draws 50 --seed 9 --json").out);
}

TEST(Cli, SelectRejectsBadSituations) {
  for (const char* set : {"NOPE", "DIST_AHEAD", "BLOCKED_AHEAD=1", "DIST_AHEAD=abc", "!DIST_AHEAD=1"}) {
    const Result r = Mbl("select --vocabulary example " + kExample + " --set '" + set + "'");
    EXPECT_EQ(r.code, 2) << set << ": " << r.out;
    EXPECT_NE(r.out.find("--set"), std::string::npos) << r.out;
  }
}

TEST(Cli, MonitorsAndActionsAreListed) {
  const auto monitors = nlohmann::json::parse(Mbl("monitors --json").out);
  bool pursuing = false;
  for (const auto& m : monitors) pursuing |= m["name"] == "PURSUING" && m["kind"] == "bool";
  EXPECT_TRUE(pursuing);
  const auto actions = nlohmann::json::parse(Mbl("actions --json").out);
  EXPECT_EQ(actions.size(), 24u);  // the dissertation's 22 actions, MX and "-"
}

TEST(Cli, RunReportsTheResultAsJson) {
  const Result r = Mbl("run --time-limit 5 --seed 4 --json");
  EXPECT_EQ(r.code, 1) << r.out;  // 5 s is too short to find the goal: timed out
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["reason"], "timed_out");
  for (const char* field : {"sim_time_s", "wall_time_s", "real_time_factor", "path_length_m", "collisions", "decisions",
                            "seed", "ground_truth_goal_distance_m"}) {
    EXPECT_TRUE(j.contains(field)) << field;
  }
  EXPECT_EQ(j["seed"], 4);
  EXPECT_NEAR(j["sim_time_s"].get<double>(), 5.0, 0.05);
  EXPECT_EQ(Mbl("run --time-limit 5 --seed 4 --json").out.substr(0, 40), r.out.substr(0, 40));
}

TEST(Cli, RenderAndPerceiveWritePngs) {
  const auto png_header = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string head(8, '\0');
    in.read(head.data(), 8);
    return head;
  };
  const std::string file = mbl::test::TempPath("camera.png");
  ASSERT_EQ(Mbl("render --pose 1,1,0 -o " + file).code, 0);
  EXPECT_EQ(png_header(file), "\x89PNG\r\n\x1a\n");
  const std::string dir = mbl::test::TempPath("perceive");
  ASSERT_EQ(Mbl("perceive --pose 1,1,0 -o " + dir).code, 0);
  for (const char* name : {"map", "camera", "edges", "goal"}) {
    EXPECT_EQ(png_header(dir + "/" + name + ".png"), "\x89PNG\r\n\x1a\n") << name;
  }
  std::filesystem::remove_all(dir);
  const Result jpg = Mbl("render --pose 1,1,0 -o " + mbl::test::TempPath("camera.jpg"));
  EXPECT_EQ(jpg.code, 2);
  EXPECT_NE(jpg.out.find("-o must name a .png file"), std::string::npos) << jpg.out;
}

TEST(Cli, BadInputExitsTwoWithTheFileAndLine) {
  EXPECT_EQ(Mbl("scene /nonexistent.maz --json").code, 2);
  EXPECT_EQ(Mbl("run --rules /nonexistent.mbt").code, 2);
  const std::string config = TempFile("bad.yaml", "small_turn_deg: 20\nno_such_key: 1\n");
  const Result r = Mbl("run --time-limit 1 --config " + config);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(config + ":2:1: unknown navigation setting 'no_such_key'"), std::string::npos) << r.out;
  EXPECT_EQ(Mbl("run --speed fast").code, 2);
  EXPECT_EQ(Mbl("render --pose 1,2 -o /tmp/x.png").code, 2);
}

}  // namespace
