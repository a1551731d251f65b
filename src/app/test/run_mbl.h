#pragma once
// Running the built `mbl` binary from end-to-end tests: exit code and output, and temporary
// files named per process (ctest runs each test as its own process, two at a time).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace mbl::test {

struct MblResult {
  int code = -1;
  std::string out;  // stdout, and stderr too unless it was discarded
};

inline const std::string& MblPath() {
  static const std::string path = std::string(MBL_BINARY_DIR) + "/src/app/mbl";
  return path;
}

/// Runs `mbl ARGS`; `with_stderr` false discards stderr (for output parsed as JSON).
inline MblResult RunMbl(const std::string& args, bool with_stderr = true) {
  const std::string command = MblPath() + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  MblResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) r.out.append(buf.data(), n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// A temporary file path unique to this test process, removed when the process exits (a test
/// that fails keeps nothing either: run it by hand to look at its files).
inline std::string TempPath(const std::string& name) {
  struct Registry {
    std::vector<std::string> paths;
    ~Registry() {
      for (const std::string& p : paths) std::remove(p.c_str());
    }
  };
  static Registry registry;
  std::string path = ::testing::TempDir() + "/" + std::to_string(getpid()) + "-" + name;
  registry.paths.push_back(path);
  return path;
}

}  // namespace mbl::test
