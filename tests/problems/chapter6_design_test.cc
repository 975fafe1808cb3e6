// `concord design problems/data/thesis_ch6.yaml` through the lqr_zbf_qp
// designer (problems/src/chapter6_design.cc): the Chapter 6 gains, the
// coupling gain and the Lemma 6.1 certificate, checked against analysis.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <fstream>
#include <nlohmann/json.hpp>

#include "concord/gains/gains_file.h"
#include "support/checkers.h"

namespace {

using concord::testing::RunConcord;
using concord::testing::SourcePath;

// Per axis the double integrator with K = [k₁ k₂] gives the mode
// s² + cλk₂ s + cλk₁ = 0 for each eigenvalue λ of L + B; k₁ = √0.05,
// k₂ = √(1 + 2√0.05) for Q = diag(0.05, 0.05, 1, 1), R = I.
double ModeAbscissa(double c_lambda) {
  const double k1 = std::sqrt(0.05), k2 = std::sqrt(1.0 + 2.0 * std::sqrt(0.05));
  const double b = c_lambda * k2, q = c_lambda * k1;
  const std::complex<double> disc = std::sqrt(std::complex<double>(b * b - 4.0 * q, 0.0));
  return std::max(((-b + disc) / 2.0).real(), ((-b - disc) / 2.0).real());
}

TEST(LqrConsensusDesign, ThesisChapter6) {
  const std::string gains = ::testing::TempDir() + "ch6_gains.json";
  const auto out = RunConcord("design '" + SourcePath("problems/data/thesis_ch6.yaml") + "' --json -o '" + gains + "'");
  ASSERT_EQ(out.exit_code, 0) << out.err << out.out;
  const auto j = nlohmann::json::parse(out.out);
  // (6.27) to 1e-6.
  const double K[2][4] = {{0.2236068, 0, 1.2030019, 0}, {0, 0.2236068, 0, 1.2030019}};
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(j.at("K")[i][k].get<double>(), K[i][k], 1e-6) << i << "," << k;
  // Graph of thesis_ch6.yaml: two robots both ways, both pinned: L + B =
  // [2 −1; −1 2], eigenvalues 1 and 3, so c = 1 / (2·1) = 0.5.
  EXPECT_NEAR(j.at("c").get<double>(), 0.5, 1e-12);
  ASSERT_TRUE(j.contains("P"));
  EXPECT_EQ(j["P"].size(), 4u);
  // P = [√q₁k₂... ]: per axis P = [k₁k₂ k₁; k₁ k₂] (from (6.4) with r = 1).
  const double k1 = std::sqrt(0.05), k2 = std::sqrt(1.0 + 2.0 * std::sqrt(0.05));
  EXPECT_NEAR(j["P"][0][0].get<double>(), k1 * k2, 1e-12);
  EXPECT_NEAR(j["P"][0][2].get<double>(), k1, 1e-12);
  EXPECT_NEAR(j["P"][2][2].get<double>(), k2, 1e-12);
  const auto& lemma = j.at("lemma_6_1");
  EXPECT_TRUE(lemma.at("hurwitz").get<bool>());
  const double expected = std::max(ModeAbscissa(0.5 * 1.0), ModeAbscissa(0.5 * 3.0));
  EXPECT_NEAR(lemma.at("max_real_part").get<double>(), expected, 1e-9);
  EXPECT_LT(expected, 0.0);

  // The gains file: schema, identity, gains, certificate (docs/gains_format.md),
  // and the reader's re-check of it.
  std::ifstream in(gains);
  ASSERT_TRUE(in.good());
  nlohmann::json g;
  in >> g;
  EXPECT_EQ(g.at("schema"), "concord.gains");
  EXPECT_EQ(g.at("schema_version"), "3.0");
  EXPECT_EQ(g.at("controller_kind"), "lqr_zbf_qp");
  EXPECT_EQ(g.at("problem").at("num_agents"), 2);
  EXPECT_NEAR(g.at("gains").at("c").get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(g["gains"]["K"][1][3].get<double>(), 1.2030019, 1e-6);
  EXPECT_NEAR(g["certificate"]["P"][2][2].get<double>(), k2, 1e-12);
  EXPECT_TRUE(g.at("certificate").at("margins").at("passed").get<bool>());
  const auto read = concord::gains::ReadLqrConsensusGainsFile(gains);
  ASSERT_TRUE(read.certified()) << read.message;
  EXPECT_NEAR(read.gains.c, 0.5, 1e-12);
}

}  // namespace
