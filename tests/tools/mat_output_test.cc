// MAT files through the built tool (issue 17, item 2): `concord design -o
// gains.mat` and `concord simulate --format mat`, read back by an independent
// reader, scipy.io.loadmat (tests/tools/mat_readback.py, run with Debian's
// /usr/bin/python3), and compared field by field with the JSON gains file and
// the CSV series the same commands write: doubles exactly (the JSON numbers
// and the 17-digit CSV text read back to the doubles written), the graph
// against `concord inspect --json` and numpy's eigenvalues (1e-9 relative).
// The comparison is shown to fail on a changed, a missing and an extra field.
// The faults (a read-only folder, a file-size limit) are in output_faults_test.cc.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/checkers.h"

namespace concord {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ordered = nlohmann::ordered_json;
using testing::ReadText;
using testing::RunCommand;
using testing::RunConcord;
using testing::SourcePath;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

testing::CommandOutput Readback(const std::string& arguments) {
  return RunCommand("/usr/bin/python3 " + Quote(SourcePath("tests/tools/mat_readback.py")) + " " + arguments);
}

void WriteText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

// Designs `problem` twice (-o JSON, -o MAT) and inspects it, into `dir`.
void DesignBoth(const std::string& problem, const fs::path& dir) {
  const std::string p = Quote(SourcePath(problem));
  const auto j = RunConcord("design " + p + " --json -o " + Quote((dir / "gains.json").string()));
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto m = RunConcord("design " + p + " --json -o " + Quote((dir / "gains.mat").string()));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  // The same answer on stdout, whichever file was written (the gains' provenance aside).
  json a = json::parse(j.out), b = json::parse(m.out);
  EXPECT_EQ(a.value("status", ""), b.value("status", ""));
  const auto inspect = RunConcord("inspect " + p + " --json");
  ASSERT_EQ(inspect.exit_code, 0) << inspect.err;
  WriteText(dir / "inspect.json", inspect.out);
  ASSERT_TRUE(fs::exists(dir / "gains.mat"));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "partial file " << e.path();
}

testing::CommandOutput CompareGains(const fs::path& dir, const std::string& json_name = "gains.json") {
  return Readback("gains " + Quote((dir / json_name).string()) + " " + Quote((dir / "gains.mat").string()) + " " +
                  Quote((dir / "inspect.json").string()));
}

TEST(MatOutput, Chapter2GainsReadBackAsTheJsonFile) {
  const fs::path d = testing::ScratchFolder("mat_output", "ch2_gains");
  ASSERT_NO_FATAL_FAILURE(DesignBoth("problems/data/thesis_ch2.yaml", d));
  const auto r = CompareGains(d);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST(MatOutput, Chapter6GainsReadBackAsTheJsonFile) {
  const fs::path d = testing::ScratchFolder("mat_output", "ch6_gains");
  ASSERT_NO_FATAL_FAILURE(DesignBoth("problems/data/thesis_ch6.yaml", d));
  const auto r = CompareGains(d);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

// The comparison can fail: a JSON file changed in one place no longer matches.
TEST(MatOutput, GainsComparisonFailsOnAChangedMissingOrExtraField) {
  const fs::path d = testing::ScratchFolder("mat_output", "ch6_tampered");
  ASSERT_NO_FATAL_FAILURE(DesignBoth("problems/data/thesis_ch6.yaml", d));
  const ordered original = ordered::parse(ReadText(d / "gains.json"));  // in the file's order

  ordered changed = original;  // one ulp in K
  double& k = changed["gains"]["K"][0][0].get_ref<double&>();
  k = std::nextafter(k, 2 * k);
  WriteText(d / "changed.json", changed.dump());
  auto r = CompareGains(d, "changed.json");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("/gains/K"), std::string::npos) << r.out;

  ordered extra = original;  // a field the MAT file does not have
  extra["certificate"]["plant"]["C"] = ordered::array({ordered::array({1.0})});
  WriteText(d / "extra.json", extra.dump());
  r = CompareGains(d, "extra.json");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("missing in the MAT file: C"), std::string::npos) << r.out;

  ordered missing = original;  // a MAT variable the JSON file does not have
  missing["gains"].erase("c");
  WriteText(d / "missing.json", missing.dump());
  r = CompareGains(d, "missing.json");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("in the MAT file but not expected: c"), std::string::npos) << r.out;

  ordered margin = original;  // a margin of the certificate
  double& m = margin["certificate"]["margins"]["worst"].get_ref<double&>();
  m = m * (1 + 1e-15) + 1e-300;
  WriteText(d / "margin.json", margin.dump());
  r = CompareGains(d, "margin.json");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("/certificate/margins/worst"), std::string::npos) << r.out;
}

// Concord reads gains from the JSON file only: a MAT file given to --gains is bad input saying so.
TEST(MatOutput, GainsMatFileGivenToSimulateIsBadInputPointingToTheJsonFile) {
  const fs::path d = testing::ScratchFolder("mat_output", "gains_mat_to_simulate");
  ASSERT_NO_FATAL_FAILURE(DesignBoth("problems/data/thesis_ch6.yaml", d));
  const auto r = RunConcord("simulate " + Quote(SourcePath("problems/data/thesis_ch6.yaml")) + " --gains " +
                            Quote((d / "gains.mat").string()) + " --json --out " + Quote((d / "out").string()));
  EXPECT_TRUE(testing::IsBadInputAnswer(r, "gains.mat"));
  EXPECT_NE(r.err.find("a MAT gains file is an export"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out")) << "a results folder for bad input";
}

// Runs `problem` twice, CSV (the default) and --format mat, into `dir`/csv and `dir`/mat.
void SimulateBoth(const std::string& problem, const std::string& sets, const fs::path& dir) {
  const std::string p = Quote(SourcePath(problem)) + " " + sets;
  const auto c = RunConcord("simulate " + p + " --json --out " + Quote((dir / "csv").string()));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto m = RunConcord("simulate " + p + " --json --format mat --out " + Quote((dir / "mat").string()));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const json a = json::parse(c.out), b = json::parse(m.out);  // one JSON object each: the summary
  EXPECT_EQ(a.at("status"), b.at("status"));
  EXPECT_EQ(b.at("files"), json::parse(ReadText(dir / "mat" / "summary.json")).at("files"));
  EXPECT_TRUE(fs::exists(dir / "mat" / "index.html"));
}

TEST(MatOutput, Chapter6SeriesReadBackAsTheCsvFiles) {
  const fs::path d = testing::ScratchFolder("mat_output", "ch6_series");
  ASSERT_NO_FATAL_FAILURE(SimulateBoth("problems/data/thesis_ch6.yaml", "--set time.horizon_s=3", d));
  const auto r = Readback("series " + Quote((d / "csv").string()) + " " + Quote((d / "mat").string()));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

// Chapter 2: four series on the control grid, the events (t, agent) and the periodic comparison's.
TEST(MatOutput, Chapter2SeriesReadBackAsTheCsvFiles) {
  const fs::path d = testing::ScratchFolder("mat_output", "ch2_series");
  ASSERT_NO_FATAL_FAILURE(SimulateBoth("problems/data/thesis_ch2.yaml", "--set time.horizon_s=2", d));
  const auto r = Readback("series " + Quote((d / "csv").string()) + " " + Quote((d / "mat").string()));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(d / "mat" / "events.mat"));
}

TEST(MatOutput, SeriesComparisonFailsOnAChangedValue) {
  const fs::path d = testing::ScratchFolder("mat_output", "ch6_series_tampered");
  ASSERT_NO_FATAL_FAILURE(SimulateBoth("problems/data/thesis_ch6.yaml", "--set time.horizon_s=1", d));
  std::string text = ReadText(d / "csv" / "barrier.csv");
  const size_t row = text.find('\n') + 1, comma = text.find(',', row);
  ASSERT_NE(comma, std::string::npos);
  // A digit more in the first row's time.
  WriteText(d / "csv" / "barrier.csv", text.substr(0, comma) + "1" + text.substr(comma));
  const auto r = Readback("series " + Quote((d / "csv").string()) + " " + Quote((d / "mat").string()));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("barrier.mat t"), std::string::npos) << r.out;
}

TEST(MatOutput, UnknownFormatIsBadInputNamingTheAllowedValues) {
  const fs::path d = testing::ScratchFolder("mat_output", "bad_format");
  const auto r = RunConcord("simulate " + Quote(SourcePath("problems/data/thesis_ch6.yaml")) +
                            " --json --format xyz --out " + Quote((d / "out").string()));
  EXPECT_TRUE(testing::IsBadInputAnswer(r, "--format"));
  EXPECT_NE(r.err.find("xyz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("csv, mat"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out")) << "a results folder for bad input";
  const auto plain = RunConcord("simulate " + Quote(SourcePath("problems/data/thesis_ch6.yaml")) +
                                " --format MAT --out " + Quote((d / "out").string()));
  EXPECT_TRUE(testing::IsBadInputAnswer(plain, "", false));
}

}  // namespace
}  // namespace concord
