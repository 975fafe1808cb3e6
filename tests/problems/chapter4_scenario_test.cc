// Chapter 4 scenario runner (issue 8) on the shipped problem files:
// problems/data/thesis_ch4_compliant.yaml (faults that satisfy the
// assumptions) and problems/data/thesis_ch4.yaml (faults exactly as printed),
// each with and without faults (`--set model.faults_enabled=false`), run
// in process through the registered simulator and through `concord simulate`.
//
// Reference for the tracking error (an analysis, not a recorded run): the
// printed RBF layout (41 diagonal centres of width 0.1) contributes almost
// nothing (docs/thesis_notes.md), so for agent 1 — the only one that hears the leader
// (b_1 = 1, no in-neighbours, h = 1) — (4.14) reduces to
// ψ x_{1,2} ≈ −(c_1 + 1/2) z_1 and, with x_{1,2} ≈ α_1 (c_2 = 11) and
// z_1 = χ(x_{1,1}) − χ(y_r),
//   ż_1 ≈ −(c_1 + 1/2) z_1 + ψ(y_r) (f_1(y_r) − ẏ_r),
//   f_1(x) = −(1/T_1 + C_1) x + 0.6 sin x   (the drift of (4.44) that the
//                                            controller does not know).
// The leader (0.5 rad/s) is slow against c_1 + 1/2 = 16.5 1/s, so
// quasi-statically y_1 − y_r ≈ z_1/ψ ≈ (f_1(y_r) − ẏ_r)/(c_1 + 1/2): the
// lag of a first-order loop that does not know ẏ_r. RMS over the last fifth
// of 30 s: 0.01070. The followers receive their in-neighbours' ψ_j x_{j,2}
// (the derivative of χ_j) and add little to agent 1's lag.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "concord/problems/problem_loader.h"
#include "concord/problems/scenario_registry.h"
#include "support/checkers.h"

namespace concord::problems {
namespace {

using testing::RunConcord;
using testing::SourcePath;

std::filesystem::path OutDir(const std::string& name) {
  return testing::ScratchFolder("chapter4", name);  // this process's own: tests run in parallel
}

const char* const kFiles[] = {"states.csv",           "inputs.csv",        "estimates.csv",      "errors.csv",
                              "summary.json",         "index.html",        "fig4_4_outputs.svg", "fig4_5_states_x2.svg",
                              "fig4_6_estimates.svg", "fig4_7_inputs.svg", "fig4_8_errors.svg"};

// The keys issue 8 requires in summary.json, plus the ones that say how a run ended.
const char* const kKeys[] = {"min_constraint_margin",
                             "tracking_rms_last_20pct",
                             "max_abs_input",
                             "finite",
                             "status",
                             "t_reached_s",
                             "horizon_s",
                             "failure"};

void ExpectResultsFolder(const std::filesystem::path& dir) {
  for (const char* f : kFiles) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << dir / f;
    if (std::filesystem::exists(dir / f)) {
      EXPECT_GT(std::filesystem::file_size(dir / f), 100u) << dir / f;
    }
  }
  std::ifstream svg(dir / "fig4_4_outputs.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find("<svg"), std::string::npos);
}

struct RunResult {
  int exit_code = -1;
  nlohmann::json summary;
};

RunResult Simulate(const std::string& file, const std::vector<std::string>& sets, const std::string& tag) {
  const Problem p = LoadProblemFile(SourcePath("problems/data/" + file), sets);
  const Simulator* sim = FindSimulator(p.controller_kind);
  RunResult run;
  EXPECT_NE(sim, nullptr);
  if (sim == nullptr) return run;
  SimulateRequest r;
  r.problem = &p;
  r.out_dir = OutDir(tag);
  const SimulateOutcome o = (*sim)(r);
  run.exit_code = o.exit_code;
  run.summary = o.summary;
  std::ifstream in(r.out_dir / "summary.json");
  EXPECT_TRUE(in.good()) << "summary.json not written";
  if (in.good()) {
    const nlohmann::json written = nlohmann::json::parse(in);
    EXPECT_EQ(written["min_constraint_margin"], o.summary["min_constraint_margin"]);
    EXPECT_EQ(written["status"], o.summary["status"]);
  }
  for (const char* k : kKeys) EXPECT_TRUE(o.summary.contains(k)) << k;
  ExpectResultsFolder(r.out_dir);
  std::printf("%s: %s\n", tag.c_str(), o.text.c_str());
  return run;
}

// The quasi-steady lag of agent 1 (header) as RMS over the samples of the
// last fifth of [0, horizon] (the samples summary.json uses).
double QuasiSteadyRms(double horizon_s, double step_s) {
  const double c1 = 16.0, amplitude = 0.5, w = 0.5, decay = 1.0 / 5.0 + 0.3;
  double sq = 0.0;
  int count = 0;
  const long samples = std::lround(horizon_s / step_s);
  for (long k = 0; k <= samples; ++k) {
    const double t = k * step_s;
    if (t < 0.8 * horizon_s - 1e-9) continue;
    const double yr = amplitude * std::sin(w * t), dyr = amplitude * w * std::cos(w * t);
    const double f1 = -decay * yr + 0.6 * std::sin(yr);
    const double e = (f1 - dyr) / (c1 + 0.5);
    sq += e * e;
    ++count;
  }
  return std::sqrt(sq / count);
}

TEST(Chapter4Scenarios, CompliantWithoutFaultsTracksWithThePredictedLag) {
  const RunResult r = Simulate("thesis_ch4_compliant.yaml", {"model.faults_enabled=false"}, "compliant_no_faults");
  const nlohmann::json& j = r.summary;
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_TRUE(j["finite"].get<bool>());
  EXPECT_TRUE(j["failure"].is_null());
  EXPECT_DOUBLE_EQ(j["t_reached_s"].get<double>(), 30.0);
  for (const auto& a : j["agents"]) EXPECT_FALSE(a["fault_enabled"].get<bool>());
  const double reference = QuasiSteadyRms(30.0, 0.01);
  EXPECT_NEAR(reference, 0.01070, 5e-5);  // the analysis itself (header)
  // Agent 1 against the analysis: 10 % covers the neglected ż_1 (phase lag
  // 0.5/16.5 ≈ 3 %), z_{1,2} ≠ 0 and the θ̂ term of (4.14).
  EXPECT_NEAR(j["agents"][0]["tracking_rms_last_20pct"].get<double>(), reference, 0.1 * reference);
  // Every agent: the followers inherit agent 1's lag and add at most a quarter.
  EXPECT_LT(j["tracking_rms_last_20pct"].get<double>(), 1.25 * reference);
  // y_i stays within the small lag of y_r, |y_r| ≤ 0.5 and x(0) ∈ [−0.4, 0.5]:
  // the closest approach is to k_b = 2 near the peaks of y_r, margin ≈ 1.5.
  EXPECT_GT(j["min_constraint_margin"].get<double>(), 1.4);
  EXPECT_LE(j["min_constraint_margin"].get<double>(), 1.5 + 1e-12);
  EXPECT_GT(j["max_abs_input"].get<double>(), 0.0);
}

TEST(Chapter4Scenarios, CompliantFaultsKeepTheConstraintAndTrack) {
  const RunResult r = Simulate("thesis_ch4_compliant.yaml", {}, "compliant_faults");
  const nlohmann::json& j = r.summary;
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_TRUE(j["finite"].get<bool>());
  EXPECT_DOUBLE_EQ(j["t_reached_s"].get<double>(), 30.0);
  int faulty = 0;
  for (const auto& a : j["agents"]) {
    if (!a["fault_enabled"].get<bool>()) continue;
    ++faulty;
    EXPECT_TRUE(a["fault_table41_satisfied"].get<bool>()) << a.dump();
    EXPECT_GT(a["fault_rho_range"][0].get<double>(), 0.0);  // ρ_1 ∈ [0.1, 0.9], ρ_3 ∈ [0.1, 0.7]
  }
  EXPECT_EQ(faulty, 2);
  // Issue 8: the constraint holds with faults (margin > 0); the same approach
  // to k_b as without faults (header of the previous test).
  EXPECT_GT(j["min_constraint_margin"].get<double>(), 0.0);
  EXPECT_GT(j["min_constraint_margin"].get<double>(), 1.4);
  // Bound on the tracking error after the transient (the faults start at 5 s,
  // the window is [24, 30] s): twice the fault-free lag of the analysis. The
  // faults scale the input by ρ_i ≥ 0.1 and add a bias of amplitude 0.5 that
  // ϑ̂_i and the robust term (4.31) must absorb; "fault tolerant" is read as
  // "no worse than double the fault-free tracking".
  EXPECT_LT(j["tracking_rms_last_20pct"].get<double>(), 2.0 * QuasiSteadyRms(30.0, 0.01));
}

TEST(Chapter4Scenarios, AsPrintedFaultsAreReportedNotHidden) {
  // ρ_1 = 0.4 sin t + 0.3 < 0 on parts of each period and h_1 = 0.5 t is
  // unbounded; ρ_3 = 0.3 sin t + 0.3 touches 0. Not asserted to pass. What is
  // asserted: the run ends with a status word, and when it does not reach the
  // horizon, with the time and the reason, a non-zero exit code and files
  // that hold the run up to that time.
  const RunResult r = Simulate("thesis_ch4.yaml", {}, "as_printed");
  const nlohmann::json& j = r.summary;
  ASSERT_TRUE(j.is_object());
  const std::string status = j["status"];
  EXPECT_TRUE(status == "completed" || status == "constraint_violated" || status == "non_finite" ||
              status == "integration_failed")
      << status;
  if (status == "completed") {
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_TRUE(j["failure"].is_null());
  } else {
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_FALSE(j["finite"].get<bool>());
    EXPECT_TRUE(j["tracking_rms_last_20pct"].is_null());  // no last fifth was reached
    ASSERT_TRUE(j["failure"].is_object());
    EXPECT_EQ(j["failure"]["status"], status);
    const double t_fail = j["failure"]["time_s"].get<double>();
    // The same scenario without faults completes (next test); the faults start at 5 s.
    EXPECT_GT(t_fail, 5.0);
    EXPECT_LT(t_fail, 30.0);
    EXPECT_DOUBLE_EQ(j["t_reached_s"].get<double>(), t_fail);
    EXPECT_FALSE(j["failure"]["reason"].get<std::string>().empty());
    ASSERT_TRUE(j["failure"]["last_finite_state"].is_object());
    for (const auto& a : j["failure"]["last_finite_state"]["agents"]) {
      EXPECT_TRUE(a["x1"].is_number() && std::isfinite(a["x1"].get<double>())) << a.dump();
    }
    // The margin up to the failure is finite and non-negative.
    ASSERT_TRUE(j["min_constraint_margin"].is_number());
    EXPECT_GE(j["min_constraint_margin"].get<double>(), 0.0);
  }
  // The faults are flagged as outside Table 4.1 (ρ_1 reaches 0.3 − 0.4 = −0.1,
  // ρ_3 reaches 0.3 − 0.3 = 0).
  EXPECT_FALSE(j["agents"][0]["fault_table41_satisfied"].get<bool>());
  EXPECT_NEAR(j["agents"][0]["fault_rho_range"][0].get<double>(), -0.1, 1e-9);
  EXPECT_FALSE(j["agents"][2]["fault_table41_satisfied"].get<bool>());
  EXPECT_NEAR(j["agents"][2]["fault_rho_range"][0].get<double>(), 0.0, 1e-9);
}

TEST(Chapter4Scenarios, AsPrintedWithoutFaultsCompletes) {
  // Issue 8 item 6: the same file with the faults switched off.
  const RunResult r = Simulate("thesis_ch4.yaml", {"model.faults_enabled=false"}, "as_printed_no_faults");
  const nlohmann::json& j = r.summary;
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_TRUE(j["finite"].get<bool>());
  EXPECT_GT(j["min_constraint_margin"].get<double>(), 1.4);
  EXPECT_LT(j["tracking_rms_last_20pct"].get<double>(), 1.25 * QuasiSteadyRms(30.0, 0.01));
  for (const auto& a : j["agents"]) EXPECT_FALSE(a["fault_enabled"].get<bool>());
}

// ---- through the command-line tool, short horizons -----------------------------

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json();
}

TEST(Chapter4Cli, SimulateCompliantJson) {
  const std::filesystem::path dir = OutDir("cli_compliant");
  // 8 s: the faults (from 5 s) are on for 3 s.
  const auto r = RunConcord("simulate " + SourcePath("problems/data/thesis_ch4_compliant.yaml") + " --out " +
                            dir.string() + " --json --set time.horizon_s=8");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // stdout is exactly one JSON object
  EXPECT_EQ(j, ReadJson(dir / "summary.json"));
  for (const char* k : kKeys) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "completed");
  EXPECT_TRUE(j["finite"].get<bool>());
  EXPECT_DOUBLE_EQ(j["horizon_s"].get<double>(), 8.0);
  EXPECT_GT(j["min_constraint_margin"].get<double>(), 0.0);
  EXPECT_TRUE(j["tracking_rms_last_20pct"].is_number());
  ExpectResultsFolder(dir);
}

TEST(Chapter4Cli, SimulateAsPrintedReportsHowItEnded) {
  const std::filesystem::path dir = OutDir("cli_as_printed");
  const auto r = RunConcord("simulate " + SourcePath("problems/data/thesis_ch4.yaml") + " --out " + dir.string() +
                            " --json --set time.horizon_s=8");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.exit_code << " " << r.err;  // never a crash
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j, ReadJson(dir / "summary.json"));
  for (const char* k : kKeys) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(r.exit_code == 0, j["status"] == "completed") << j["status"];
  if (r.exit_code == 1) {
    ASSERT_TRUE(j["failure"].is_object());
    EXPECT_TRUE(j["failure"]["time_s"].is_number());
    EXPECT_FALSE(j["failure"]["reason"].get<std::string>().empty());
    EXPECT_FALSE(j["finite"].get<bool>());
  }
  ExpectResultsFolder(dir);
  // The text form names the status and, for a failed run, the time.
  const auto text = RunConcord("simulate " + SourcePath("problems/data/thesis_ch4.yaml") + " --out " + dir.string() +
                               " --set time.horizon_s=8");
  EXPECT_EQ(text.exit_code, r.exit_code);
  EXPECT_NE(text.out.find(j["status"].get<std::string>()), std::string::npos) << text.out;
  if (r.exit_code == 1) {
    EXPECT_NE(text.out.find(" at t = "), std::string::npos) << text.out;
  }
}

TEST(Chapter4Cli, SimulateWithoutFaultsAndBadInput) {
  const std::filesystem::path dir = OutDir("cli_no_faults");
  const auto r = RunConcord("simulate " + SourcePath("problems/data/thesis_ch4.yaml") + " --out " + dir.string() +
                            " --json --set time.horizon_s=8 --set model.faults_enabled=false");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "completed");
  for (const auto& a : j["agents"]) EXPECT_FALSE(a["fault_enabled"].get<bool>());
  const auto bad = RunConcord("simulate " + SourcePath("problems/data/thesis_ch4.yaml") + " --out " + dir.string() +
                              " --json --set model.faults_enabled=maybe");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("model.faults_enabled"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace concord::problems
