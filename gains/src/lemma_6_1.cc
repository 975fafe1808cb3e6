#include "concord/gains/lemma_6_1.h"

#include <Eigen/Eigenvalues>
#include <complex>
#include <stdexcept>
#include <string>

namespace concord::gains {

Eigen::VectorXd ConsensusModeAbscissae(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                       const Eigen::Ref<const Eigen::MatrixXd>& B,
                                       const Eigen::Ref<const Eigen::MatrixXd>& K, double c,
                                       const Eigen::Ref<const Eigen::VectorXcd>& eigenvalues) {
  if (A.rows() != A.cols() || B.rows() != A.rows() || K.rows() != B.cols() || K.cols() != A.rows())
    throw std::invalid_argument("ConsensusModeAbscissae expects A n×n, B n×m, K m×n, got A " +
                                std::to_string(A.rows()) + "×" + std::to_string(A.cols()) + ", B " +
                                std::to_string(B.rows()) + "×" + std::to_string(B.cols()) + ", K " +
                                std::to_string(K.rows()) + "×" + std::to_string(K.cols()));
  Eigen::VectorXd abscissa(eigenvalues.size());
  const Eigen::MatrixXcd Ac = A.cast<std::complex<double>>();
  const Eigen::MatrixXcd BK = (B * K).cast<std::complex<double>>();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
    const Eigen::MatrixXcd Mi = Ac - (c * eigenvalues(i)) * BK;  // A − cλ_iBK (Lemma 6.1)
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(Mi, false);
    abscissa(i) = es.eigenvalues().real().maxCoeff();
  }
  return abscissa;
}

}  // namespace concord::gains
