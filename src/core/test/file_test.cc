// ReadInputFile and FindInvalidUtf8: every text file MBL reads is a regular file of bounded size
// in valid UTF-8, and a file that is not gets an error naming it (and the line and column of a
// bad byte), never a hang, an exhausted memory or an empty table.
#include "core/file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

namespace mbl {
namespace {

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/" + std::to_string(getpid()) + "-" + name; }

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FindInvalidUtf8, AcceptsUtf8AndNamesTheFirstBadByte) {
  EXPECT_FALSE(FindInvalidUtf8("plain ascii\nline 2"));
  EXPECT_FALSE(FindInvalidUtf8("Br\xc3\xa4unl \xe2\x86\x92 \xf0\x9f\xa4\x96"));  // ä, an arrow, a robot emoji
  const auto at = FindInvalidUtf8("ok\nab\xff");
  ASSERT_TRUE(at);
  EXPECT_EQ(at->line, 2);
  EXPECT_EQ(at->column, 3);
  // Latin-1 text (a lone continuation byte), overlong forms, surrogates, beyond U+10FFFF, cut off.
  for (const char* bad :
       {"Br\xe4unl", "\xc0\xaf", "\xe0\x80\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xe2\x86", "\x80"}) {
    EXPECT_TRUE(FindInvalidUtf8(bad)) << bad;
  }
  // A multi-byte character counts as one column.
  const auto after = FindInvalidUtf8("\xc3\xa4\xc3\xa4\xff");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->column, 3);
}

TEST(EscapeInvalidUtf8, KeepsUtf8AndEscapesTheRest) {
  EXPECT_EQ(EscapeInvalidUtf8("W\xc3\xa4nde"), "W\xc3\xa4nde");
  EXPECT_EQ(EscapeInvalidUtf8("unexpected character '\xda' ignored"), "unexpected character '\\xda' ignored");
  EXPECT_EQ(EscapeInvalidUtf8("\xff\xfe"), "\\xff\\xfe");
  EXPECT_EQ(EscapeInvalidUtf8("cut \xe2\x86"), "cut \\xe2\\x86");
  EXPECT_FALSE(
      FindInvalidUtf8(EscapeInvalidUtf8("a\x80"
                                        "b\xc0\xaf"
                                        "c\xed\xa0\x80")));
}

TEST(ReadInputFile, ReadsARegularFile) {
  const std::string path = Temp("input.mbt");
  std::ofstream(path) << "- 10 1 ; w\xc3\xa4it\n";
  EXPECT_EQ(ReadInputFile(path, "rule table"), "- 10 1 ; w\xc3\xa4it\n");
  std::filesystem::remove(path);
}

TEST(ReadInputFile, RefusesWhatIsNotARegularUtf8FileOfBoundedSize) {
  EXPECT_EQ(ErrorOf([] { ReadInputFile("/nonexistent/x.mbt", "rule table"); }),
            "/nonexistent/x.mbt: cannot open rule table");
  const std::string dir = ::testing::TempDir();
  EXPECT_EQ(ErrorOf([&] { ReadInputFile(dir, "rule table"); }), dir + ": cannot read rule table: it is a directory");
  // A device would be read until memory runs out.
  EXPECT_EQ(ErrorOf([] { ReadInputFile("/dev/zero", "navigation config"); }),
            "/dev/zero: cannot read navigation config: not a regular file");
  const std::string latin1 = Temp("latin1.wld");
  std::ofstream(latin1) << "; by Thomas Br\xe4unl\n0 0 100 0\n";
  EXPECT_EQ(ErrorOf([&] { ReadInputFile(latin1, "file"); }),
            latin1 + ":1:15: invalid UTF-8 in file (the files MBL reads are UTF-8 text)");
  std::filesystem::remove(latin1);
  const std::string big = Temp("big.q");
  {
    std::ofstream out(big, std::ios::binary);
    const std::string block(1 << 20, '0');
    for (size_t i = 0; i <= (kMaxInputFileBytes >> 20); ++i) out << block;
  }
  EXPECT_EQ(ErrorOf([&] { ReadInputFile(big, "Q-table"); }),
            big + ": Q-table is larger than the 64 MiB limit for input files");
  std::filesystem::remove(big);
  // The name itself goes into JSON output.
  EXPECT_EQ(ErrorOf([] { ReadInputFile("/tmp/bad\xff.mbt", "rule table"); }),
            "/tmp/bad\xff.mbt: the name of the rule table is not valid UTF-8");
  // Included from another file: the including place, naming the file.
  EXPECT_EQ(ErrorOf([] {
              ReadInputFile("/nonexistent/m.maz", "file", {"w.sim", 3, 6});
            }),
            "w.sim:3:6: cannot open file '/nonexistent/m.maz'");
}

}  // namespace
}  // namespace mbl
