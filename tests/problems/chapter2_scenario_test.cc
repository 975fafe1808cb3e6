// Chapter 2 end to end through the `concord` tool (RunConcord) on
// problems/data/thesis_ch2.yaml:
//  * `concord design --json -o G --export-sdpa S`: the JSON contract of
//    issue 5; (2.19) at the thesis' ε = 0.8, τ_M = 1 is infeasible and
//    `concord sdp S` agrees on the exported file; the gains file carries the
//    selected, certified design.
//  * `concord simulate --gains G`: summary.json keys, certified run;
//    final_scaled_disagreement below a bound derived from the disturbance
//    level (see BoundFromDisturbance); at the certified (small) ε the
//    trigger fires at nearly every step; with the same gain at ε = 0.8 (uncertified)
//    fewer transmissions than steps and the same bound.
//  * controller.gain = thesis runs the printed K, marked uncertified.
// The gain searches are shortened with --set design.search_evaluations=12
// to keep the test short; the shipped file uses 60.

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/checkers.h"

namespace concord::problems {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream f(p);
  nlohmann::json j;
  f >> j;
  return j;
}

Eigen::MatrixXd Mat(const nlohmann::json& j) {
  Eigen::MatrixXd m(j.size(), j[0].size());
  for (size_t r = 0; r < j.size(); ++r)
    for (size_t c = 0; c < j[r].size(); ++c) m(r, c) = j[r][c].get<double>();
  return m;
}

// Bound on max_ij ‖x_i/α_i − x_j/α_j‖∞ after the transient, from the disturbance level.
// With M B = I, B u_i + D w_i = B K c_i + B Δs_i + D̃ w_i (Δs_i = s_i(k+1) − s_i(k) =
// M D w − Ω s − ρ sat(s), Theorem 2.2's proof), so each agent sees the per-step
// perturbation δ_i = B Δs_i + D̃ w_i on top of the consensus loop. s_i(0) = 0 and,
// inside the layer, s(k+1) = (1 − Ω − ρ/φ) s(k) + M D w(k): |s| ≤ |MD| ω̄ / (1 − |1 − Ω − ρ/φ|)
// (outside it |s| decreases), hence |Δs| ≤ |MD| ω̄ + (Ω + ρ/φ) s_max. Scaled by 1/min α
// the perturbation is ≤ δ̄. Each disagreement mode responds with the ℓ∞ gain
// Σ_k ‖A_aug^k‖∞ of its delay-augmented closed loop [A − λBK, A_d; I, 0]
// (computed here for λ ∈ {1, 3, 4} and the worst of the constant delays 0 and 1,
// the values d(k) takes), and the pairwise difference doubles it. A time-varying
// delay and the event error e_i are not in this estimate: it is a justified
// order of magnitude, not a proof.
double BoundFromDisturbance(const Eigen::MatrixXd& K) {
  Eigen::MatrixXd A(2, 2), Ad(2, 2), B(2, 1);
  A << -0.91, 0.65, 0.0, -0.73;  // (2.31) as printed
  Ad << 0.0, 0.0, 0.1, 0.06;
  B << 0.0, 0.12;
  const double md = 0.09 / 0.12, omega_bar = 1.0, Omega = 0.2, phi = 1.0, rho = omega_bar * md;
  const double contraction = std::abs(1.0 - Omega - rho / phi);
  const double s_max = md * omega_bar / (1.0 - contraction);
  const double ds_max = md * omega_bar + (Omega + rho / phi) * s_max;
  const double dtilde_inf = 0.05;                                       // D̃ = (I − BM)D = [0.05; 0]
  const double delta = (0.12 * ds_max + dtilde_inf * omega_bar) / 0.3;  // min α = 0.3
  double gain = 0.0;
  for (double lambda : {1.0, 3.0, 4.0}) {
    Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(4, 4);
    aug.topLeftCorner(2, 2) = A - lambda * B * K;
    aug.topRightCorner(2, 2) = Ad;
    aug.bottomLeftCorner(2, 2).setIdentity();
    for (const Eigen::MatrixXd& Acl : {Eigen::MatrixXd(A - lambda * B * K + Ad), aug}) {
      double sum = 0.0;
      Eigen::MatrixXd P = Eigen::MatrixXd::Identity(Acl.rows(), Acl.rows());
      for (int k = 0; k < 5000; ++k) {
        sum += P.topLeftCorner(2, 2).cwiseAbs().rowwise().sum().maxCoeff();
        P = Acl * P;
      }
      gain = std::max(gain, sum);
    }
  }
  std::printf("bound: s_max %.3f, |ds| %.3f, scaled perturbation %.3f, l_inf gain %.3f\n", s_max, ds_max, delta, gain);
  return 2.0 * gain * delta;
}

class Chapter2Scenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs every test of this suite as its own
    // process, in parallel, and each runs this set-up.
    dir_ = new fs::path(fs::temp_directory_path() / ("concord_ch2_scenario_test_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    const std::string args = "design " + testing::SourcePath("problems/data/thesis_ch2.yaml") +
                             " --json --set design.search_evaluations=12 -o " + (*dir_ / "gains.json").string() +
                             " --export-sdpa " + (*dir_ / "lmi_2_19.dat-s").string();
    design_ = new testing::CommandOutput(testing::RunConcord(args));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete design_;
  }
  static fs::path* dir_;
  static testing::CommandOutput* design_;
};
fs::path* Chapter2Scenario::dir_ = nullptr;
testing::CommandOutput* Chapter2Scenario::design_ = nullptr;

TEST_F(Chapter2Scenario, DesignJsonContractAndTheExportedSdpAgrees) {
  ASSERT_EQ(design_->exit_code, 0) << design_->err;
  const nlohmann::json j = nlohmann::json::parse(design_->out);
  for (const char* key : {"lmi_2_19", "analysis_search", "epsilon_max", "tau_max_max"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    const std::string st = j[key]["status"];
    EXPECT_TRUE(st == "feasible" || st == "infeasible" || st == "ill_posed" || st == "inaccurate" ||
                st == "numerical_failure")
        << st;
    EXPECT_TRUE(j[key].contains("gamma") && j[key].contains("K")) << key;
  }
  std::printf("lmi_2_19 %s; analysis_search %s gamma %s; epsilon_max %s (%s); tau_max_max %s\n",
              j["lmi_2_19"]["status"].get<std::string>().c_str(),
              j["analysis_search"]["status"].get<std::string>().c_str(), j["analysis_search"]["gamma"].dump().c_str(),
              j["epsilon_max"]["epsilon"].dump().c_str(), j["epsilon_max"]["condition"].get<std::string>().c_str(),
              j["tau_max_max"]["tau_max"].dump().c_str());
  // The thesis' ε = 0.8, τ_M = 1: (2.19) has no strictly feasible point; its
  // phase-I optimum is the strict margin itself, too small for a certificate
  // in double precision, so the verdict is ill_posed (docs/thesis_notes.md).
  EXPECT_EQ(j["lmi_2_19"]["status"], "ill_posed");
  EXPECT_TRUE(j["lmi_2_19"]["gamma"].is_null());
  EXPECT_TRUE(j["lmi_2_19"]["K"].is_null());
  // The exported file is that SDP: `concord sdp` reaches the same verdict on it.
  const auto sdp = testing::RunConcord("sdp --json " + (*dir_ / "lmi_2_19.dat-s").string());
  ASSERT_EQ(sdp.exit_code, 0) << sdp.err;
  EXPECT_EQ(nlohmann::json::parse(sdp.out)["status"], "ill_posed");
  // A selected design exists (at epsilon_max) and the gains file carries it.
  ASSERT_TRUE(j["selected"].is_object());
  const nlohmann::json& s = j["selected"];
  for (const char* key : {"condition", "epsilon", "tau_max", "gamma", "K", "Psi"}) EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_LT(s["epsilon"].get<double>(), 0.8);
  EXPECT_EQ(s["tau_max"].get<double>(), 1.0);
  const nlohmann::json g = ReadJson(*dir_ / "gains.json");
  EXPECT_EQ(g["schema"], "concord.gains");
  EXPECT_EQ(g["gains"]["K"], s["K"]);
  EXPECT_EQ(g["gains"]["epsilon"], s["epsilon"]);
  EXPECT_TRUE(g["certificate"]["margins"]["passed"].get<bool>());
  EXPECT_GT(g["certificate"]["margins"]["worst"].get<double>(), 0.0);
}

TEST_F(Chapter2Scenario, SimulationWithTheExportedGainReachesBoundedScaledConsensus) {
  ASSERT_EQ(design_->exit_code, 0) << design_->err;
  const fs::path out = *dir_ / "sim";
  const auto r = testing::RunConcord("simulate " + testing::SourcePath("problems/data/thesis_ch2.yaml") + " --gains " +
                                     (*dir_ / "gains.json").string() + " --out " + out.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = ReadJson(out / "summary.json");
  for (const char* key : {"events_per_agent", "transmission_ratio", "final_scaled_disagreement", "periodic", "gain",
                          "epsilon", "condition", "certified"})
    ASSERT_TRUE(s.contains(key)) << key;
  EXPECT_TRUE(s["certified"].get<bool>());
  const int steps = s["steps"].get<int>(), N = 6;
  long total = 0;
  for (const auto& e : s["events_per_agent"]) total += e.get<long>();
  EXPECT_NEAR(s["transmission_ratio"].get<double>(), total / double(N * steps), 1e-12);
  // The certified epsilon is small (epsilon_max = 0.039 with this test's 12-evaluation searches,
  // 0.0029 with the file's 60): (2.10) then fires at nearly every step (ratio 0.947 here, 1.0 with
  // the file's design). Fewer transmissions than steps is asserted for the ε = 0.8 run below.
  EXPECT_LE(total, static_cast<long>(N) * steps);
  const double bound = BoundFromDisturbance(Mat(s["gain"]["K"]));
  const double fin = s["final_scaled_disagreement"].get<double>();
  const double per = s["periodic"]["final_scaled_disagreement"].get<double>();
  std::printf("certified: events %s ratio %.4f final %.4g (initial %.4g), periodic final %.4g, bound %.4g\n",
              s["events_per_agent"].dump().c_str(), s["transmission_ratio"].get<double>(), fin,
              s["initial_scaled_disagreement"].get<double>(), per, bound);
  EXPECT_LT(fin, bound);
  EXPECT_LT(per, bound);
  EXPECT_LT(fin, s["initial_scaled_disagreement"].get<double>());
  EXPECT_NEAR(s["periodic"]["transmission_ratio"].get<double>(), 1.0, 1e-12);

  // The same exported gain and Ψ at the thesis' threshold ε = 0.8 (uncertified): fewer transmissions.
  const fs::path out08 = *dir_ / "sim08";
  const auto r08 = testing::RunConcord("simulate " + testing::SourcePath("problems/data/thesis_ch2.yaml") +
                                       " --gains " + (*dir_ / "gains.json").string() +
                                       " --set controller.epsilon=0.8 --out " + out08.string() + " --json");
  ASSERT_EQ(r08.exit_code, 0) << r08.err;
  const nlohmann::json s08 = ReadJson(out08 / "summary.json");
  EXPECT_FALSE(s08["certified"].get<bool>());
  long total08 = 0;
  for (const auto& e : s08["events_per_agent"]) total08 += e.get<long>();
  std::printf("eps 0.8: events %s ratio %.4f final %.4g\n", s08["events_per_agent"].dump().c_str(),
              s08["transmission_ratio"].get<double>(), s08["final_scaled_disagreement"].get<double>());
  EXPECT_LT(total08, static_cast<long>(N) * steps);
  EXPECT_LT(s08["final_scaled_disagreement"].get<double>(), bound);
  for (const char* f : {"x.csv", "z.csv", "u.csv", "events.csv", "fig2_2_state_errors.svg", "fig2_3_z1.svg",
                        "fig2_4_events.svg", "periodic_fig2_5_state_errors.svg", "periodic_fig2_6_z1.svg"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

TEST_F(Chapter2Scenario, ThesisGainRunsUncertified) {
  const fs::path out = *dir_ / "thesis";
  const auto r = testing::RunConcord("simulate " + testing::SourcePath("problems/data/thesis_ch2.yaml") +
                                     " --set controller.gain=thesis --set controller.epsilon=0.8 --out " +
                                     out.string() + " --json");
  const nlohmann::json s = ReadJson(out / "summary.json");
  EXPECT_FALSE(s["certified"].get<bool>());
  EXPECT_EQ(s["condition"], "thesis_printed");
  EXPECT_EQ(s["epsilon"].get<double>(), 0.8);
  std::printf("thesis K: exit %d, final_scaled_disagreement %s, max |x| %s\n", r.exit_code,
              s["final_scaled_disagreement"].dump().c_str(), s["max_abs_state"].dump().c_str());
  // The printed K makes the λ = 4 mode unstable (ρ(A − 4BK) > 1, docs/thesis_notes.md): the disagreement grows.
  EXPECT_GT(s["final_scaled_disagreement"].get<double>(), s["initial_scaled_disagreement"].get<double>());
}

TEST_F(Chapter2Scenario, BadEpsilonIsBadInput) {
  const auto r = testing::RunConcord("design " + testing::SourcePath("problems/data/thesis_ch2.yaml") +
                                     " --set design.epsilon=1.5");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("design.epsilon"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace concord::problems
