// The `mbl` command line as users drive it: exit codes, error messages, JSON fields.
#include <gtest/gtest.h>

#include <algorithm>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include "run_mbl.h"  // (same folder: these tests link no mbl library)

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Result = mbl::test::MblResult;
Result Mbl(const std::string& args) { return mbl::test::RunMbl(args); }

std::string TempFile(const std::string& name, const std::string& text) {
  std::string path = mbl::test::TempPath(name);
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

// The done-when of table-defined monitors: a cycle, an unknown name and a type error, each with
// file:line:column, all in one run, exit 2.
TEST(Cli, CheckReportsTableMonitorCyclesUnknownNamesAndTypeErrors) {
  const std::string bad = TempFile("bad-monitors.mbt",
                                   "monitor LOOP_A = LOOP_B & PURSUING\n"
                                   "monitor LOOP_B = !LOOP_A\n"
                                   "monitor NEAR = PSD_FRONTT < 200\n"
                                   "monitor ODD = PSD_LEFT & PURSUING\n"
                                   "MG 1 1 NEAR\n");
  const Result r = Mbl("check " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(bad + ":2:9: monitor dependency cycle: LOOP_A -> LOOP_B -> LOOP_A"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(bad + ":3:16: unknown monitor 'PSD_FRONTT'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(bad + ":4:15: '&' needs a boolean on each side; 'PSD_LEFT' is a scalar monitor"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3) << r.out;  // nothing about rule 5's NEAR
}

TEST(Cli, TableMonitorsAreListedCheckedAndSelectedWith) {
  const std::string table = TempFile("own.mbt",
                                     "monitor WALL_NEAR = DIST_AHEAD < 0.3 & !GOAL_VISIBLE ; a wall close ahead\n"
                                     "monitor SIDE_GAP = abs(DIST_LEFT - DIST_RIGHT)\n"
                                     "RL90 10 =SIDE_GAP:1@0,9@1 WALL_NEAR\n"
                                     "STOP 5 1\n");
  Result r = Mbl("check --vocabulary example " + table);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("2 rules, 2 monitors, valid"), std::string::npos) << r.out;
  r = Mbl("monitors --vocabulary example --table " + table);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("WALL_NEAR"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("a wall close ahead  = DIST_AHEAD < 0.3 & !GOAL_VISIBLE  (table)"), std::string::npos) << r.out;
  const auto json = nlohmann::json::parse(Mbl("monitors --vocabulary example --json --table " + table).out);
  EXPECT_EQ(json.back()["name"], "SIDE_GAP");
  EXPECT_EQ(json.back()["kind"], "scalar");
  EXPECT_EQ(json.back()["definition"], "abs(DIST_LEFT - DIST_RIGHT)");
  // select evaluates them from the monitors they read.
  r = Mbl("select --vocabulary example " + table + " --set 'DIST_AHEAD=0.1,DIST_LEFT=0.2,DIST_RIGHT=0.7' --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["table_monitors"]["WALL_NEAR"], true);
  EXPECT_NEAR(j["table_monitors"]["SIDE_GAP"].get<double>(), 0.5, 1e-6);
  EXPECT_EQ(j["rules"][0]["status"], "chosen");
  EXPECT_NEAR(j["rules"][0]["weight"].get<double>(), 5.0, 1e-5);
  r = Mbl("select --vocabulary example " + table + " --set 'WALL_NEAR'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("'WALL_NEAR' is defined in the table"), std::string::npos) << r.out;
}

// Goal-modules by name from the registry: listed, chosen with --module, unknown ones refused.
TEST(Cli, GoalModulesAreRegisteredByName) {
  const auto modules = nlohmann::json::parse(Mbl("modules --json").out);
  ASSERT_EQ(modules.size(), 4u);
  EXPECT_EQ(modules[0]["name"], "find_goal");
  EXPECT_EQ(modules[0]["vocabulary"], "navigation");
  EXPECT_EQ(modules[1]["name"], "return_to_start");
  EXPECT_EQ(modules[2]["name"], "push_box");
  EXPECT_EQ(modules[2]["vocabulary"], "push");
  EXPECT_EQ(modules[3]["name"], "find_box");
  EXPECT_EQ(Mbl("check --module push_box " + std::string(MBL_SOURCE_DIR) + "/tables/push.mbt").code, 0);
  EXPECT_EQ(Mbl("check --module find_goal " + std::string(MBL_SOURCE_DIR) + "/tables/navigation.mbt").code, 0);
  Result r = Mbl("run --module nope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown goal-module 'nope' (expected find_goal | return_to_start | push_box | find_box"),
            std::string::npos)
      << r.out;
  r = Mbl("run --module return_to_start");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("run it in a plan"), std::string::npos) << r.out;
  const auto run = nlohmann::json::parse(Mbl("run --module find_goal --time-limit 5 --json").out);
  EXPECT_EQ(run["reason"], "timed_out");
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
  EXPECT_EQ(Mbl("select --vocabulary example " + kExample +
                " --set BLOCKED_AHEAD,OPEN_LEFT,OPEN_RIGHT --draws 50 --seed 9 --json")
                .out,
            Mbl("select --vocabulary example " + kExample +
                " --set BLOCKED_AHEAD,OPEN_LEFT,OPEN_RIGHT --draws 50 --seed 9 --json")
                .out);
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
  const std::string drift = TempFile("drift.yaml", "correct_drift: sometimes\n");
  const Result d = Mbl("run --time-limit 1 --config " + drift);
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.out.find(drift + ":1:16: expected true or false for 'correct_drift'"), std::string::npos) << d.out;
  EXPECT_EQ(Mbl("run --speed fast").code, 2);
  EXPECT_EQ(Mbl("render --pose 1,2 -o /tmp/x.png").code, 2);
}

// Every command and subcommand that `mbl --help` lists, as "learn experiment".
std::vector<std::string> Commands(const std::string& prefix = "") {
  std::vector<std::string> out;
  const Result help = Mbl(prefix + " --help");
  std::istringstream lines(help.out);
  bool in_subcommands = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_subcommands = true;
      continue;
    }
    std::smatch m;
    if (in_subcommands && std::regex_match(line, m, std::regex(R"(  ([a-z][a-z-]*)\s.*)"))) {
      const std::string command = (prefix.empty() ? "" : prefix + " ") + m[1].str();
      out.push_back(command);
      for (const std::string& sub : Commands(command)) out.push_back(sub);
    } else if (line.empty()) {
      in_subcommands = false;
    }
  }
  return out;
}

// The options of one command that take a value, by the type its help shows.
std::vector<std::pair<std::string, std::string>> ValueOptions(const std::string& command) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream lines(Mbl(command + " --help").out);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, std::regex(R"(^  (?:-\w,)?(--[a-z][a-z0-9-]*) (FLOAT|TEXT|INT|UINT))"))) {
      out.emplace_back(m[1].str(), m[2].str());
    }
  }
  return out;
}

TEST(Cli, EveryNumberOptionRefusesNanAndInfinityAndEveryOptionAnEmptyValue) {
  // NaN passed every range check (`--time-limit nan` meant no limit), an empty --rule
  // dereferenced nothing: each command's every option is tried, as its help lists them.
  const std::vector<std::string> commands = Commands();
  ASSERT_GE(commands.size(), 20u);
  int floats = 0, values = 0;
  for (const std::string& command : commands) {
    for (const auto& [option, type] : ValueOptions(command)) {
      ++values;
      const Result empty = Mbl(command + " " + option + " ''");
      EXPECT_EQ(empty.code, 2) << command << " " << option << " '': " << empty.out;
      // (an option's own range check, when it has one, may speak first: it is refused all the same)
      EXPECT_NE(empty.out.find(option + ": "), std::string::npos) << command << " " << option << ": " << empty.out;
      if (type != "FLOAT") continue;
      ++floats;
      for (const char* bad : {"nan", "inf", "-inf", "NaN"}) {
        const Result r = Mbl(command + " " + option + " " + bad);
        EXPECT_EQ(r.code, 2) << command << " " << option << " " << bad << ": " << r.out;
        EXPECT_NE(r.out.find(option + ": "), std::string::npos)
            << command << " " << option << " " << bad << ": " << r.out;
        EXPECT_EQ(r.out.find("error: "), std::string::npos)
            << "parsed, then failed later: " << command << " " << option;
      }
    }
  }
  EXPECT_GE(floats, 20);  // the sweep found the options it is meant to try
  const Result nan = Mbl("run --time-limit nan");
  EXPECT_NE(nan.out.find("--time-limit: expected a finite number, got 'nan'"), std::string::npos) << nan.out;
  EXPECT_NE(Mbl("why x.mcap --rule ''").out.find("--rule: an empty value is not allowed"), std::string::npos);
  EXPECT_GE(values, 60);
}

TEST(Cli, PosesAndAnglesAreValidatedOnInput) {
  // These aborted inside Box2D (exit 134) or overflowed an int in the spatial map.
  for (const char* args : {"run --goal 1e38,0", "drive --goal 1e308,0 --cmd 0.1,0,1",
                           "plan " MBL_SOURCE_DIR "/tables/find-and-return.yaml --goal 1e308,0"}) {
    const Result r = Mbl(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find("--goal: coordinates beyond 10 km"), std::string::npos) << args << ": " << r.out;
  }
  const std::string out = mbl::test::TempPath("perceive-huge");
  const Result far = Mbl("perceive --pose 1e38,1,2 -o " + out);
  EXPECT_EQ(far.code, 2);
  EXPECT_NE(far.out.find("--pose: coordinates beyond 10 km ('1e38,1,2')"), std::string::npos) << far.out;
  // A heading of any finite size is a direction: 1e308 degrees is some heading.
  EXPECT_EQ(Mbl("perceive --pose 0.2,0.2,1e308 -o " + out).code, 0);
  EXPECT_EQ(Mbl("perceive --pose 0.2,0.2,0 --pan 1e308 -o " + out).code, 0);
  std::filesystem::remove_all(out);
  const std::string sim = TempFile("huge-angle.sim", "maze warehouse.maz\ncan 900 900 1e308\nrobi S4Y\n");
  std::filesystem::copy_file(std::string(MBL_SOURCE_DIR) + "/worlds/warehouse.maz",
                             std::filesystem::path(sim).parent_path() / "warehouse.maz",
                             std::filesystem::copy_options::overwrite_existing);
  const Result run = Mbl("run " + sim + " --time-limit 3");
  EXPECT_TRUE(run.code == 0 || run.code == 1) << run.out;  // ran: succeeded or timed out
}

TEST(Cli, InputsThatAreNotTextFilesAreErrors) {
  const std::string dir = ::testing::TempDir();
  Result r = Mbl("check " + dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("cannot read rule table: it is a directory"), std::string::npos) << r.out;
  r = Mbl("run --rules " + dir);
  EXPECT_EQ(r.code, 2);
  r = Mbl("run --rules /dev/zero");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/dev/zero: cannot read rule table: not a regular file"), std::string::npos) << r.out;
  r = Mbl("run --config /dev/zero");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/dev/zero: cannot read navigation config: not a regular file"), std::string::npos) << r.out;
  // Invalid UTF-8 passed `check` and then broke every JSON writer, naming no file.
  const std::string table = TempFile("latin1.mbt", "- 10 1 ; warte auf ein Bild (Br\xe4unl)\n");
  r = Mbl("check " + table);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(table + ":1:32: invalid UTF-8 in rule table"), std::string::npos) << r.out;
  const std::string wld = TempFile("latin1.wld", "; M\xfcller\nwidth 2000\nheight 2000\n0 0 2000 0\n");
  r = Mbl("scene " + wld + " --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(wld + ":1:4: invalid UTF-8 in file"), std::string::npos) << r.out;
  const std::string name = TempFile("name\xff.wld", "width 2000\nheight 2000\n0 0 2000 0\n");
  r = Mbl("scene '" + name + "' --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("is not valid UTF-8"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("json.exception"), std::string::npos) << r.out;
}

TEST(Cli, MessagesNameTheFileLineColumnOrOption) {
  const std::string config = TempFile("list.yaml", "- 1\n- 2\n");
  Result r = Mbl("run --config " + config);
  EXPECT_NE(r.out.find(config + ":1:1: expected a map of key: number"), std::string::npos) << r.out;
  r = Mbl("scene " + TempFile("empty.txt", ""));
  EXPECT_NE(r.out.find("empty.txt:1:1: a micromouse maze needs at least one row of cells"), std::string::npos) << r.out;
  r = Mbl("scene --cell-size 0 " + std::string(MBL_THIRD_PARTY_DIR) + "/micromouse/50.txt");
  EXPECT_NE(r.out.find("--cell-size: cell size must be between 0 and 100 m"), std::string::npos) << r.out;
  const std::string file = TempFile("a-file", "x");
  r = Mbl("learn experiment --seeds 1 --steps 100 -o " + file + "/sub");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("error: " + file + "/sub: cannot create the output directory"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("filesystem error"), std::string::npos) << r.out;
}

TEST(Cli, ConsoleBindAddressesAreParsedStrictly) {
  // 999.999.1.1 was taken for 231.231.1.1.
  const Result r = Mbl("console --bind 999.999.1.1 --exit-after 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--bind: expected an IPv4 address"), std::string::npos) << r.out;
  EXPECT_EQ(Mbl("console --bind example.com --exit-after 1").code, 2);
}

}  // namespace

namespace {

// `mbl eval --noise-scale LIST --compare LINES`: a degradation table with a row per line and
// scale, the runs at scale 0 noise-free, and an SVG plot of it.
TEST(CliEval, ADegradationTableHasARowPerLineAndScale) {
  const std::string svg = mbl::test::TempPath("degradation.svg");
  const std::string scene = std::string(MBL_SOURCE_DIR) + "/worlds/eval/square1.sim";
  const auto r = Mbl("eval " + scene + " --seeds 2 --noise-scale 0,2 --compare learned,cautious --json --plot " + svg);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["degradation"].size(), 4u);
  EXPECT_EQ(j["degradation"][0]["line"], "learned");
  EXPECT_EQ(j["degradation"][0]["noise_scale"], 0.0);
  EXPECT_EQ(j["degradation"][3]["line"], "cautious");
  EXPECT_EQ(j["degradation"][3]["noise_scale"], 2.0);
  for (const auto& row : j["degradation"]) EXPECT_EQ(row["runs"], 2);
  // Scale 0 is the ideal profile: odometry exact to the encoder ticks.
  EXPECT_LT(j["degradation"][0]["median_odometry_error_m"].get<double>(), 0.01);
  EXPECT_GT(j["degradation"][1]["median_odometry_error_m"].get<double>(), 0.01);
  std::ifstream in(svg);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("<svg"), std::string::npos);  // (gnuplot's)
  EXPECT_NE(text.str().find(">cautious<"), std::string::npos);
  EXPECT_NE(text.str().find("<path"), std::string::npos);
}

TEST(CliEval, BadDegradationOptionsAreErrors) {
  const std::string scene = std::string(MBL_SOURCE_DIR) + "/worlds/eval/square1.sim";
  EXPECT_EQ(Mbl("eval " + scene + " --seeds 1 --noise-scale 0,-1").code, 2);
  EXPECT_EQ(Mbl("eval " + scene + " --seeds 1 --noise-scale 1,x").code, 2);
  const auto compare = Mbl("eval " + scene + " --seeds 1 --compare learned,fast");
  EXPECT_EQ(compare.code, 2);
  EXPECT_NE(compare.out.find("--compare: expected learned, cautious, wall-follower or random-walk, got 'fast'"),
            std::string::npos)
      << compare.out;
  EXPECT_EQ(Mbl("eval " + scene + " --seeds 1 --plot table.png").code, 2);
}

// An evaluation interrupted by Ctrl-C keeps every finished run in its results log, says what
// was lost, and --resume runs only the rest: the table is the uninterrupted one.
TEST(CliEval, InterruptedEvaluationsResume) {
  const std::string src = MBL_SOURCE_DIR;
  const std::string args = "eval " + src + "/worlds/eval/square1.sim " + src + "/worlds/default.sim --seeds 6";
  const Result reference = mbl::test::RunMbl(args + " --json", false);
  ASSERT_EQ(reference.code, 0) << reference.out;
  const std::string log = mbl::test::TempPath("interrupted.jsonl");
  const std::string err = mbl::test::TempPath("interrupted.err");
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string command =
        mbl::test::MblPath() + " " + args + " --jobs 2 --results " + log + " >/dev/null 2>" + err;
    execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Ctrl-C once a run has finished.
  for (int i = 0; i < 4000; ++i) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().find("\"result\"") != std::string::npos) break;
    usleep(5000);
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream said_in(err);
  std::stringstream said;
  said << said_in.rdbuf();
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) GTEST_SKIP() << "the evaluation finished before the interrupt";
  EXPECT_EQ(WEXITSTATUS(status), 130) << said.str();
  EXPECT_NE(said.str().find("error: interrupted (signal 2):"), std::string::npos) << said.str();
  EXPECT_NE(said.str().find("--resume " + log + " runs only the rest"), std::string::npos) << said.str();
  // A new log is never written over an old one.
  const Result again = Mbl(args + " --results " + log);
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.out.find(log + ": exists: a results log is never overwritten"), std::string::npos) << again.out;
  // Another evaluation cannot resume it.
  const Result other = Mbl(args + " --time-limit 50 --resume " + log);
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.out.find("the log is of another batch (config.--time-limit is missing from the log)"),
            std::string::npos)
      << other.out;
  const Result resumed = mbl::test::RunMbl(args + " --json --resume " + log, false);
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_EQ(resumed.out, reference.out);
}

// A results log that is not one: the file and line, exit 2.
TEST(CliEval, ABadResultsLogNamesItsLine) {
  const std::string scene = std::string(MBL_SOURCE_DIR) + "/worlds/eval/square1.sim";
  const std::string header =
      R"({"batch":"eval","config":{"--seeds":["1"],"SCENE":[")" + scene + R"("]},"jobs":1,"mbl_results":1})";
  const std::string log =
      TempFile("bad.jsonl", header + "\n{\"job\":0,\"key\":{},\"result\":7,\"rank\":0,\"wall_s\":1}\n");
  const Result r = Mbl("eval " + scene + " --seeds 1 --resume " + log);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("job 0 is {} in the log but"), std::string::npos) << r.out;
  const std::string torn = TempFile("torn.jsonl", header + "\nnot json\n");
  const Result t = Mbl("eval " + scene + " --seeds 1 --resume " + torn);
  EXPECT_EQ(t.code, 2);
  EXPECT_NE(t.out.find(torn + ":2: expected a JSON object (a results log record)"), std::string::npos) << t.out;
  const Result c = Mbl("eval compare " + torn + " " + torn);
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.out.find(torn + ":2:"), std::string::npos) << c.out;
}

// `eval compare`: Fisher's exact test on successes, Mann-Whitney on times, a verdict per scene;
// and --report's summary.md and plots.
TEST(CliEval, CompareTwoLogsAndReport) {
  const std::string src = MBL_SOURCE_DIR;
  const std::string scenes = src + "/worlds/eval/square1.sim " + src + "/worlds/eval/rect4.sim --seeds 8";
  const std::string a = mbl::test::TempPath("learned.jsonl"), b = mbl::test::TempPath("short.jsonl");
  const std::string c = mbl::test::TempPath("cautious.jsonl"), report = mbl::test::TempPath("report");
  ASSERT_EQ(Mbl("eval " + scenes + " --results " + a + " --report " + report).code, 0);
  ASSERT_EQ(Mbl("eval " + scenes + " --time-limit 4 --results " + b).code, 0);  // too short to get there
  ASSERT_EQ(Mbl("eval " + scenes + " --driver cautious --results " + c).code, 0);
  const Result same = Mbl("eval compare " + a + " " + a + " --json");
  ASSERT_EQ(same.code, 0) << same.out;
  const auto js = nlohmann::json::parse(same.out);
  for (const auto& row : js["scenes"]) {
    EXPECT_DOUBLE_EQ(row["fisher_p"].get<double>(), 1.0);
    EXPECT_TRUE(row["more_successes"].is_null());
    EXPECT_TRUE(row["faster"].is_null());
  }
  const Result r = Mbl("eval compare " + a + " " + b + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["overall"]["a"]["successes"], 16);
  EXPECT_LT(j["overall"]["b"]["successes"].get<int>(), 8) << r.out;
  EXPECT_EQ(j["overall"]["more_successes"], "A") << r.out;
  EXPECT_LT(j["overall"]["fisher_p"].get<double>(), 0.01);
  const Result text = Mbl("eval compare " + a + " " + b);
  EXPECT_NE(text.out.find("A succeeds more"), std::string::npos) << text.out;
  // Both always succeed; the learned driver is faster (the cautious one slows before turning).
  const auto faster = nlohmann::json::parse(Mbl("eval compare " + a + " " + c + " --json").out);
  EXPECT_TRUE(faster["overall"]["more_successes"].is_null());
  EXPECT_EQ(faster["overall"]["faster"], "A");
  EXPECT_EQ(faster["scenes"][0]["scene"], "square1");
  EXPECT_LT(faster["scenes"][0]["mann_whitney_p_holm"].get<double>(), 0.05);
  EXPECT_EQ(Mbl("eval compare " + a).code, 2);
  EXPECT_EQ(Mbl("eval compare " + a + " /nonexistent.jsonl").code, 2);
  // The report: the table with where it came from, and gnuplot's plots.
  std::ifstream in(report + "/summary.md");
  std::stringstream md;
  md << in.rdbuf();
  EXPECT_NE(md.str().find("| commit | `"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| command | `mbl eval "), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| square1 | 8/8 |"), std::string::npos) << md.str();
  for (const char* plot : {"success.svg", "times.svg", "collisions.svg", "results.json"})
    EXPECT_TRUE(std::filesystem::exists(report + "/" + plot)) << plot;
  std::filesystem::remove_all(report);
}

}  // namespace
