// `concord identify hysteresis DATA.csv [--json]` through the built tool
// (issue 7 item 5). The records are generated here from known parameters by
// an integrator independent of the identifier's closed form: classic RK4
// (step 1e-5 s) of (3.2), du/dt = a |ω̇| (c ω − u) + H ω̇, with Fig. 3.1's
// first loop (a = 1, c = 3.2, H = 0.35, u(0) = 0, ω = 6.4 sin(2.4 t)),
// sampled every 1 ms over two periods and written with 17 digits.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "support/checkers.h"

namespace concord {
namespace {

using testing::RunConcord;

constexpr double kA = 1.0, kC = 3.2, kH = 0.35, kAmplitude = 6.4, kFrequency = 2.4;

// Writes t, omega, u (header line) to `path`; noise of standard deviation
// `sigma` (seeded) is added to u when sigma > 0.
void WriteRecord(const std::string& path, double sigma, double t_end) {
  const double sample_s = 1e-3, h = 1e-5;
  auto rhs = [](double t, double u) {
    const double w = kAmplitude * std::sin(kFrequency * t), wd = kAmplitude * kFrequency * std::cos(kFrequency * t);
    return kA * std::abs(wd) * (kC * w - u) + kH * wd;
  };
  std::mt19937 rng(7031);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  std::ofstream f(path);
  f << std::setprecision(17) << "t,omega,u\n";
  const int per_sample = static_cast<int>(std::lround(sample_s / h));
  const int samples = static_cast<int>(std::lround(t_end / sample_s)) + 1;
  double u = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double t = k * sample_s;
    f << t << ',' << kAmplitude * std::sin(kFrequency * t) << ',' << u + (sigma > 0 ? noise(rng) : 0.0) << '\n';
    for (int j = 0; j < per_sample; ++j) {
      const double s = t + j * h;
      const double k1 = rhs(s, u), k2 = rhs(s + h / 2, u + h / 2 * k1), k3 = rhs(s + h / 2, u + h / 2 * k2),
                   k4 = rhs(s + h, u + h * k3);
      u += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
}

std::string TempFile(const std::string& name) {
  // A folder of this process's own: ctest runs each test in a process, in parallel.
  static const std::filesystem::path dir = concord::testing::ScratchFolder("identify_cli", "files");
  return (dir / name).string();
}

TEST(IdentifyHysteresisCli, NoiseFreeRecordRecoversFigure31Parameters) {
  const std::string csv = TempFile("fig3_1_loop1.csv");
  WriteRecord(csv, 0.0, 2 * 2 * M_PI / kFrequency);
  const auto r = RunConcord("identify hysteresis " + csv + " --json --initial 2,2,0.1");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // stdout is exactly one JSON object
  std::printf("noise-free: a %.9g c %.9g H %.9g u0 %.3g cost %.3g\n", j["a"].get<double>(), j["c"].get<double>(),
              j["H"].get<double>(), j["u0"].get<double>(), j["final_cost"].get<double>());
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["samples"].get<int>(), 5237);  // ⌊2·2π/2.4 / 1e-3⌉ + 1
  // Issue 7: recovered to 1e-4 relative.
  EXPECT_NEAR(j["a"].get<double>(), kA, 1e-4 * kA);
  EXPECT_NEAR(j["c"].get<double>(), kC, 1e-4 * kC);
  EXPECT_NEAR(j["H"].get<double>(), kH, 1e-4 * kH);
  EXPECT_NEAR(j["u0"].get<double>(), 0.0, 1e-4);
  EXPECT_LT(j["final_cost"].get<double>(), 1e-8 * j["initial_cost"].get<double>());
  EXPECT_TRUE(j["covariance_available"].get<bool>());
  for (const char* p : {"a", "c", "H", "u0"}) EXPECT_TRUE(j["std"][p].is_number()) << p;
  EXPECT_TRUE(j["c_greater_than_H"].get<bool>());  // 3.2 > 0.35
}

TEST(IdentifyHysteresisCli, NoisyRecordTrueValuesInsideThreeSigma) {
  const std::string csv = TempFile("fig3_1_loop1_noisy.csv");
  const double sigma = 0.05;
  WriteRecord(csv, sigma, 4 * 2 * M_PI / kFrequency);
  const auto r = RunConcord("identify hysteresis " + csv + " --json");  // default start a = c = 1, H = 0
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "converged");
  const char* names[] = {"a", "c", "H", "u0"};
  const double truth[] = {kA, kC, kH, 0.0};
  for (int i = 0; i < 4; ++i) {
    const double est = j[names[i]].get<double>(), sd = j["std"][names[i]].get<double>();
    std::printf("noisy: %s = %.6g ± %.3g (true %.6g, %.2f sigma)\n", names[i], est, sd, truth[i],
                std::abs(est - truth[i]) / sd);
    EXPECT_GT(sd, 0.0) << names[i];
    EXPECT_LE(std::abs(est - truth[i]), 3 * sd) << names[i];
  }
  // √(2·cost/M) recovers the noise level.
  EXPECT_NEAR(j["residual_rms"].get<double>(), sigma, 0.1 * sigma);
}

TEST(IdentifyHysteresisCli, TextOutputAndBadInput) {
  const std::string csv = TempFile("fig3_1_loop1_text.csv");
  WriteRecord(csv, 0.0, 2 * M_PI / kFrequency);
  const auto text = RunConcord("identify hysteresis " + csv + " --initial 2,2,0.1");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("c > H (assumed after (3.2)): yes"), std::string::npos) << text.out;

  const auto missing = RunConcord("identify hysteresis /nonexistent/record.csv --json");
  EXPECT_TRUE(concord::testing::IsBadInputAnswer(missing, "/nonexistent/record.csv"));  // a missing input is bad input

  const std::string bad = TempFile("bad_record.csv");
  {
    std::ofstream f(bad);
    f << "t,omega,u\n0,0,0\n0.1,x,0.2\n";
  }
  const auto malformed = RunConcord("identify hysteresis " + bad + " --json");
  EXPECT_EQ(malformed.exit_code, 2);
  EXPECT_NE(malformed.err.find(":3:"), std::string::npos) << malformed.err;  // names the line

  const auto initial = RunConcord("identify hysteresis " + csv + " --initial 1,2");
  EXPECT_EQ(initial.exit_code, 2) << initial.err;
}

// A header names the columns; in another order they are mapped by name (the
// same fit as the record in order), an unknown name is refused, and a
// non-finite value is named with its line.
TEST(IdentifyHysteresisCli, HeaderColumnsAreMappedByName) {
  const std::string csv = TempFile("fig3_1_in_order.csv");
  WriteRecord(csv, 0.0, 2 * M_PI / kFrequency);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // t,omega,u
  std::ofstream permuted(TempFile("fig3_1_permuted.csv")), unknown(TempFile("fig3_1_unknown.csv"));
  permuted << "u, t ,omega\n";
  unknown << "t,omega,x\n";
  int k = 0;
  while (std::getline(in, line)) {
    const size_t a = line.find(','), b = line.find(',', a + 1);
    permuted << line.substr(b + 1) << ',' << line.substr(0, a) << ',' << line.substr(a + 1, b - a - 1) << '\n';
    unknown << line << '\n';
    ++k;
  }
  permuted.close();
  unknown.close();
  ASSERT_GT(k, 100);
  const auto a = RunConcord("identify hysteresis " + csv + " --json");
  const auto b = RunConcord("identify hysteresis " + TempFile("fig3_1_permuted.csv") + " --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  for (const char* key : {"a", "c", "H", "u0"}) EXPECT_EQ(ja[key].get<double>(), jb[key].get<double>()) << key;
  EXPECT_NEAR(jb["c"].get<double>(), kC, 1e-3);

  const auto u = RunConcord("identify hysteresis " + TempFile("fig3_1_unknown.csv") + " --json");
  EXPECT_TRUE(testing::IsBadInputAnswer(u, "fig3_1_unknown.csv:1"));
  EXPECT_NE(u.err.find("unknown column 'x'"), std::string::npos) << u.err;

  const std::string nan = TempFile("record_nan.csv");
  std::ofstream(nan) << "t,omega,u\n0,0,0\n0.1,1e-320,0.2\n0.2,0.3,inf\n";
  const auto n = RunConcord("identify hysteresis " + nan + " --json");
  EXPECT_TRUE(testing::IsBadInputAnswer(n, "record_nan.csv:4"));  // the subnormal on line 3 is a number
  EXPECT_NE(n.err.find("column u: must be finite"), std::string::npos) << n.err;
}

}  // namespace
}  // namespace concord
