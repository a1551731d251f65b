#include "sim/world_info.h"

#include "sim/world_svg.h"

#include <gtest/gtest.h>

#include "sim/test/test_util.h"

namespace mbl {
namespace {
using namespace mbl::test;

TEST(WorldInfo, JsonOfMaze1) {
  SceneOptions options;
  options.goal = Vec2{1.26, 0.9};
  const WorldModel w = LoadScene(EyeSim("maze1.maz"), options);
  const nlohmann::json j = WorldToJson(w);
  EXPECT_EQ(j["name"], "maze1");
  EXPECT_EQ(j["total_wall_length_m"], 12.96);  // 36 cells of 0.36 m, rounded to the nanometre
  EXPECT_EQ(j["wall_count"], w.walls.size());
  EXPECT_EQ(j["start"]["x"], 0.18);
  EXPECT_EQ(j["start"]["heading_deg"], 90.0);
  EXPECT_EQ(j["goals"][0]["x"], 1.26);
  EXPECT_EQ(j["objects"][0]["kind"], "can");
  EXPECT_EQ(j["robot"]["name"], "S4Y");
  EXPECT_EQ(j["robot"]["camera"]["width_px"], 160);
  EXPECT_EQ(j["robot"]["psds"].size(), 3u);
  EXPECT_EQ(j["bounding_box"]["min_x"], -0.005);  // half the 10 mm wall thickness
  EXPECT_EQ(j["bounding_box"]["max_y"], 1.805);
  EXPECT_EQ(j["walls"][0]["a"], nlohmann::json({0.0, 0.0}));
  EXPECT_TRUE(j["warnings"].empty());
}

TEST(WorldInfo, WarningsInJson) {
  const nlohmann::json j = WorldToJson(LoadScene(EyeSim("japan-1982.maz")));
  ASSERT_EQ(j["warnings"].size(), 9u);
  EXPECT_EQ(j["warnings"][0]["line"], 3);
  EXPECT_EQ(j["warnings"][0]["column"], 19);
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

TEST(WorldSvg, DrawsEveryWallObjectGoalAndTheStart) {
  const WorldModel w = LoadScene("");
  SvgOptions options;
  options.overlay = "<path id=\"overlay\"/>";
  const std::string svg = WorldToSvg(w, options);
  EXPECT_TRUE(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_TRUE(svg.ends_with("</svg>\n"));
  EXPECT_EQ(Count(svg, "<line"), w.walls.size() + 1);                       // + the heading arrow's shaft
  EXPECT_EQ(Count(svg, "<circle"), w.objects.size() + w.goals.size() + 1);  // + the robot
  EXPECT_EQ(Count(svg, "<polygon"), 1u);
  EXPECT_EQ(Count(svg, "<path id=\"overlay\"/>"), 1u);
  EXPECT_NE(svg.find("width=\"618\""), std::string::npos);  // (2.88 + 0.01 + 0.2) m at 200 px/m
}

}  // namespace
}  // namespace mbl
