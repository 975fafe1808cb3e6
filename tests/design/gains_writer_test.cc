// The design side's one gains writer (design/gains_writer.h) on (2.19)
// certificates from SolveLmi219, read back by the one reader: the (2.19)
// path of the re-check (K = F P̃⁻¹, Ψ = P̃⁻¹Ψ̃P̃⁻¹, the blocks of (2.19)), in
// the form with the event row (ε > 0) and without it (ε = 0).

#include "concord/design/gains_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "concord/design/theorem_2_1.h"
#include "concord/gains/gains_file.h"

namespace {

using namespace concord;

design::Theorem21Data Plant(double epsilon) {
  design::Theorem21Data d;
  d.A = (Eigen::MatrixXd(2, 2) << 0.6, 0.2, 0.0, 0.5).finished();
  d.Ad = (Eigen::MatrixXd(2, 2) << 0.05, 0.0, 0.02, 0.05).finished();
  d.B = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  d.D = (Eigen::MatrixXd(2, 1) << 0.1, 0.2).finished();
  d.M = design::PseudoInverseM(d.B);
  d.lambdas = {1.0, 3.0};
  d.epsilon = epsilon;
  d.tau_max = 1.0;
  return d;
}

gains::IsmcGains FromLmi(const design::Theorem21Data& d, const design::Lmi219Result& r) {
  gains::IsmcGains g;
  g.provenance = design::MakeProvenance("small", "<test>");
  g.num_agents = 3;
  g.K = r.K;
  g.Psi = r.Psi;
  g.M = d.M;
  g.epsilon = d.epsilon;
  g.tau_max = d.tau_max;
  g.gamma = r.gamma;
  g.condition = gains::Theorem21Condition::kLmi219;
  g.A = d.A;
  g.Ad = d.Ad;
  g.B = d.B;
  g.D = d.D;
  g.lambdas = d.lambdas;
  g.lmi = r.variables;
  g.solver_status = r.sdp.status == Status::kSolved ? "optimal" : "not_optimal";  // the `concord sdp` word
  return g;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class GainsWriter : public ::testing::TestWithParam<double> {};

TEST_P(GainsWriter, Lmi219GainsRoundTripAndTamperedKIsRefused) {
  const design::Theorem21Data d = Plant(GetParam());
  const design::Lmi219Result r = design::SolveLmi219(d);
  ASSERT_TRUE(r.certified()) << r.Summary();
  EXPECT_EQ(r.variables.Psit.size() == 0, GetParam() == 0.0);  // ε = 0: the form without the event row
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "gains_writer_test.json").string();
  design::WriteGainsFile(path, FromLmi(d, r));
  const auto read = gains::ReadIsmcGainsFile(path);
  ASSERT_TRUE(read.certified()) << read.message;
  EXPECT_EQ(read.gains.K, r.K);
  EXPECT_EQ(read.gains.lmi.Pt, r.variables.Pt);
  EXPECT_EQ(read.gains.provenance.problem, "small");
  EXPECT_FALSE(read.gains.provenance.created_utc.empty());
  // One certificate margin per λ_i and per variable (Ψ̃ absent at ε = 0).
  EXPECT_EQ(read.certificate.names.size(), d.lambdas.size() + (GetParam() == 0.0 ? 4 : 5));

  nlohmann::json j = nlohmann::json::parse(ReadText(path));
  j["gains"]["K"][0][1] = j["gains"]["K"][0][1].get<double>() * 1.001;
  const auto scaled = gains::ParseIsmcGains(j.dump());
  EXPECT_FALSE(scaled.certified());
  EXPECT_EQ(scaled.status, gains::GainsStatus::kCertificateFailed);
  EXPECT_EQ(scaled.field, "/gains/K") << scaled.message;  // no longer F P̃⁻¹
}

INSTANTIATE_TEST_SUITE_P(EventRowAndWithout, GainsWriter, ::testing::Values(0.1, 0.0));

TEST(GainsWriter, TheFormWithoutTheEventRowCertifiesOnlyEpsilonZero) {
  const design::Theorem21Data d = Plant(0.0);
  const design::Lmi219Result r = design::SolveLmi219(d);
  ASSERT_TRUE(r.certified()) << r.Summary();
  gains::IsmcGains g = FromLmi(d, r);
  g.epsilon = 0.2;  // claims a threshold the certificate has no Ψ̃ for
  const gains::CertificateCheck c = gains::CheckCertificate(g);
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.field, "/certificate/variables/Psit") << c.message;
}

}  // namespace
