#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/example_vocabulary.h"
#include "core/rule.h"
#include "test_vocabulary.h"

namespace mbl {
namespace {

using testing::TestVocabulary;

RuleTable Parse(std::string_view text) { return RuleTable::Parse(text, "t.mbt", TestVocabulary()); }

// The first error message of parsing `text`, with its location.
std::string ErrorOf(std::string_view text) {
  try {
    Parse(text);
  } catch (const TableError& e) {
    return FormatLocated(e.diagnostics().front().where, e.diagnostics().front().message);
  }
  return "no error";
}

TEST(RuleTable, ParsesAllParts) {
  const RuleTable t = Parse("GO 50 =X:130@10,50@30 A !B ; face the area of interest\n");
  ASSERT_EQ(t.size(), 1);
  const Rule& r = t.rule(0);
  EXPECT_EQ(r.action, "GO");
  EXPECT_EQ(r.level, 50);
  EXPECT_TRUE(r.weight.is_function());
  EXPECT_EQ(r.weight.scalar, "X");
  EXPECT_EQ(r.weight.points, (std::vector<WeightPoint>{{130, 10}, {50, 30}}));
  EXPECT_EQ(r.support, (std::vector<SupportTerm>{{"A", true}, {"B", false}}));
  EXPECT_EQ(r.comment, "face the area of interest");
}

TEST(RuleTable, RoundTripIsExact) {
  const std::vector<std::string> texts = {
      "",
      "\n",
      "GO 1 1",
      "GO 1 1\n",
      "# only a comment\n",
      "  # indented comment\n\n\n",
      "GO   50    2.50   A   ;   spaced out   \n",
      "GO 50 2.5 A;no space before the comment\n",
      "LEFT -3 0 ; negative level, zero weight\n",
      "RIGHT +7 1e3 C D E F\n",
      "\tGO 1 =Y:1@-5,2@0.5,0@1e2\r\n# crlf survives\r\n",
      "GO 1 1 ; comment with ; semicolons ; inside\n",
      "# header\n\nGO 1 1 A\n\n# middle\nLEFT 2 3 !A\nRIGHT 2 3 !A B\n# trailer",
      "- 0 1 ; continue\n",
  };
  for (const std::string& text : texts) {
    EXPECT_EQ(Parse(text).Save(), text) << "text: " << text;
  }
}

TEST(RuleTable, CommentAfterSemicolonSeparatesTokens) {
  const RuleTable t = Parse("GO 3 10.0; Comment\n");
  EXPECT_EQ(t.rule(0).weight.constant, 10.0);
  EXPECT_EQ(t.rule(0).comment, "Comment");
}

TEST(RuleTable, ErrorMessagesNameFileLineColumnAndExpectation) {
  EXPECT_EQ(ErrorOf("GO 1\n"), "t.mbt:1:5: expected ACTION LEVEL WEIGHT [SUPPORT...] [; comment], got 2 fields");
  EXPECT_EQ(ErrorOf("# c\nJUMP 1 1\n"), "t.mbt:2:1: unknown action 'JUMP' (see `mbl actions`)");
  EXPECT_EQ(ErrorOf("GO high 1\n"), "t.mbt:1:4: expected an integer level, got 'high'");
  EXPECT_EQ(ErrorOf("GO 1.5 1\n"), "t.mbt:1:4: expected an integer level, got '1.5'");
  EXPECT_EQ(ErrorOf("GO 1 -2\n"), "t.mbt:1:6: expected a weight (a number 0..1000000, or =SCALAR:w@v,...), got '-2'");
  EXPECT_EQ(ErrorOf("GO 1 2x\n"), "t.mbt:1:6: expected a weight (a number 0..1000000, or =SCALAR:w@v,...), got '2x'");
  EXPECT_EQ(ErrorOf("GO 1 nan\n"), "t.mbt:1:6: expected a weight (a number 0..1000000, or =SCALAR:w@v,...), got 'nan'");
  EXPECT_EQ(ErrorOf("GO 1 inf\n"), "t.mbt:1:6: expected a weight (a number 0..1000000, or =SCALAR:w@v,...), got 'inf'");
  EXPECT_EQ(ErrorOf("GO 1 =X\n"), "t.mbt:1:6: expected ':' after the scalar monitor in weight function '=X'");
  EXPECT_EQ(ErrorOf("GO 1 =:1@2\n"), "t.mbt:1:7: expected a scalar monitor name after '='");
  EXPECT_EQ(ErrorOf("GO 1 =Q:1@2\n"), "t.mbt:1:7: unknown monitor 'Q' (see `mbl monitors`)");
  EXPECT_EQ(ErrorOf("GO 1 =A:1@2\n"), "t.mbt:1:7: 'A' is a boolean monitor; a weight function needs a scalar monitor");
  EXPECT_EQ(ErrorOf("GO 1 =X:\n"), "t.mbt:1:9: expected w@v points after ':'");
  EXPECT_EQ(ErrorOf("GO 1 =X:1@2,3\n"), "t.mbt:1:13: expected a point w@v (two numbers), got '3'");
  EXPECT_EQ(ErrorOf("GO 1 =X:1@2,\n"), "t.mbt:1:13: expected a point w@v (two numbers), got ''");
  EXPECT_EQ(ErrorOf("GO 1 =X:a@2\n"), "t.mbt:1:9: expected a point w@v (two numbers), got 'a@2'");
  EXPECT_EQ(ErrorOf("GO 1 =X:-1@2\n"), "t.mbt:1:9: expected a weight 0..1000000 in point '-1@2'");
  // Weights are bounded, so a table's total weight cannot overflow to infinity (where every
  // rule would show probability 0 and the first would win every draw).
  EXPECT_EQ(ErrorOf("GO 1 1e308\n"),
            "t.mbt:1:6: expected a weight (a number 0..1000000, or =SCALAR:w@v,...), got '1e308'");
  EXPECT_EQ(ErrorOf("GO 1 1000000.5\n"),
            "t.mbt:1:6: expected a weight (a number 0..1000000, or =SCALAR:w@v,...), got '1000000.5'");
  EXPECT_EQ(ErrorOf("GO 1 =X:1e7@2\n"), "t.mbt:1:9: expected a weight 0..1000000 in point '1e7@2'");
  EXPECT_EQ(ErrorOf("GO 1 1000000\n"), "no error");
  EXPECT_EQ(ErrorOf("GO 1 =X:1@2,2@2\n"), "t.mbt:1:13: expected values strictly increasing: 2 after 2");
  EXPECT_EQ(ErrorOf("GO 1 =X:1@2,2@1\n"), "t.mbt:1:13: expected values strictly increasing: 1 after 2");
  EXPECT_EQ(ErrorOf("GO 1 1 NOPE\n"), "t.mbt:1:8: unknown monitor 'NOPE' (see `mbl monitors`)");
  EXPECT_EQ(ErrorOf("GO 1 1 !NOPE\n"), "t.mbt:1:9: unknown monitor 'NOPE' (see `mbl monitors`)");
  EXPECT_EQ(ErrorOf("GO 1 1 X\n"), "t.mbt:1:8: 'X' is a scalar monitor; a support needs boolean monitors");
  EXPECT_EQ(ErrorOf("GO 1 1 !\n"), "t.mbt:1:9: expected a monitor name after '!'");
  EXPECT_EQ(ErrorOf("GO 1 1 A !A\n"), "t.mbt:1:11: monitor 'A' appears twice in the support");
  EXPECT_EQ(ErrorOf(std::string_view("GO 1 1 A\nGO 1 1 B\0\n", 19)),
            "t.mbt:2:9: unexpected NUL byte; a table is a text file");
}

TEST(RuleTable, AllErrorsAreReported) {
  try {
    Parse("JUMP 1 1\nGO x 1\nGO 1 1\nGO 1 1 Q R\n");
    FAIL();
  } catch (const TableError& e) {
    ASSERT_EQ(e.diagnostics().size(), 4u);
    EXPECT_EQ(e.diagnostics()[0].where.line, 1);
    EXPECT_EQ(e.diagnostics()[1].where.line, 2);
    EXPECT_EQ(e.diagnostics()[2].where.column, 8);
    EXPECT_EQ(e.diagnostics()[3].where.column, 10);
    EXPECT_NE(std::string(e.what()).find("t.mbt:4:10: unknown monitor 'R'"), std::string::npos);
  }
}

TEST(RuleTable, WeightFunctionInterpolatesAndClamps) {
  const Weight w = Parse("GO 1 =X:130@10,50@30,20@60,10@100\n").rule(0).weight;
  EXPECT_DOUBLE_EQ(w.At(-100), 130);  // constant before the first point
  EXPECT_DOUBLE_EQ(w.At(10), 130);
  EXPECT_DOUBLE_EQ(w.At(20), 90);  // halfway between 130@10 and 50@30
  EXPECT_DOUBLE_EQ(w.At(30), 50);
  EXPECT_DOUBLE_EQ(w.At(45), 35);
  EXPECT_DOUBLE_EQ(w.At(80), 15);
  EXPECT_DOUBLE_EQ(w.At(100), 10);
  EXPECT_DOUBLE_EQ(w.At(1e9), 10);  // constant after the last point
  EXPECT_DOUBLE_EQ(w.At(std::nan("")), 0);
  const Weight single = Parse("GO 1 =X:7@3\n").rule(0).weight;
  EXPECT_DOUBLE_EQ(single.At(-1), 7);
  EXPECT_DOUBLE_EQ(single.At(99), 7);
}

TEST(RuleTable, FormatNumberRoundTrips) {
  for (double v : {0.0, 1.0, 10.0, 0.1, 2.5, 1e-7, 123456789.125, 1.0 / 3.0}) {
    EXPECT_EQ(std::stod(FormatNumber(v)), v);
  }
  EXPECT_EQ(FormatNumber(10.0), "10");
  EXPECT_EQ(FormatNumber(0.25), "0.25");
}

TEST(RuleTable, LiveEditsSurviveSave) {
  RuleTable t = Parse("# header\nGO 1 1 A ; first\n# between\nLEFT 2 3 !B  ;  second\n");
  // Console syntax: ~ACTION LEVEL WEIGHT; comment, support from the selected monitors.
  const Rule added =
      RuleTable::ParseCommand("~RIGHT 5 =X:1@0,4@10; new rule", {{"C", true}, {"D", false}}, TestVocabulary());
  EXPECT_EQ(t.Add(added), 2);
  t.SetLevelAndWeight(0, 9, Weight{0.5, "", {}});
  EXPECT_EQ(t.Move(1, -1), 1);  // LEFT moves above the "# between" comment: still rule 1
  EXPECT_EQ(t.Move(1, -1), 0);  // and then above GO
  EXPECT_EQ(t.Move(0, -1), 0);  // past the header comment: still the first rule
  EXPECT_EQ(t.Move(0, -1), 0);  // already on the first line: stays
  EXPECT_EQ(t.Save(),
            "LEFT 2 3 !B  ;  second\n# header\nGO 9 0.5 A ; first\n# between\nRIGHT 5 =X:1@0,4@10 C !D ; new rule\n");
  const RuleTable reloaded = Parse(t.Save());
  EXPECT_EQ(reloaded.Save(), t.Save());
  EXPECT_EQ(reloaded.rule(2), added);
  t.Remove(0);
  EXPECT_EQ(t.size(), 2);
  EXPECT_EQ(t.rule(0).action, "GO");
}

TEST(RuleTable, InvalidEditsAreRejectedWithoutChange) {
  RuleTable t = Parse("GO 1 1 A\n");
  const std::string before = t.Save();
  EXPECT_THROW(t.SetLevelAndWeight(0, 1, Weight{-1, "", {}}), TableError);
  EXPECT_THROW(t.SetLevelAndWeight(0, 1, Weight{0, "A", {{1, 1}}}), TableError);
  EXPECT_THROW(t.SetLevelAndWeight(0, 1, Weight{0, "X", {{1, 2}, {1, 1}}}), TableError);
  Rule bad{"NOPE", 1, {}, {}, ""};
  EXPECT_THROW(t.Add(bad), TableError);
  Rule multiline{"GO", 1, {}, {}, "two\nlines"};
  EXPECT_THROW(t.Add(multiline), TableError);
  EXPECT_THROW(RuleTable::ParseCommand("~GO 1 1 A; support belongs to the selection", {}, TestVocabulary()),
               TableError);
  EXPECT_THROW(RuleTable::ParseCommand("~GO 1", {}, TestVocabulary()), TableError);
  EXPECT_EQ(t.Save(), before);
}

TEST(RuleTable, CommandErrorsPointIntoTheCommand) {
  try {
    RuleTable::ParseCommand("~GO one 1; c", {}, TestVocabulary());
    FAIL();
  } catch (const TableError& e) {
    EXPECT_STREQ(e.what(), "<command>:1:5: expected an integer level, got 'one'");
  }
}

TEST(RuleTable, SaveToFileAndLoad) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-save_test.mbt";
  RuleTable t = Parse("# t\nGO 1 1\n");
  t.Add({"LEFT", 2, {}, {{"A", true}}, "added"});
  t.SaveTo(path);
  const RuleTable back = RuleTable::Load(path, TestVocabulary());
  EXPECT_EQ(back.Save(), t.Save());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::filesystem::remove(path);
  try {
    RuleTable::Load("/nonexistent/x.mbt", TestVocabulary());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/x.mbt: cannot open rule table");
  }
}

TEST(RuleTable, ShippedExampleTableIsValid) {
  const RuleTable t = RuleTable::Load(MBL_SOURCE_DIR "/tables/example.mbt", ExampleVocabulary());
  EXPECT_GE(t.size(), 8);
  std::ifstream in(MBL_SOURCE_DIR "/tables/example.mbt", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(t.Save(), text);
}

}  // namespace
}  // namespace mbl
