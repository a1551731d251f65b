// The push application end to end in the simulator: it pushes the box into the target zone (by
// ground truth), fails clearly where it cannot, and stays within the public SDK.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <unistd.h>

#include "app/record_run.h"
#include "app/run_scene.h"
#include "app/scene_args.h"
#include "core/error.h"
#include "plan/planner.h"
#include "record/frame.h"
#include "sim/world.h"

namespace mbl::push {
namespace {

const std::string kSource = MBL_SOURCE_DIR;

WorldModel Scene(const std::string& path) {
  app::SceneArgs args;
  args.scene = kSource + "/" + path;
  return app::LoadScene(args);
}

app::RunResult Push(const WorldModel& world, uint64_t seed, const std::string& rules = "") {
  app::RunOptions options;
  options.module = "push_box";
  options.rules = rules;
  options.seed = seed;
  options.time_limit = 600;
  return app::RunScene(world, options);
}

TEST(PushBox, PushesTheBoxIntoTheTargetZone) {
  const WorldModel world = Scene("worlds/push/room-open.sim");
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const app::RunResult r = Push(world, seed);
    EXPECT_EQ(r.status, ModuleStatus::kSucceeded) << seed << " " << r.reason_text;
    ASSERT_TRUE(r.truly_done) << seed;
    EXPECT_TRUE(*r.truly_done) << seed << ": the box is " << r.box_target_distance << " m from the target";
    EXPECT_LT(r.sim_time, 60) << seed;
  }
}

TEST(PushBox, GoesRoundTheBoxWhenItStartsOnTheWrongSide) {
  const app::RunResult r = Push(Scene("worlds/push/room-behind.sim"), 1);
  EXPECT_EQ(r.status, ModuleStatus::kSucceeded) << r.reason_text;
  EXPECT_TRUE(r.truly_done.value_or(false));
}

TEST(PushBox, FramesCarryTheBoxAsItMoves) {
  const WorldModel world = Scene("worlds/push/room-open.sim");
  const int box = PushBoxIndex(world);
  ASSERT_GE(box, 0);
  std::vector<Pose2> track;
  std::string first, again;
  app::RunOptions options;
  options.module = "push_box";
  const auto observe = [&](std::string& text) {
    return [&, box](const record::Frame& f) {
      ASSERT_EQ(f.objects.size(), world.objects.size());
      if (&text == &first) track.push_back(f.objects[box]);
      std::string json;
      record::FrameToJson(f, json);
      text += json;
    };
  };
  const app::RunResult r = app::RunScene(world, options, {observe(first)});
  app::RunScene(world, options, {observe(again)});
  EXPECT_EQ(first, again) << "the same scene and seed must give the same frames";
  ASSERT_FALSE(track.empty());
  EXPECT_EQ(track.front(), world.objects[box].pose);
  EXPECT_GT(Norm(track.back().Position() - track.front().Position()), 0.5);  // pushed the better part of a metre
  EXPECT_NEAR(Norm(track.back().Position() - world.target->centre), r.box_target_distance, 0.02);
}

TEST(PushBox, TheNaiveBaselineIsWorse) {
  // Drive at the box, then towards the target: it pushes the box wherever it first meets it.
  const WorldModel world = Scene("worlds/push/room-open.sim");
  int naive = 0, table = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const app::RunResult n = Push(world, seed, kSource + "/tables/push-naive.mbt");
    EXPECT_FALSE(n.status == ModuleStatus::kSucceeded && !n.truly_done.value_or(false)) << "a false success";
    naive += n.truly_done.value_or(false) && n.status == ModuleStatus::kSucceeded;
    table += Push(world, seed).status == ModuleStatus::kSucceeded;
  }
  EXPECT_LT(naive, table);
}

// Scenes where the box cannot get to the target: a clear failure reason, never a success.
TEST(PushBox, ABoxWedgedInACornerIsJammed) {
  const app::RunResult r = Push(Scene("src/push/test/scenes/corner-jam.sim"), 1);
  EXPECT_EQ(r.status, ModuleStatus::kFailed);
  EXPECT_EQ(r.reason_text, "box_jammed");
  EXPECT_LT(r.sim_time, 600);  // said so before the time ran out
}

TEST(PushBox, AnUnreachableTargetIsAFailure) {
  const app::RunResult r = Push(Scene("src/push/test/scenes/pen.sim"), 1);
  EXPECT_EQ(r.status, ModuleStatus::kFailed);
  EXPECT_EQ(r.reason_text, "box_jammed");
  EXPECT_FALSE(r.truly_done.value_or(true));
}

TEST(PushBox, NoTargetIsTargetNotFound) {
  const app::RunResult r = Push(Scene("src/push/test/scenes/no-target.sim"), 1);
  EXPECT_EQ(r.status, ModuleStatus::kFailed);
  EXPECT_EQ(r.reason_text, "target_not_found");
  EXPECT_FALSE(r.truly_done);  // no zone: nothing to check it against
}

TEST(PushScene, TwoPushBoxesAreAnError) {
  try {
    Scene("src/push/test/scenes/two-boxes.sim");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("two boxes of the push box's colour, at 1000 1000 mm and 2000 2000 mm"),
              std::string::npos)
        << e.what();
  }
}

TEST(PushScene, ABoxInAWallIsLeftOutWithAWarning) {
  const WorldModel world = Scene("src/push/test/scenes/box-in-wall.sim");
  EXPECT_EQ(PushBoxIndex(world), -1);
  ASSERT_FALSE(world.warnings.empty());
  EXPECT_NE(world.warnings.back().message.find("the box at 1500 3000 mm stands in the wall"), std::string::npos)
      << world.warnings.back().message;
}

// A plan's steps share what they know: push_box starts where find_box saw the box, and
// return_to_start finds its way on find_goal's map.
TEST(PlanMemory, TheRecipeFindsPushesAndReturns) {
  const WorldModel world = Scene("worlds/push/two-rooms.sim");
  app::RunOptions options;
  options.recipe = kSource + "/tables/find-box-and-push.yaml";
  app::SceneRun run(world, options);
  run.Run();
  const PlanResult& plan = run.Plan()->Result();
  ASSERT_EQ(plan.outcomes.size(), 3u);
  EXPECT_TRUE(plan.succeeded) << plan.outcomes.back().module << " " << plan.outcomes.back().reason_text;
  EXPECT_LE(run.Result().box_target_distance, world.target->radius);
  EXPECT_LT(Norm(run.Sim()->TruePose().Position() - world.start.Position()), 0.5);
  const WorldMemory memory = run.Memory();
  EXPECT_TRUE(memory.places.count("box") && memory.places.count("target"));
  EXPECT_LT(Norm(memory.places.at("target") - world.target->centre), 0.3);  // (odometry: start = world frame)
}

TEST(PlanMemory, ReturnToStartIsQuickerOnTheMapFindGoalMade) {
  const WorldModel world = Scene("worlds/default.sim");
  const auto return_time = [&](bool share) {
    app::RunOptions options;
    options.recipe = kSource + "/tables/find-and-return.yaml";
    options.share_memory = share;
    app::SceneRun run(world, options);
    run.Run();
    const PlanResult& plan = run.Plan()->Result();
    EXPECT_TRUE(plan.succeeded);
    return plan.outcomes.back().end_time - plan.outcomes.back().start_time;
  };
  const double shared = return_time(true), fresh = return_time(false);
  EXPECT_LT(shared, 0.6 * fresh) << shared << " s with the map, " << fresh << " s without";
}

TEST(PlanMemory, AMapSavedIsAMapToStartFrom) {
  const WorldModel world = Scene("worlds/default.sim");
  const std::string dir = std::filesystem::temp_directory_path() / ("mbl_push_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  app::RunOptions options;
  options.map_out = dir + "/warehouse.yaml";
  const app::RunResult first = app::RunScene(world, options);
  ASSERT_EQ(first.status, ModuleStatus::kSucceeded);
  options.map_out.clear();
  options.map_in = dir + "/warehouse.yaml";
  app::SceneRun again(world, options);
  const WorldMemory loaded = again.Memory();
  ASSERT_FALSE(loaded.grid.empty());
  const auto occupied = std::count(loaded.grid.cells.begin(), loaded.grid.cells.end(), OccupancyGrid::kOccupied);
  EXPECT_GT(occupied, 100);  // the walls it saw
  EXPECT_EQ(again.Run().status, ModuleStatus::kSucceeded);
}

// What recordings cannot hold yet is refused before a file is made: a plan of two tables (`why`
// reads one), a run from a loaded map (a replay starts from nothing).
TEST(PlanMemory, WhatCannotBeReplayedIsNotRecorded) {
  const std::string dir = std::filesystem::temp_directory_path() / ("mbl_push_rec_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto refusal = [&](const app::RunOptions& options, const std::string& scene) {
    app::SceneArgs args;
    args.scene = kSource + "/" + scene;
    const WorldModel world = app::LoadScene(args);
    try {
      app::SceneRun run(world, options);
      app::RecordRun(run, dir + "/x.mcap", args, world, options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("recorded");
  };
  app::RunOptions plan;
  plan.recipe = kSource + "/tables/find-box-and-push.yaml";
  EXPECT_NE(refusal(plan, "worlds/push/room-open.sim").find("two vocabularies (push, navigation)"), std::string::npos)
      << refusal(plan, "worlds/push/room-open.sim");
  app::RunOptions saved;
  saved.map_out = dir + "/m.yaml";
  app::RunScene(Scene("worlds/default.sim"), saved);
  app::RunOptions loaded;
  loaded.map_in = dir + "/m.yaml";
  EXPECT_NE(refusal(loaded, "worlds/default.sim").find("--map-in is not recorded yet"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.mcap"));
}

// A2 is written as a user would write it: against the installed SDK's headers only.
TEST(PushSdk, UsesOnlyThePublicHeaders) {
  const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/src/push")) {
    if (!entry.is_regular_file()) continue;
    const std::string ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".cc") continue;
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      const std::string header = m[1];
      const bool ok =
          header.starts_with("mbl/") || header.starts_with("push/") || header.find('.') == std::string::npos;
      EXPECT_TRUE(ok) << entry.path().filename() << " includes " << header << ": not the SDK's";
    }
  }
  EXPECT_GE(files, 4);
}

}  // namespace
}  // namespace mbl::push
