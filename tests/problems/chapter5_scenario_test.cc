// Chapter 5 scenario runner (issue 9): the Section 5.4 cases and the
// flipped-sign variant of case 1, loaded from problems/data and run through
// the registered simulator exactly as `concord simulate` calls it, plus the
// CLI's rejection of e^{ζ²} cos(πζ/2) from ζ(0) = 3.1π (RunConcord).
//
// Horizons are shortened with --set (the files' 30 s take about 1–2 min of
// CPU each in Release, see problems/data/thesis_ch5_*.yaml) to keep each
// test small also under ASan. The closed loop settles within ~0.3 s (the step-1
// modes are near −600 s⁻¹, the step-2 modes −2e4 … −2e5 s⁻¹ once ζ has
// swept), so the last fifth of a 1 s run is after the transient.
//
// Tracking bounds (not the measured values plus slack): the RMS error over
// the last 20 % must be below 1 % of the leader's amplitude (0.2 in case 1,
// 1.5 in case 2). The followers start 0.1–0.6 away from y_r(0); an error
// of that order, or the leader's own swing, means "not tracking"; 1 % of
// the swing is a hundredfold reduction and far inside the constraint
// corridor (≥ 0.4 wide). Measured when written (1 s runs): case 1 7.50e-4,
// flipped 7.50e-4, case 2 2.49e-3 (2.50e-3 with tolerance 1e-6 everywhere).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/problems/problem_loader.h"
#include "concord/problems/scenario_registry.h"
#include "support/checkers.h"

namespace concord::problems {
namespace {

using concord::testing::RunConcord;
using concord::testing::SourcePath;

std::filesystem::path OutDir(const std::string& name) {
  // This process's own: two tests simulate the same file, and ctest runs them
  // in parallel. Simulate() empties it; the tests read it afterwards.
  return std::filesystem::path(::testing::TempDir()) / ("concord_chapter5_" + std::to_string(::getpid())) / name;
}

nlohmann::json Simulate(const std::string& file, const std::vector<std::string>& sets, int* exit_code) {
  const Problem p = LoadProblemFile(SourcePath("problems/data/" + file + ".yaml"), sets);
  const Simulator* sim = FindSimulator(p.controller_kind);
  EXPECT_NE(sim, nullptr);
  if (sim == nullptr) return {};
  SimulateRequest r;
  r.problem = &p;
  r.out_dir = OutDir(file);
  std::filesystem::remove_all(r.out_dir);
  std::filesystem::create_directories(r.out_dir);
  const SimulateOutcome o = (*sim)(r);
  *exit_code = o.exit_code;
  std::ifstream in(r.out_dir / "summary.json");
  EXPECT_TRUE(in.good()) << "summary.json not written";
  if (!in.good()) return o.summary;
  const nlohmann::json written = nlohmann::json::parse(in);
  for (const char* key : {"min_constraint_margin", "tracking_rms_last_20pct", "max_abs_input", "finite"}) {
    EXPECT_TRUE(written.contains(key)) << key;
    EXPECT_EQ(written[key], o.summary[key]) << key;
  }
  for (const char* f : {"states.csv", "inputs.csv", "adaptive.csv", "index.html"}) {
    EXPECT_TRUE(std::filesystem::exists(r.out_dir / f)) << f;
  }
  std::printf("%s: %s\n", file.c_str(), o.text.c_str());
  return o.summary;
}

void ExpectTracks(const nlohmann::json& j, int code, double rms_bound) {
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(code, 0);
  EXPECT_EQ(j["status"], "completed") << j.dump();
  EXPECT_TRUE(j["finite"].get<bool>());
  EXPECT_DOUBLE_EQ(j["t_reached_s"].get<double>(), j["horizon_s"].get<double>());
  EXPECT_GT(j["min_constraint_margin"].get<double>(), 0.0);
  ASSERT_TRUE(j["tracking_rms_last_20pct"].is_number());
  EXPECT_LT(j["tracking_rms_last_20pct"].get<double>(), rms_bound);
  EXPECT_GT(j["max_abs_input"].get<double>(), 0.0);
}

// Under ASan + UBSan (CONCORD_SANITIZE_BUILD, set by CONCORD_SANITIZE) the
// stiff runs are several times slower: half the horizon, whose last fifth
// [0.4, 0.5] s is still after the transient (settled by ~0.3 s), and a
// shorter finely sampled run for the figures.
#ifdef CONCORD_SANITIZE_BUILD
const std::vector<std::string> kShort = {"time.horizon_s=0.5", "time.step_s=0.01"};
constexpr double kFineHorizon = 0.2;
#else
const std::vector<std::string> kShort = {"time.horizon_s=1", "time.step_s=0.01"};
constexpr double kFineHorizon = 0.5;
#endif

// Case 1 (square): bound 1 % of the leader's amplitude 0.2.
TEST(Chapter5Scenarios, Case1KeepsTheConstraintsAndTracks) {
  int code = -1;
  const nlohmann::json j = Simulate("thesis_ch5_case1", kShort, &code);
  ExpectTracks(j, code, 0.01 * 0.2);
  for (const char* f : {"fig5_5_x11.svg", "fig5_6_x12.svg", "fig5_7_x2.svg", "fig5_8_inputs.svg", "fig5_9_zeta.svg",
                        "fig5_9_gain.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(OutDir("thesis_ch5_case1") / f)) << f;
  }
  // ζ only grows ((5.13): ζ̇ = v‖z‖² ≥ 0) from 3.1π.
  for (const auto& agent : j["final_zeta"]) {
    for (const auto& z : agent) EXPECT_GE(z.get<double>(), 3.1 * M_PI);
  }
}

// The flipped-sign variant: agent 0's g is −diag(1 + x²), the controller is
// not told. Same bound as case 1.
TEST(Chapter5Scenarios, Case1WithAFlippedControlDirectionStillTracks) {
  int code = -1;
  const nlohmann::json j = Simulate("thesis_ch5_case1_flipped", kShort, &code);
  ExpectTracks(j, code, 0.01 * 0.2);
  EXPECT_EQ(j["gain_signs"][0].get<double>(), -1.0);
  EXPECT_EQ(j["gain_signs"][1].get<double>(), 1.0);
}

// Case 2 (non-square, law (5.28) with g_p1): bound 1 % of the leader's amplitude 1.5.
// The file's integrator (x2_tolerance 1e-3, see thesis_ch5_case2.yaml) makes
// the first second cost about 7 s of CPU in Release (about 12 500 steps, most
// of them in the first 0.1 s while ζ_{i,2} sweeps to ~3600); the last fifth
// [0.8, 1] s is after the transient (settled by ~0.3 s).
TEST(Chapter5Scenarios, Case2KeepsTheConstraintsAndTracks) {
  int code = -1;
  const nlohmann::json j = Simulate("thesis_ch5_case2", kShort, &code);
  ExpectTracks(j, code, 0.01 * 1.5);
  for (const char* f : {"fig5_10_x11.svg", "fig5_11_x12.svg", "fig5_12_x2.svg", "fig5_13_inputs.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(OutDir("thesis_ch5_case2") / f)) << f;
  }
}

// e^{ζ²} cos(πζ/2) from ζ(0) = 3.1π (|N| ≈ 1.4e41 at the start) is bad input:
// exit 2 naming the field, before anything runs.
TEST(Chapter5Scenarios, CliRejectsTheExponentialNussbaumFromTheThesisStart) {
  const auto r = RunConcord("simulate " + SourcePath("problems/data/thesis_ch5_case1.yaml") + " --out " +
                            OutDir("rejected").string() + " --set controller.nussbaum=exp_zeta2_cos");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("controller.nussbaum"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("exp_zeta2_cos"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("9.73"), std::string::npos) << r.err;  // the value of zeta0
  // The same kind from a small start is accepted by the check (inspect only validates).
  const auto ok = RunConcord("inspect " + SourcePath("problems/data/thesis_ch5_case1.yaml") +
                             " --set controller.nussbaum=exp_zeta2_cos --set controller.zeta0=1.5");
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
}

// The figures are thinned, the CSVs are not: 0.5 s (0.2 s under the
// sanitizers) sampled every 0.1 ms is 5001 (2001) rows in states.csv, while
// each polyline of Fig. 5.5 keeps at most
// 4 points per pixel column of the 720-pixel-wide picture (first, lowest,
// highest, last) and at least one per column the samples cover.
TEST(Chapter5Scenarios, FiguresThinTheSamplesTheCsvKeepsThemAll) {
  int code = -1;
  const nlohmann::json j =
      Simulate("thesis_ch5_case1", {"time.horizon_s=" + std::to_string(kFineHorizon), "time.step_s=0.0001"}, &code);
  ASSERT_EQ(code, 0) << j.dump();
  std::ifstream csv(OutDir("thesis_ch5_case1") / "states.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, static_cast<int>(std::lround(kFineHorizon / 0.0001)) + 1);
  std::ifstream svg(OutDir("thesis_ch5_case1") / "fig5_5_x11.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  int polylines = 0;
  for (size_t at = text.find("<polyline"); at != std::string::npos; at = text.find("<polyline", at + 1)) {
    const size_t from = text.find("points=\"", at) + 8, to = text.find('"', from);
    int points = 0;
    for (size_t k = from; k < to; ++k) points += text[k] == ',';
    EXPECT_LE(points, 4 * 720);
    EXPECT_GE(points, 720);
    ++polylines;
  }
  EXPECT_EQ(polylines, 7);  // four agents, y_r, −k_a, k_b
}

// x2_tolerance applies to Rosenbrock 4 only: with the explicit method it is
// bad input naming the field (exit 2, nothing runs).
TEST(Chapter5Scenarios, CliRejectsX2ToleranceWithTheExplicitMethod) {
  const auto r = RunConcord("inspect " + SourcePath("problems/data/thesis_ch5_case2.yaml") +
                            " --set controller.integrator.method=dormand_prince5");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("controller.integrator.x2_tolerance"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rosenbrock4"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace concord::problems
