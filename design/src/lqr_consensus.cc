#include "concord/design/lqr_consensus.h"

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <stdexcept>

#include "concord/models/options_check.h"

namespace concord::design {

Status LqrConsensusOptions::Validate(std::string* why) const {
  std::string inner;
  return models::OptionsCheck("LqrConsensusOptions", why)
      .Positive("coupling_gain_factor", coupling_gain_factor)
      .Nested("riccati", riccati.Validate(&inner), inner)
      .status();
}

std::string LqrConsensusResult::Summary() const {
  char buf[320];
  std::snprintf(buf, sizeof buf, "LQR consensus: %s, c = %.6g (c_min %.6g), Lemma 6.1 %s (max Re %.6g); %s",
                std::string(StatusName(status)).c_str(), c, c_min, lemma_6_1_hurwitz ? "Hurwitz" : "NOT Hurwitz",
                lemma_6_1_max_real_part, riccati.Summary().c_str());
  return buf;
}

LqrConsensusResult DesignLqrConsensus(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                                      const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                      const Eigen::Ref<const Eigen::MatrixXd>& R, const models::Graph& graph,
                                      const LqrConsensusOptions& options) {
  std::string msg;
  if (options.Validate(&msg) != Status::kSolved) throw std::invalid_argument("DesignLqrConsensus: " + msg);
  if (!graph.has_leader())
    throw std::invalid_argument("DesignLqrConsensus expects a graph with a leader (some pinning b_i > 0)");
  LqrConsensusResult result;
  result.eigenvalues = graph.PinnedLaplacianEigenvalues();
  const double min_re = result.eigenvalues.real().minCoeff();
  if (!(min_re > 0.0)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "DesignLqrConsensus expects min Re λ_i(L + B) > 0 (the leader reaches every agent), got %.6g",
                  min_re);
    throw std::invalid_argument(buf);
  }
  result.riccati = SolveContinuousAlgebraicRiccati(A, B, Q, R, options.riccati);  // (6.4)
  result.K = result.riccati.K;                                                    // (6.7): R⁻¹BᵀP
  result.P = result.riccati.X;
  result.c_min = 1.0 / (2.0 * min_re);
  result.c = options.coupling_gain_factor * result.c_min;
  if (result.riccati.status != Status::kSolved || result.K.size() == 0) {
    result.status = result.riccati.status;
    result.message = "CARE (6.4): " + result.riccati.message;
    return result;
  }
  result.lemma_6_1_abscissa = ConsensusModeAbscissae(A, B, result.K, result.c, result.eigenvalues);
  result.lemma_6_1_max_real_part = result.lemma_6_1_abscissa.maxCoeff();
  result.lemma_6_1_hurwitz = result.lemma_6_1_max_real_part < 0.0;
  if (result.lemma_6_1_hurwitz) {
    result.status = Status::kSolved;
  } else {
    result.status = Status::kNoStabilizingSolution;
    result.message = "Lemma 6.1 fails: some A − cλ_iBK is not Hurwitz";
  }
  return result;
}

}  // namespace concord::design
