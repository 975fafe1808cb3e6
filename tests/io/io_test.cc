// The io module: bounded reading, the text checks, the JSON nesting scan,
// one-line messages, and atomic writing under the faults it is for (a
// folder that cannot be written, a file-size limit: EFBIG), each leaving no
// partial file and the old content in place.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "concord/io/atomic_file.h"
#include "concord/io/input_error.h"
#include "concord/io/input_file.h"
#include "concord/io/input_limits.h"
#include "concord/io/one_line.h"
#include "support/checkers.h"

namespace concord::io {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("concord_io_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Nothing but the named files in `dir` (no temporary file left behind).
::testing::AssertionResult OnlyFiles(const fs::path& dir, std::vector<std::string> names) {
  std::vector<std::string> got;
  for (const auto& e : fs::directory_iterator(dir)) got.push_back(e.path().filename().string());
  std::sort(got.begin(), got.end());
  std::sort(names.begin(), names.end());
  if (got == names) return ::testing::AssertionSuccess();
  auto out = ::testing::AssertionFailure() << "files in " << dir << ":";
  for (const auto& g : got) out << " " << g;
  return out;
}

TEST(ReadInputFile, MissingFolderTooLargeAreInputErrorsNamingTheFile) {
  try {
    ReadInputFile("/nonexistent/p.yaml", "problem file");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/nonexistent/p.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot read the problem file '/nonexistent/p.yaml'"), std::string::npos);
  }
  EXPECT_THROW(ReadInputFile(::testing::TempDir(), "problem file"), InputError);
  // A device without end is read only as far as the limit.
  try {
    ReadInputFile("/dev/zero", "problem file");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("kMaxInputFileBytes"), std::string::npos) << e.what();
  }
  const fs::path d = Scratch("read");
  std::ofstream(d / "ok.txt") << "abc";
  EXPECT_EQ(ReadInputFile((d / "ok.txt").string(), "file"), "abc");
}

TEST(CheckText, NulControlBytesAndInvalidUtf8NameTheLineAndColumn) {
  EXPECT_NO_THROW(CheckText("a: 1\n\tb: [1, 2]\r\nc: \"é ∞ 🙂\"\n", "f.yaml"));
  struct Case {
    std::string text, field, what;
  };
  const Case cases[] = {
      {std::string("x: 1\ny: 2.5\0"
                   "5\n",
                   12),
       "f.yaml:2", "column 7: control byte 0x00 (NUL)"},
      {"x: 1\x1b[0m\n", "f.yaml:1", "control byte 0x1B"},
      {"x: 1\n\x7f\n", "f.yaml:2", "control byte 0x7F"},
      {"name: \"\xff\"\n", "f.yaml:1", "byte 0xFF is not UTF-8"},
      {"name: \xc0\xaf\n", "f.yaml:1", "byte 0xC0 is not UTF-8"},      // overlong
      {"name: \xed\xa0\x80\n", "f.yaml:1", "byte 0xED is not UTF-8"},  // a surrogate
      {"name: \xe2\x88\n", "f.yaml:1", "byte 0xE2 is not UTF-8"},      // cut short
  };
  for (const Case& c : cases) {
    try {
      CheckText(c.text, "f.yaml");
      ADD_FAILURE() << c.what;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field);
      EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
    }
  }
}

TEST(ScanJsonNesting, CountsArraysAndObjectsOutsideStrings) {
  EXPECT_EQ(ScanJsonNesting(R"({"a": [[1, 2], {"b": "[[[[{"}]})", 64).depth, 3);
  const std::string deep = "{\n\"a\":\n" + std::string(100, '[') + std::string(100, ']') + "}";
  const NestingScan s = ScanJsonNesting(deep, kMaxNestingDepth);
  EXPECT_EQ(s.depth, 101);
  EXPECT_EQ(s.line_over_limit, 3u);
  EXPECT_EQ(ScanJsonNesting(R"(["\"[[["])", 1).line_over_limit, 0u);  // an escaped quote stays in the string
}

TEST(OneLine, EscapesEveryControlByte) {
  EXPECT_EQ(OneLine("a\nb\rc\td\x01"
                    "e\x7f"),
            "a\\nb\\rc\\td\\x01e\\x7F");
  EXPECT_EQ(OneLine("ε ≤ 1"), "ε ≤ 1");
}

TEST(WriteFileAtomically, ReplacesWholeAndLeavesNoTemporaryFile) {
  const fs::path d = Scratch("atomic");
  WriteFileAtomically(d / "a.json", "first");
  WriteFileAtomically(d / "a.json", "second, longer");
  EXPECT_EQ(concord::testing::ReadText(d / "a.json"), "second, longer");
  EXPECT_TRUE(OnlyFiles(d, {"a.json"}));
}

TEST(WriteFileAtomically, AFolderThatCannotBeWrittenThrowsNamingThePath) {
  // A target that is a folder: the rename fails; the temporary file is removed.
  const fs::path d = Scratch("atomic_fail");
  fs::create_directories(d / "taken");
  try {
    WriteFileAtomically(d / "taken", "text");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((d / "taken").string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(OnlyFiles(d, {"taken"}));
  // A folder that does not exist.
  EXPECT_THROW(WriteFileAtomically(d / "missing" / "a.json", "text"), std::runtime_error);
}

TEST(WriteFileAtomically, AFileSizeLimitIsAnErrorAndTheOldFileStays) {
  const fs::path d = Scratch("atomic_fsize");
  WriteFileAtomically(d / "a.csv", "old");
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);  // as concord does: EFBIG instead of the signal
  rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  try {
    WriteFileAtomically(d / "a.csv", std::string(100000, 'x'));
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;
  EXPECT_EQ(concord::testing::ReadText(d / "a.csv"), "old");
  EXPECT_TRUE(OnlyFiles(d, {"a.csv"}));
}

}  // namespace
}  // namespace concord::io
