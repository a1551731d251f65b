#include "app/report.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "mbl_commit.h"  // generated at every build (cmake/commit.cmake)

extern char** environ;

namespace mbl::app {
namespace {
std::string& StoredCommandLine() {
  static std::string line = "mbl";
  return line;
}

// `arg` as a POSIX shell reads it back.
std::string ShellQuote(const std::string& arg) {
  if (!arg.empty() &&
      arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@%") ==
          std::string::npos)
    return arg;
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json JsonNumber(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json GivenOptions(const CLI::App& cmd, const std::set<std::string>& except) {
  nlohmann::json given = nlohmann::json::object();
  for (const CLI::Option* option : cmd.get_options()) {
    if (option->count() == 0 || except.contains(option->get_name())) continue;
    given[option->get_name()] = option->results();
  }
  return given;
}

const std::string& CommandLine() { return StoredCommandLine(); }

void SetCommandLine(int argc, char** argv) {
  std::string line = "mbl";
  for (int i = 1; i < argc; ++i) line += " " + ShellQuote(argv[i]);
  StoredCommandLine() = line;
}

const char* BuildCommit() { return MBL_COMMIT; }

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &utc);
  return buf;
}

bool Gnuplot(const std::string& dir, const std::string& script) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, 2, "gnuplot.log", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  std::string program = "gnuplot", name = script;
  char* argv[] = {program.data(), name.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  const bool ok = spawned == 0 && waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok) {
    std::cerr << "warning: gnuplot "
              << (spawned ? "is missing (scripts/install-deps.sh installs gnuplot-nox)" : "failed")
              << ": the plot's data and " << script << " are in " << dir << " (gnuplot.log says why)\n";
  }
  return ok;
}

std::string GnuplotString(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace mbl::app
