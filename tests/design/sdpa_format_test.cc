// SDPA sparse format: the forms real files use, the round trip, and
// malformed files rejected with the line number.
#include "concord/design/sdpa_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "support/checkers.h"

namespace concord::design {
namespace {

SdpProblem Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseSdpa(in, "test.dat-s");
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SdpaFormat, ReadsCommentsBracesPlusSignsAndDiagonalBlocks) {
  const SdpProblem p = Parse(
      "\"a comment line\n"
      "* another comment\n"
      "2 =mdim\n"
      "2 =nblocks\n"
      "(2, -3)\n"
      "{+1.5,-2.0}\n"
      "0 1 1 2 +0.5\n"
      "1 1 2 1 3.0\n"  // lower triangle given: stored as (1, 2)
      "1 2 3 3 -1e-1\n"
      "2 2 1 1 4\n"
      "2 2 2 2 1\n");  // every row of a block has an entry (ParseSdpa)
  ASSERT_EQ(p.num_variables(), 2);
  ASSERT_EQ(p.block_sizes, (std::vector<int>{2, -3}));
  EXPECT_DOUBLE_EQ(p.c(0), 1.5);
  EXPECT_DOUBLE_EQ(p.c(1), -2.0);
  EXPECT_DOUBLE_EQ(p.DenseBlock(0, 0)(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(p.DenseBlock(0, 0)(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(p.DenseBlock(1, 0)(0, 1), 3.0);
  EXPECT_DOUBLE_EQ(p.DenseBlock(1, 1)(2, 2), -0.1);
  EXPECT_DOUBLE_EQ(p.DenseBlock(2, 1)(0, 0), 4.0);
  EXPECT_EQ(p.total_dimension(), 5);
}

TEST(SdpaFormat, RoundTripIsExact) {
  const SdpProblem p = ReadSdpaFile(testing::DataPath("sdplib/arch0.dat-s"));
  std::ostringstream out;
  WriteSdpa(p, out, "round trip");
  const SdpProblem q = Parse(out.str());
  ASSERT_EQ(q.block_sizes, p.block_sizes);
  EXPECT_EQ((q.c - p.c).cwiseAbs().maxCoeff(), 0.0);
  ASSERT_EQ(q.F.size(), p.F.size());
  for (size_t k = 0; k < p.F.size(); ++k) {
    ASSERT_EQ(q.F[k].entries.size(), p.F[k].entries.size());
    for (size_t e = 0; e < p.F[k].entries.size(); ++e) {
      EXPECT_EQ(q.F[k].entries[e].value, p.F[k].entries[e].value);
      EXPECT_EQ(q.F[k].entries[e].row, p.F[k].entries[e].row);
    }
  }
}

TEST(SdpaFormat, ReadsEverySdplibFileOfTheSuite) {
  for (const char* name : {"control1", "truss1", "theta1", "hinf1", "qap5", "gpp100", "infp1", "infd1", "mcp100"}) {
    const SdpProblem p = ReadSdpaFile(testing::DataPath(std::string("sdplib/") + name + ".dat-s"));
    EXPECT_NO_THROW(p.Validate()) << name;
    EXPECT_GT(p.num_variables(), 0) << name;
  }
  const SdpProblem arch = ReadSdpaFile(testing::DataPath("sdplib/arch0.dat-s"));
  EXPECT_EQ(arch.block_sizes, (std::vector<int>{161, -174}));
  EXPECT_EQ(arch.num_variables(), 174);
}

TEST(SdpaFormat, MalformedFilesNameTheLine) {
  const std::string head = "1\n1\n2\n1.0\n";
  // Wrong count in the objective (two numbers for m = 1).
  EXPECT_NE(ErrorOf("1\n1\n2\n1.0 2.0\n0 1 1 1 1\n").find("line 4"), std::string::npos);
  // Missing objective.
  EXPECT_NE(ErrorOf("1\n1\n2\n").find("line 4"), std::string::npos);
  // Index out of range (row 3 in a 2×2 block), on line 6.
  EXPECT_NE(ErrorOf(head + "1 1 1 1 1\n1 1 3 1 1\n").find("line 6"), std::string::npos);
  // Block number out of range.
  EXPECT_NE(ErrorOf(head + "1 2 1 1 1\n").find("line 5"), std::string::npos);
  // Matrix number out of range.
  EXPECT_NE(ErrorOf(head + "2 1 1 1 1\n").find("line 5"), std::string::npos);
  // Same entry twice with different values ((1,2) and (2,1) are the same entry).
  const std::string dup = ErrorOf(head + "1 1 1 2 1\n1 1 2 1 2\n");
  EXPECT_NE(dup.find("line 6"), std::string::npos) << dup;
  EXPECT_NE(dup.find("twice"), std::string::npos) << dup;
  // The same entry twice with the same value is accepted.
  EXPECT_EQ(ErrorOf(head + "1 1 1 2 1\n1 1 2 1 1\n"), "");
  // NaN and inf.
  EXPECT_NE(ErrorOf(head + "1 1 1 1 nan\n").find("line 5"), std::string::npos);
  EXPECT_NE(ErrorOf("1\n1\n2\ninf\n").find("line 4"), std::string::npos);
  // Five fields per entry.
  EXPECT_NE(ErrorOf(head + "1 1 1 1\n").find("line 5"), std::string::npos);
  // Off-diagonal entry in a diagonal block.
  EXPECT_NE(ErrorOf("1\n1\n-2\n1.0\n1 1 1 2 1\n").find("line 5"), std::string::npos);
  // Non-integer index and zero block size.
  EXPECT_NE(ErrorOf(head + "1 1 1.5 1 1\n").find("line 5"), std::string::npos);
  EXPECT_NE(ErrorOf("1\n1\n0\n1.0\n").find("line 3"), std::string::npos);
  // Too few block sizes before the end of the file.
  EXPECT_NE(ErrorOf("1\n2\n2\n").find("end of file"), std::string::npos);
  EXPECT_THROW(ReadSdpaFile("/nonexistent/file.dat-s"), std::invalid_argument);
}

}  // namespace
}  // namespace concord::design
