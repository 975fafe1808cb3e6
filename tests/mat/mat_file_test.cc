// concord::mat (mat_value.h, mat_file.h): every kind of value written and
// read back by an independent reader, scipy.io.loadmat
// (tests/tools/mat_readback.py dump, run with Debian's /usr/bin/python3);
// the names MATLAB accepts; complete or absent (nothing at the path, and no
// temporary file, unless Commit() succeeded).

#include "concord/mat/mat_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "support/checkers.h"

namespace concord::mat {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Dump(const fs::path& file) {
  const auto r =
      concord::testing::RunCommand("/usr/bin/python3 '" + concord::testing::SourcePath("tests/tools/mat_readback.py") +
                                   "' dump '" + file.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? json::parse(r.out) : json();
}

bool NoTemporaryFiles(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return false;
  return true;
}

TEST(MatFile, EveryKindReadsBackInScipy) {
  const fs::path d = concord::testing::ScratchFolder("mat_file", "kinds");
  Eigen::MatrixXd A(2, 3);
  A << 1.0, -0.0, 1e-300, 0.1, 1.0 / 3.0, -2.5e17;
  Eigen::MatrixXcd z(2, 1);
  z << std::complex<double>(1, -2), std::complex<double>(0.5, 0);
  MatFileWriter out(d / "kinds.mat");
  out.WriteMatrix("A", A);
  out.WriteScalar("x", std::numeric_limits<double>::infinity());
  out.WriteScalar("nan", std::nan(""));
  out.Write("empty", MatValue());
  out.WriteMatrix("none", Eigen::MatrixXd(0, 3));  // a series with no rows
  out.Write("v", MatValue::Column({3.0, 4.0, 5.0}));
  out.Write("z", MatValue::Complex(z));
  out.Write("yes", MatValue::Logical(true));
  out.Write("no", MatValue::Logical(false));
  out.WriteString("s", "h\xc3\xa9llo \xce\xbb \xe2\x82\xac");  // é, λ, €
  out.WriteString("wide", "\xf0\x9d\x9c\x8f");                 // U+1D70F: beyond the BMP, U+FFFD
  out.WriteString("blank", "");
  out.WriteString("bad",
                  "a\xff"
                  "b");  // not UTF-8: U+FFFD
  out.Write("names", MatValue::Strings({"-Phi(lambda=1)", "", "b"}));
  MatValue inner = MatValue::Struct();
  inner.Add("k", MatValue::Scalar(7.0));
  MatValue outer = MatValue::Struct();
  outer.Add("inner", inner).Add("label", MatValue::String("x")).Add("M", MatValue::Matrix(A.transpose()));
  out.WriteStruct("st", outer);
  EXPECT_FALSE(fs::exists(d / "kinds.mat")) << "visible before Commit()";
  out.Commit();
  EXPECT_TRUE(NoTemporaryFiles(d));

  const json m = Dump(d / "kinds.mat");
  ASSERT_TRUE(m.is_object());
  EXPECT_EQ(m.size(), 15u) << m.dump();
  EXPECT_EQ(m["A"]["kind"], "float64");
  EXPECT_EQ(m["A"]["shape"], json({2, 3}));
  const std::vector<double> a = m["A"]["value"].get<std::vector<double>>();  // column-major
  ASSERT_EQ(a.size(), 6u);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 2; ++i) EXPECT_EQ(a[j * 2 + i], A(i, j)) << i << "," << j;
  EXPECT_TRUE(std::signbit(a[2])) << "-0.0 kept";
  EXPECT_EQ(m["x"]["value"], json({"inf"}));  // the dump's word for a non-finite double
  EXPECT_EQ(m["nan"]["value"], json({"nan"}));
  EXPECT_EQ(m["empty"]["shape"], json({0, 0}));
  EXPECT_EQ(m["none"]["shape"], json({0, 3}));
  EXPECT_EQ(m["v"]["shape"], json({3, 1}));
  EXPECT_EQ(m["v"]["value"], json({3.0, 4.0, 5.0}));
  EXPECT_EQ(m["z"]["kind"], "complex");
  EXPECT_EQ(m["z"]["re"], json({1.0, 0.5}));
  EXPECT_EQ(m["z"]["im"], json({-2.0, 0.0}));
  EXPECT_EQ(m["yes"]["kind"], "uint8");  // scipy reads a logical as uint8
  EXPECT_EQ(m["yes"]["value"], json({1}));
  EXPECT_EQ(m["no"]["value"], json({0}));
  EXPECT_EQ(m["s"]["value"], "h\xc3\xa9llo \xce\xbb \xe2\x82\xac");
  EXPECT_EQ(m["wide"]["value"], "\xef\xbf\xbd");
  EXPECT_EQ(m["blank"]["value"], "");
  EXPECT_EQ(m["bad"]["value"],
            "a\xef\xbf\xbd"
            "b");
  ASSERT_EQ(m["names"]["kind"], "cell");
  ASSERT_EQ(m["names"]["value"].size(), 3u);
  EXPECT_EQ(m["names"]["value"][0]["value"], "-Phi(lambda=1)");
  EXPECT_EQ(m["names"]["value"][1]["value"], "");
  EXPECT_EQ(m["st"]["kind"], "struct");
  EXPECT_EQ(m["st"]["fields"]["inner"]["fields"]["k"]["value"], json({7.0}));
  EXPECT_EQ(m["st"]["fields"]["label"]["value"], "x");
  EXPECT_EQ(m["st"]["fields"]["M"]["shape"], json({3, 2}));
}

TEST(MatFile, NamesMustBeMatlabIdentifiersWrittenOnce) {
  EXPECT_TRUE(IsMatName("K"));
  EXPECT_TRUE(IsMatName("tau_max"));
  EXPECT_TRUE(IsMatName(std::string(63, 'a')));
  EXPECT_FALSE(IsMatName(std::string(64, 'a')));
  EXPECT_FALSE(IsMatName(""));
  EXPECT_FALSE(IsMatName("1x"));
  EXPECT_FALSE(IsMatName("_x"));
  EXPECT_FALSE(IsMatName("a-b"));
  EXPECT_FALSE(IsMatName("λ"));
  const fs::path d = concord::testing::ScratchFolder("mat_file", "names");
  {
    MatFileWriter out(d / "n.mat");
    EXPECT_THROW(out.WriteScalar("1x", 1.0), std::invalid_argument);
    out.WriteScalar("x", 1.0);
    EXPECT_THROW(out.WriteScalar("x", 2.0), std::invalid_argument);
    EXPECT_THROW(out.WriteStruct("s", MatValue::Scalar(1.0)), std::invalid_argument);
    MatValue s = MatValue::Struct();
    s.Add("a", MatValue());
    EXPECT_THROW(s.Add("a", MatValue()), std::invalid_argument);
    EXPECT_THROW(s.Add("a b", MatValue()), std::invalid_argument);
    EXPECT_THROW(MatValue::Scalar(1.0).Add("a", MatValue()), std::invalid_argument);
    out.Commit();
    EXPECT_THROW(out.WriteScalar("y", 1.0), std::logic_error);
    EXPECT_THROW(out.Commit(), std::logic_error);
  }
  const json m = Dump(d / "n.mat");
  EXPECT_EQ(m.size(), 1u) << m.dump();
  EXPECT_EQ(m["x"]["value"], json({1.0}));
}

TEST(MatFile, WithoutCommitNothingChanges) {
  const fs::path d = concord::testing::ScratchFolder("mat_file", "abandoned");
  {
    MatFileWriter out(d / "new.mat");
    out.WriteScalar("x", 1.0);
  }  // abandoned: an exception, an early return
  EXPECT_FALSE(fs::exists(d / "new.mat"));
  EXPECT_TRUE(NoTemporaryFiles(d));
  {
    MatFileWriter out(d / "old.mat");
    out.WriteScalar("x", 1.0);
    out.Commit();
  }
  {
    MatFileWriter out(d / "old.mat");
    out.WriteScalar("x", 2.0);
  }
  EXPECT_EQ(Dump(d / "old.mat")["x"]["value"], json({1.0})) << "the file before an abandoned write";
  EXPECT_TRUE(NoTemporaryFiles(d));
  {
    MatFileWriter out(d / "old.mat");
    out.WriteScalar("x", 3.0);
    out.Commit();
  }
  EXPECT_EQ(Dump(d / "old.mat")["x"]["value"], json({3.0})) << "replaced by a committed write";
}

TEST(MatFile, AMissingFolderIsARuntimeErrorNamingThePath) {
  const fs::path d = concord::testing::ScratchFolder("mat_file", "missing");
  try {
    MatFileWriter out(d / "no" / "such" / "x.mat");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("x.mat' (create): No such file or directory"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace concord::mat
