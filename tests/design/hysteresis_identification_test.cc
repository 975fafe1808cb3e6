// Identification of the backlash-like hysteresis (3.2) with Ceres. The data
// come from an independent generator: classic RK4 (step 1e-5 s) of (3.2) with
// the smooth inputs of Fig. 3.1, ω_1 = 6.4 sin(2.4 t), ω_2 = 3.5 sin(1.5 t),
// sampled every 1 ms — not from the closed form the identifier uses.

#include "concord/design/hysteresis_identification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

namespace concord::design {
namespace {

struct Record {
  Eigen::VectorXd t, omega, u;
};

// (3.2) by RK4 with ω(t) = A sin(f t), u(0) = u0, samples every `sample_s`.
Record Generate(double a, double c, double H, double u0, double amplitude, double freq, double t_end,
                double sample_s = 1e-3, double h = 1e-5) {
  auto rhs = [&](double t, double u) {
    const double w = amplitude * std::sin(freq * t);
    const double wd = amplitude * freq * std::cos(freq * t);
    return a * std::abs(wd) * (c * w - u) + H * wd;
  };
  const int per_sample = static_cast<int>(std::lround(sample_s / h));
  const int samples = static_cast<int>(std::lround(t_end / sample_s)) + 1;
  Record r{Eigen::VectorXd(samples), Eigen::VectorXd(samples), Eigen::VectorXd(samples)};
  double u = u0;
  for (int k = 0; k < samples; ++k) {
    const double t = k * sample_s;
    r.t[k] = t;
    r.omega[k] = amplitude * std::sin(freq * t);
    r.u[k] = u;
    for (int j = 0; j < per_sample; ++j) {
      const double s = t + j * h;
      const double k1 = rhs(s, u), k2 = rhs(s + h / 2, u + h / 2 * k1), k3 = rhs(s + h / 2, u + h / 2 * k2),
                   k4 = rhs(s + h, u + h * k3);
      u += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  return r;
}

TEST(HysteresisIdentification, ClosedFormMatchesIndependentIntegration) {
  const Record r = Generate(1.0, 3.2, 0.35, 0.0, 6.4, 2.4, 6.0);
  const std::vector<double> u = SimulateBacklashHysteresis({1.0, 3.2, 0.35, 0.0}, r.omega);
  double worst = 0;
  for (int k = 0; k < r.u.size(); ++k) worst = std::max(worst, std::abs(u[k] - r.u[k]));
  // Only the reversals of ω separate the two: the true extremum falls between
  // samples by up to ω''h²/8 = 6.4·2.4²·(1e-3)²/8 ≈ 4.6e-6 in ω, i.e. ~1.5e-5
  // in u (slope c = 3.2), plus RK4's error at the kink of |ω̇| (measured: 2.6e-5).
  EXPECT_LT(worst, 5e-5);
  EXPECT_GT(r.u.maxCoeff() - r.u.minCoeff(), 30.0);  // a real loop was traced
}

TEST(HysteresisIdentification, NoiseFreeDataRecoverFigure31Parameters) {
  struct Case {
    double a, c, H, amplitude, freq;
  };
  for (const Case& cs : {Case{1.0, 3.2, 0.35, 6.4, 2.4}, Case{1.0, 4.5, 0.6, 3.5, 1.5}}) {
    const Record r = Generate(cs.a, cs.c, cs.H, 0.0, cs.amplitude, cs.freq, 2 * 2 * M_PI / cs.freq);
    HysteresisIdentificationOptions o;
    o.initial = {2.0, 2.0, 0.1, std::numeric_limits<double>::quiet_NaN()};
    const HysteresisIdentificationResult res = IdentifyBacklashHysteresis(r.t, r.omega, r.u, o);
    ASSERT_EQ(res.status, Status::kSolved) << res.Summary() << " " << res.message;
    std::printf("noise-free: %s\n", res.Summary().c_str());
    EXPECT_NEAR(res.estimate.a, cs.a, 1e-4 * cs.a) << res.Summary();
    EXPECT_NEAR(res.estimate.c, cs.c, 1e-4 * cs.c) << res.Summary();
    EXPECT_NEAR(res.estimate.H, cs.H, 1e-4 * cs.H) << res.Summary();
    EXPECT_NEAR(res.estimate.u0, 0.0, 1e-4) << res.Summary();
    EXPECT_LT(res.final_cost, 1e-8 * res.initial_cost);
    EXPECT_TRUE(res.covariance_available);
  }
}

TEST(HysteresisIdentification, NoisyDataTrueValuesInsideThreeSigma) {
  Record r = Generate(1.0, 3.2, 0.35, 0.0, 6.4, 2.4, 4 * 2 * M_PI / 2.4);
  std::mt19937 rng(20261213);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int k = 0; k < r.u.size(); ++k) r.u[k] += noise(rng);
  const HysteresisIdentificationResult res = IdentifyBacklashHysteresis(r.t, r.omega, r.u);
  ASSERT_EQ(res.status, Status::kSolved) << res.Summary();
  ASSERT_TRUE(res.covariance_available);
  std::printf("noisy (sigma 0.05): %s\n", res.Summary().c_str());
  const double truth[4] = {1.0, 3.2, 0.35, 0.0};
  const double est[4] = {res.estimate.a, res.estimate.c, res.estimate.H, res.estimate.u0};
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(res.standard_deviation[i], 0.0);
    EXPECT_LE(std::abs(est[i] - truth[i]), 3 * res.standard_deviation[i]) << "parameter " << i << ": " << res.Summary();
  }
  // The residual recovers the noise level.
  EXPECT_NEAR(res.residual_rms, 0.05, 0.005);
}

TEST(HysteresisIdentification, RejectsBadRecords) {
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(10, 0, 1), w = t, u = t;
  EXPECT_THROW(IdentifyBacklashHysteresis(t, w.head(9), u), std::invalid_argument);
  Eigen::VectorXd t2 = t;
  t2[4] = t2[3];
  EXPECT_THROW(IdentifyBacklashHysteresis(t2, w, u), std::invalid_argument);
  EXPECT_THROW(IdentifyBacklashHysteresis(t.head(4), w.head(4), u.head(4)), std::invalid_argument);
  HysteresisIdentificationOptions o;
  o.initial.a = -1;
  EXPECT_THROW(IdentifyBacklashHysteresis(t, w, u, o), std::invalid_argument);
}

TEST(HysteresisIdentification, ReadsCsvWithHeaderAndNamesTheBadLine) {
  const std::string path = ::testing::TempDir() + "hysteresis_record.csv";
  {
    std::ofstream f(path);
    f << "t,omega,u\n# comment\n0,0,0\n0.1,0.5,0.2\n\n0.2,1.0,0.6\n";
  }
  const HysteresisRecord r = ReadHysteresisRecordCsv(path);
  ASSERT_EQ(r.t.size(), 3);
  EXPECT_EQ(r.omega[2], 1.0);
  EXPECT_EQ(r.u[1], 0.2);
  {
    std::ofstream f(path);
    f << "t,omega,u\n0,0,0\n0.1,x,0.2\n";
  }
  try {
    ReadHysteresisRecordCsv(path);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace concord::design
