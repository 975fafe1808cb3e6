// Golden numbers: every shipped scenario's summary metrics, recorded before
// the scenario runners were refactored onto one skeleton
// (tests/problems/data/golden_summaries.json, written by
// record_golden_summaries.py beside it), must come out again through
// `concord simulate --json`: bitwise, unless the table below states why a
// number moved and by how much it may differ.
//
// Re-recorded on purpose (record_golden_summaries.py CASE …), with why:
//  * ch6_swap_n100, ch6_crowd, ch6_swap_n1000, when one builder of the ZBF
//    rows (online/zbf_rows.h) replaced three: the velocity barrier is now a
//    hard bound in the per-agent QP as in the other two (the minimal-slack
//    fallback used to relax it with the safety rows, so robots could exceed
//    β). With the old rows restored these cases matched the first recording
//    bit for bit. Sizes: ch6_crowd max_speed_observed 0.50133 → 0.50000
//    (β = 0.5), fallback_steps 169 → 124, repaired_agent_steps 547 → 764,
//    qp_infeasible_steps 132 → 135, min_barrier 0.45390 → 0.45875 (+1.1e-2
//    relative), min_clearance 0.063055 → 0.064309 m; ch6_swap_n100
//    min_barrier +2.3e-6, min_clearance +4.7e-6, final_tracking_error +1.6e-7
//    relative, repaired_agent_steps 39066 → 39064; ch6_swap_n1000 min_barrier
//    +1.6e-15 (rounding: the bound is met at a box side).
//
// Bitwise holds for the configuration the numbers were recorded in: a
// Release build without sanitizers (scripts/test). Another configuration
// (the ASan + UBSan build is RelWithDebInfo, and instrumented) generates
// other code, so sums round differently, and the interior-point designs
// carry those last bits to their stopping tolerance: thesis_ch2's Ψ moved by
// 4e-9 relative, γ by 5e-13 in the sanitizer build. There a real number may
// differ by kOtherBuild relative (the SDP solver stops at 1e-8 relative
// gaps); counts and words must still be the same.
//
// Keys the refactoring renamed are mapped (kRenamed); a recorded key that
// disappeared fails the test unless it is listed in kRemoved with the reason.
// New keys are allowed (the shared header adds some). The shared header
// itself is checked on every case.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/checkers.h"

namespace {

using concord::testing::RunConcord;
using concord::testing::SourcePath;
using nlohmann::json;

// Recorded key path (JSON pointer) → its name after the refactoring.
const std::map<std::string, std::string> kRenamed = {
    // The shared summary header (docs/results_format.md) names it controller_kind in every chapter.
    {"/controller", "controller_kind"},
    {"/wall_s", "wall_time_s"},
};

// Recorded key paths that are no longer compared, with the reason: "/path"
// in every case, or "case/path" in one.
const std::map<std::string, std::string> kRemoved = {
    {"/certified_rule", "a sentence, not a number: it now says that the gains reader re-checks the certificate"},
    {"thesis_ch2/failure", "was \"\" when completed; the shared header's failure is null then"},
    {"thesis_ch2/periodic/failure", "was \"\" when completed; now null, as the header's"},
    {"thesis_ch2_printed_gain/failure", "was \"\" when completed; the shared header's failure is null then"},
    {"thesis_ch2_printed_gain/periodic/failure", "was \"\" when completed; now null, as the header's"},
    {"/gains_source", "a sentence, not a number: now the gains file or \"design_in_process\", for every chapter"},
};

// Numbers allowed to move: path prefix (case name + JSON pointer) → the
// largest relative difference, and why.
struct Tolerance {
  double relative;
  const char* why;
};
const std::map<std::string, Tolerance> kMoved = {
    // Not a change of ours: CHOLMOD's supernodal factorisation calls the
    // system BLAS, which Debian selects by alternatives (ATLAS, OpenBLAS or
    // the reference BLAS: whichever is installed with the highest priority).
    // Recorded under OpenBLAS; under ATLAS these numbers differ by ~5e-14.
    {"ch6_swap_n100_centralized/", {1e-9, "the centralized QP's factorisation depends on the system BLAS"}},
};

// Relative difference allowed for a real number outside the recorded configuration.
constexpr double kOtherBuild = 1e-6;

bool RecordedConfiguration() {
#ifdef CONCORD_SANITIZE_BUILD
  return false;
#else
  return std::string(CONCORD_BUILD_TYPE) == "Release";
#endif
}

json Golden() {
  std::ifstream in(SourcePath("tests/problems/data/golden_summaries.json"));
  return json::parse(in);
}

const Tolerance* MovedTolerance(const std::string& path) {
  for (const auto& [prefix, tol] : kMoved)
    if (path.rfind(prefix, 0) == 0) return &tol;
  return nullptr;
}

std::string Escape(const std::string& key) {
  std::string out;
  for (char c : key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return out;
}

void Compare(const std::string& name, const std::string& path, const json& want, const json& got) {
  const std::string where = name + path;
  if (want.is_object()) {
    ASSERT_TRUE(got.is_object()) << where << ": expected an object, got " << got.dump();
    for (const auto& [key, value] : want.items()) {
      const std::string sub = path + "/" + Escape(key);
      if (kRemoved.count(sub) || kRemoved.count(name + sub)) continue;
      const auto renamed = kRenamed.find(sub);
      const std::string now = renamed == kRenamed.end() ? key : renamed->second;
      if (!got.contains(now)) {
        ADD_FAILURE() << name << sub << ": recorded key missing from the summary";
        continue;
      }
      Compare(name, sub, value, got[now]);
    }
    return;
  }
  if (want.is_array()) {
    ASSERT_TRUE(got.is_array()) << where << ": expected an array, got " << got.dump();
    ASSERT_EQ(want.size(), got.size()) << where << ": array length";
    for (size_t i = 0; i < want.size(); ++i) Compare(name, path + "/" + std::to_string(i), want[i], got[i]);
    return;
  }
  if (want.is_number() && got.is_number()) {
    const double a = want.get<double>(), b = got.get<double>();
    if (a == b || (std::isnan(a) && std::isnan(b))) return;
    if (const Tolerance* tol = MovedTolerance(where)) {
      EXPECT_LE(std::abs(a - b), tol->relative * std::max(1.0, std::abs(a)))
          << where << ": recorded " << want.dump() << ", now " << got.dump() << " (allowed: " << tol->why << ")";
      return;
    }
    if (!RecordedConfiguration() && !(want.is_number_integer() && got.is_number_integer())) {
      EXPECT_LE(std::abs(a - b), kOtherBuild * std::max(1.0, std::abs(a)))
          << where << ": recorded " << want.dump() << ", now " << got.dump() << " (a " << CONCORD_BUILD_TYPE
          << " build other than the recorded one: relative " << kOtherBuild << " allowed)";
      return;
    }
    ADD_FAILURE() << where << ": recorded " << want.dump() << ", now " << got.dump() << " (bitwise expected)";
    return;
  }
  EXPECT_EQ(want, got) << where;
}

// The shared summary header (docs/results_format.md), on every shipped scenario.
void ExpectSharedHeader(const std::string& name, const std::string& file, const json& s) {
  static const std::vector<std::string> kWords = {"completed",          "constraint_violated", "non_finite",
                                                  "integration_failed", "controller_failed",   "iteration_limit",
                                                  "no_certified_design"};
  for (const char* key : {"scenario", "chapter", "controller_kind", "status", "completed", "finite", "horizon_s",
                          "t_reached_s", "wall_time_s", "failure"})
    ASSERT_TRUE(s.contains(key)) << name << ": header key " << key;
  EXPECT_EQ(s["scenario"].get<std::string>() + ".yaml", file) << name;
  EXPECT_TRUE(s["chapter"].is_number_integer()) << name;
  EXPECT_NE(std::find(kWords.begin(), kWords.end(), s["status"].get<std::string>()), kWords.end()) << s["status"];
  const bool completed = s["completed"].get<bool>();
  EXPECT_EQ(completed, s["status"] == "completed") << name;
  EXPECT_TRUE(!s["finite"].get<bool>() || completed) << name;
  EXPECT_EQ(s["failure"].is_null(), completed) << name;
  EXPECT_LE(s["t_reached_s"].get<double>(), s["horizon_s"].get<double>()) << name;
  if (completed) {
    EXPECT_EQ(s["t_reached_s"], s["horizon_s"]) << name;
  }
  if (!completed) {
    for (const char* key : {"status", "time_s", "agent", "reason"}) EXPECT_TRUE(s["failure"].contains(key)) << key;
    EXPECT_EQ(s["failure"]["status"], s["status"]) << name;
  }
}

class GoldenSummary : public ::testing::TestWithParam<int> {};

TEST_P(GoldenSummary, SameNumbersAsRecorded) {
  const json golden = Golden();
  const json& c = golden.at("cases").at(GetParam());
  const std::string name = c.at("name").get<std::string>();
  const std::filesystem::path out = std::filesystem::path(CONCORD_BINARY_DIR) / "golden_summaries" / name;
  std::filesystem::remove_all(out);
  std::string args = "simulate " + SourcePath("problems/data/" + c.at("file").get<std::string>()) + " --out " +
                     out.string() + " --json";
  for (const auto& s : c.at("sets")) args += " --set " + s.get<std::string>();
  const auto run = RunConcord(args);
  ASSERT_EQ(run.exit_code, c.at("exit_code").get<int>()) << name << ": " << run.err;
  const json got = json::parse(run.out);
  Compare(name, "", c.at("summary"), got);
  ExpectSharedHeader(name, c.at("file").get<std::string>(), got);
}

std::string CaseName(const ::testing::TestParamInfo<int>& info) {
  return Golden().at("cases").at(info.param).at("name").get<std::string>();
}

INSTANTIATE_TEST_SUITE_P(ShippedScenarios, GoldenSummary,
                         ::testing::Range(0, static_cast<int>(Golden().at("cases").size())), CaseName);

}  // namespace
