// The commands the README and docs/ show are the commands `mbl` has: every `mbl CMD ... --option`
// they write names a command and options that `mbl CMD --help` lists (`mbl perceive --scan`
// was shown for months while the flag was --turn-scan).
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "run_mbl.h"

namespace {

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::vector<std::filesystem::path> Docs() {
  std::vector<std::filesystem::path> files = {std::filesystem::path(MBL_SOURCE_DIR) / "README.md"};
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(MBL_SOURCE_DIR) / "docs")) {
    if (entry.path().extension() == ".md") files.push_back(entry.path());
  }
  return files;
}

// The options a command's help lists, and its subcommands.
struct Help {
  std::set<std::string> options;
  std::set<std::string> subcommands;
  bool exists = false;
};

const Help& HelpOf(const std::string& command) {
  static std::map<std::string, Help> cache;
  auto [it, fresh] = cache.try_emplace(command);
  if (!fresh) return it->second;
  const mbl::test::MblResult r = mbl::test::RunMbl(command + " --help");
  Help& h = it->second;
  h.exists = r.code == 0;
  std::istringstream lines(r.out);
  bool in_subcommands = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("Subcommands:", 0) == 0) in_subcommands = true;
    std::smatch m;
    if (in_subcommands && std::regex_match(line, m, std::regex(R"(  ([a-z][a-z-]*)\s.*)"))) h.subcommands.insert(m[1]);
    static const std::regex option(R"((?:^|[ ,])(--?[a-zA-Z][a-z0-9-]*))");
    for (std::sregex_iterator o(line.begin(), line.end(), option), end; o != end; ++o) {
      h.options.insert((*o)[1]);
    }
  }
  return h;
}

TEST(Docs, EveryMblCommandShownExistsWithTheOptionsShown) {
  // `mbl WORD [WORD] ...` up to the end of the inline code, table cell or line.
  const std::regex command(
      R"((?:^|[`\s(])(?:build/release/src/app/)?mbl ([a-z][a-z-]*)((?: [a-z][a-z-]*)?)([^`|\n&;#]*))");
  int checked = 0;
  for (const auto& file : Docs()) {
    const std::string text = ReadAll(file);
    for (std::sregex_iterator it(text.begin(), text.end(), command), end; it != end; ++it) {
      const std::string first = (*it)[1];
      std::string second = (*it)[2];
      if (!second.empty()) second = second.substr(1);
      std::string rest = (*it)[3];
      const Help& top = HelpOf(first);
      ASSERT_TRUE(top.exists) << file.filename() << ": `mbl " << first << "` is not a command";
      std::string name = first;
      if (!second.empty() && top.subcommands.count(second)) {
        name += " " + second;
      } else {
        rest = (second.empty() ? "" : " " + second) + rest;
      }
      const Help& help = HelpOf(name);
      static const std::regex option(R"((?:^|[\s\[(|])(--[a-z][a-z0-9-]*))");
      for (std::sregex_iterator o(rest.begin(), rest.end(), option), oend; o != oend; ++o) {
        EXPECT_TRUE(help.options.count((*o)[1])) << file.filename() << ": `mbl " << name << "` has no option "
                                                 << (*o)[1] << " (in: mbl " << name << rest << ")";
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 40);  // the pattern finds what it is meant to
}

// The README's tour, run as a user runs it, line by line, in an empty directory: each command
// exits 0 (the consoles, which serve until stopped, for a second each on a free port).
TEST(Docs, TheReadmeTourRuns) {
  const std::string readme = ReadAll(std::filesystem::path(MBL_SOURCE_DIR) / "README.md");
  const size_t tour = readme.find("## A five-minute tour");
  ASSERT_NE(tour, std::string::npos);
  const size_t open = readme.find("```sh\n", tour);
  const size_t close = readme.find("```", open + 6);
  ASSERT_TRUE(open != std::string::npos && close != std::string::npos);
  std::istringstream lines(readme.substr(open + 6, close - open - 6));
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("tour-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  int run = 0;
  for (std::string line; std::getline(lines, line);) {
    line = line.substr(0, line.find('#'));
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (line.empty()) continue;
    ASSERT_EQ(line.rfind("mbl ", 0), 0u) << line;
    std::string args = line.substr(4);
    if (args.rfind("console", 0) == 0) args += " --port 0 --exit-after 1";
    const std::string command = "cd " + dir.string() + " && " + mbl::test::MblPath() + " " + args + " > out.txt 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << line << ":\n" << ReadAll(dir / "out.txt");
    ++run;
  }
  EXPECT_GE(run, 7);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "run.svg"));
  std::filesystem::remove_all(dir);
}

}  // namespace
