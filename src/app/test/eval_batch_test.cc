// `mbl eval` and `mbl learn experiment` as batches: under mpirun the same JSON as on one thread;
// a rank killed mid-run is named, every finished run kept, and --resume completes the table;
// `eval compare` and `--report`. Runs mbl under Open MPI's mpirun (registered when it is found).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "run_mbl.h"

namespace {

using Result = mbl::test::MblResult;
const std::string kSrc = MBL_SOURCE_DIR;
// Root may run mpirun here (CI runs as root); leak checking off for Open MPI's own allocations.
const std::string kMpirun =
    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
    "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 mpirun --oversubscribe -n ";

Result Shell(const std::string& command, bool with_stderr = true) {
  Result r;
  FILE* pipe = popen((command + (with_stderr ? " 2>&1" : " 2>/dev/null")).c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, pipe)) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

Result Mpi(int ranks, const std::string& args, bool with_stderr = true) {
  return Shell(kMpirun + std::to_string(ranks) + " " + mbl::test::MblPath() + " " + args, with_stderr);
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Three small scenes of other people's (EyeSim's maze files) and ours, a short time limit.
const std::string kScenes = kSrc + "/worlds/eval/square1.sim " + kSrc + "/worlds/eval/rect4.sim " + kSrc +
                            "/worlds/eval/maze1.sim --time-limit 120";

TEST(EvalBatch, MpiRanksGiveTheSameJsonAsOneThread) {
  const Result one = mbl::test::RunMbl("eval " + kScenes + " --seeds 3 --json", false);
  ASSERT_EQ(one.code, 0) << one.out;
  const Result three = Mpi(3, "eval " + kScenes + " --seeds 3 --json", false);
  ASSERT_EQ(three.code, 0) << three.out;
  EXPECT_EQ(three.out, one.out);
  // Two threads on each of two ranks: the same again.
  const Result threads = Mpi(2, "eval " + kScenes + " --seeds 3 --jobs 2 --json", false);
  ASSERT_EQ(threads.code, 0) << threads.out;
  EXPECT_EQ(threads.out, one.out);
  EXPECT_EQ(nlohmann::json::parse(one.out)["overall"]["runs"], 9);
}

// How many records of each kind the log has, and a rank other than 0's unfinished job's pid.
struct LogState {
  int results = 0;
  int unfinished_pid = 0;
};
LogState Inspect(const std::string& path) {
  LogState s;
  std::istringstream lines(Read(path));
  std::map<size_t, int> running;  // job -> pid, rank > 0
  for (std::string line; std::getline(lines, line);) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("job")) continue;
    const size_t job = j["job"];
    if (j.contains("result")) {
      ++s.results;
      running.erase(job);
    } else if (j["started"]["rank"] != 0) {
      running[job] = j["started"]["pid"];
    }
  }
  if (!running.empty()) s.unfinished_pid = running.begin()->second;
  return s;
}

TEST(EvalBatch, AKilledRankIsNamedAndResumeCompletesTheTable) {
  // Runs long enough (maze2's take about a second) that a rank is still at work at the kill.
  const std::string args = "eval " + kSrc + "/worlds/eval/maze2.sim " + kScenes + " --seeds 4";
  const Result reference = mbl::test::RunMbl(args + " --json", false);
  ASSERT_EQ(reference.code, 0) << reference.out;
  const std::string log = mbl::test::TempPath("killed.jsonl");
  Result killed;
  std::thread batch([&] { killed = Mpi(3, args + " --results " + log); });
  // Kill a worker rank while it runs a job, once the first results are in.
  int pid = 0;
  for (int i = 0; i < 2000 && !pid; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const LogState s = Inspect(log);
    if (s.results >= 2 && s.unfinished_pid) pid = s.unfinished_pid;
  }
  ASSERT_NE(pid, 0) << "no worker rank ran a job";
  ::kill(pid, SIGKILL);
  batch.join();
  EXPECT_NE(killed.code, 0) << killed.out;
  // Rank 0 names what was lost when mpirun's SIGTERM reaches it after the kill (mpirun may drop
  // a dying rank's last output: the log, below, is what keeps it).
  if (killed.out.find("error: interrupted") != std::string::npos) {
    EXPECT_NE(killed.out.find("lost (handed out, not finished):"), std::string::npos) << killed.out;
    EXPECT_NE(killed.out.find("pid " + std::to_string(pid) + ")"), std::string::npos) << killed.out;
    EXPECT_NE(killed.out.find("--resume " + log), std::string::npos) << killed.out;
  }
  const int kept = Inspect(log).results;
  EXPECT_GE(kept, 2);
  EXPECT_LT(kept, 16);
  // Resumed on one machine: it says what it found, runs the rest, and the table is the whole one.
  const Result resumed =
      Shell("{ " + mbl::test::MblPath() + " " + args + " --json --resume " + log + " 2>" + log + ".err; }", false);
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_EQ(resumed.out, reference.out);
  const std::string said = Read(log + ".err");
  std::filesystem::remove(log + ".err");
  EXPECT_NE(said.find("resuming " + log + ": " + std::to_string(kept) + " of 16 runs done"), std::string::npos) << said;
  EXPECT_NE(said.find("lost when it stopped"), std::string::npos) << said;
  EXPECT_NE(said.find(", pid " + std::to_string(pid) + ")"), std::string::npos) << said;
  EXPECT_EQ(Inspect(log).results, 16);
  // Resumed again: nothing left to run, the same table.
  const Result again = Mpi(2, args + " --json --resume " + log, false);
  EXPECT_EQ(again.out, reference.out);
}

TEST(EvalBatch, LearnExperimentUnderMpiIsTheSame) {
  const std::string a = mbl::test::TempPath("exp-one"), b = mbl::test::TempPath("exp-mpi");
  const std::string args = "learn experiment --seeds 2 --steps 1500 --eval-every 250 --demo-seconds 20 --json -o ";
  const Result one = mbl::test::RunMbl(args + a, false);
  ASSERT_EQ(one.code, 0) << one.out;
  const Result mpi = Mpi(3, args + b, false);
  ASSERT_EQ(mpi.code, 0) << mpi.out;
  nlohmann::json ja = nlohmann::json::parse(one.out), jb = nlohmann::json::parse(mpi.out);
  ja.erase("wall_s");
  jb.erase("wall_s");
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(Read(a + "/curves.csv"), Read(b + "/curves.csv"));
  // The results log is never overwritten: a second run says how to continue instead.
  const Result twice = mbl::test::RunMbl(args + a);
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.out.find("runs.jsonl: exists"), std::string::npos) << twice.out;
  const Result resumed = mbl::test::RunMbl(args + a + " --resume", false);
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  nlohmann::json jr = nlohmann::json::parse(resumed.out);
  jr.erase("wall_s");
  EXPECT_EQ(jr, ja);
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

}  // namespace
