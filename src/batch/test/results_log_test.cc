#include "batch/results_log.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace mbl::batch {
namespace {

std::string TempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("mbl-log-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::filesystem::remove(path);
  return path.string();
}

nlohmann::json Header() { return {{"batch", "test"}, {"jobs", 3}, {"config", {{"--seeds", {"3"}}}}}; }
nlohmann::json Key(size_t job) { return {{"seed", job + 1}}; }

std::string Read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(ResultsLog, KeepsFinishedAndNamesLostJobs) {
  const std::string path = TempPath("a.jsonl");
  {
    ResultsLog log = ResultsLog::Create(path, Header());
    log.Started(0, Key(0), 0, 11);
    log.Started(1, Key(1), 1, 12);
    log.Finished(0, Key(0), {{"x", 0.1}}, 0, 0.5);
  }
  const LogContents c = ReadResultsLog(path);
  EXPECT_EQ(c.header["jobs"], 3);
  ASSERT_EQ(c.done.size(), 1u);
  EXPECT_EQ(c.done.at(0).result["x"], 0.1);
  EXPECT_EQ(c.done.at(0).rank, 0);
  ASSERT_EQ(c.lost.size(), 1u);
  EXPECT_EQ(c.lost.at(1).rank, 1);
  EXPECT_EQ(c.lost.at(1).pid, 12);
}

TEST(ResultsLog, NeverOverwrites) {
  const std::string path = TempPath("b.jsonl");
  (void)ResultsLog::Create(path, Header());
  EXPECT_THROW((void)ResultsLog::Create(path, Header()), InputError);
}

TEST(ResultsLog, ResumeCutsATornLineAndAppends) {
  const std::string path = TempPath("c.jsonl");
  {
    ResultsLog log = ResultsLog::Create(path, Header());
    log.Finished(2, Key(2), {{"x", 2}}, 0, 1);
  }
  std::ofstream(path, std::ios::app) << R"({"job":0,"key":{"seed":1},"res)";  // killed while writing
  {
    ResultsLog log = ResultsLog::Resume(path, Header(), Key);
    EXPECT_EQ(log.Prior().done.size(), 1u);
    log.Finished(0, Key(0), {{"x", 0}}, 0, 1);
  }
  const LogContents c = ReadResultsLog(path);
  EXPECT_EQ(c.done.size(), 2u);
  EXPECT_EQ(Read(path).find("\"res{"), std::string::npos);
}

TEST(ResultsLog, ResumeRefusesAnotherBatch) {
  const std::string path = TempPath("d.jsonl");
  {
    ResultsLog log = ResultsLog::Create(path, Header());
    log.Finished(0, Key(0), {}, 0, 1);
  }
  nlohmann::json other = Header();
  other["config"]["--seeds"] = {"5"};
  try {
    (void)ResultsLog::Resume(path, other, Key);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("config.--seeds"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)ResultsLog::Resume(path, Header(),
                                        [](size_t) {
                                          return nlohmann::json{{"seed", 9}};
                                        }),
               InputError);
}

TEST(ResultsLog, BadLinesNameTheLine) {
  const std::string path = TempPath("e.jsonl");
  std::ofstream(path) << R"({"mbl_results":1,"batch":"test","jobs":3})"
                      << "\n"
                      << R"({"job":0,"key":{},"result":{},"rank":0,"wall_s":1})"
                      << "\n"
                      << "not json\n";
  try {
    (void)ReadResultsLog(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);
  }
  std::ofstream(path) << R"({"mbl_results":1,"batch":"test","jobs":3})"
                      << "\n"
                      << R"({"job":7,"key":{},"result":{},"rank":0,"wall_s":1})"
                      << "\n";
  EXPECT_THROW((void)ReadResultsLog(path), InputError);  // job 7 of 3
  std::ofstream(path) << "";
  EXPECT_THROW((void)ReadResultsLog(path), InputError);
}

}  // namespace
}  // namespace mbl::batch
