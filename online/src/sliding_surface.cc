#include "concord/online/sliding_surface.h"

namespace concord::online {
namespace {

std::string Size(const Eigen::MatrixXd& X) { return std::to_string(X.rows()) + "×" + std::to_string(X.cols()); }

bool CheckMatrix(const char* name, const Eigen::MatrixXd& X, Eigen::Index rows, Eigen::Index cols,
                 std::string* message) {
  if (X.rows() != rows || X.cols() != cols) {
    *message = std::string("IntegralSlidingSurfaceOptions.") + name + ": expects size " + std::to_string(rows) + "×" +
               std::to_string(cols) + ", got " + Size(X);
    return false;
  }
  if (!X.allFinite()) {
    *message = std::string("IntegralSlidingSurfaceOptions.") + name + ": has a non-finite entry";
    return false;
  }
  return true;
}

}  // namespace

Status IntegralSlidingSurface::Setup(const IntegralSlidingSurfaceOptions& o) {
  set_up_ = false;
  const Eigen::Index n = o.A.rows();
  const Eigen::Index m = o.B.cols();
  if (n == 0 || m == 0) {
    message_ = "IntegralSlidingSurfaceOptions: expects n ≥ 1 and m ≥ 1, got A " + Size(o.A) + ", B " + Size(o.B);
    return Status::kInvalidInput;
  }
  if (!CheckMatrix("A", o.A, n, n, &message_) || !CheckMatrix("A_d", o.A_d, n, n, &message_) ||
      !CheckMatrix("B", o.B, n, m, &message_) || !CheckMatrix("M", o.M, m, n, &message_) ||
      !CheckMatrix("K", o.K, m, n, &message_)) {
    return Status::kInvalidInput;
  }
  if (!(o.mb_identity_tolerance >= 0.0)) {
    message_ = "IntegralSlidingSurfaceOptions.mb_identity_tolerance: must be ≥ 0";
    return Status::kInvalidInput;
  }
  const Eigen::MatrixXd MB = o.M * o.B;
  const double mb_err = (MB - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff();
  if (mb_err > o.mb_identity_tolerance) {
    message_ = "IntegralSlidingSurfaceOptions.M: must satisfy M B = I, max |M B − I| = " + std::to_string(mb_err);
    return Status::kInvalidInput;
  }
  update_ = o.update;
  M_ = o.M;
  MA_minus_M_ = o.M * o.A - o.M;
  MA_d_ = o.M * o.A_d;
  MBK_ = MB * o.K;
  Mx0_ = Eigen::VectorXd::Zero(m);
  s_ = Eigen::VectorXd::Zero(m);
  b_ = Eigen::VectorXd::Zero(m);
  sigma_ = Eigen::VectorXd::Zero(m);
  work_ = Eigen::VectorXd::Zero(m);
  sigma_pending_ = false;
  message_.clear();
  set_up_ = true;
  return Status::kSolved;
}

void IntegralSlidingSurface::Reset(const Eigen::Ref<const Eigen::VectorXd>& x0) {
  if (!set_up_ || x0.size() != MA_minus_M_.cols()) return;
  Mx0_.noalias() = M_ * x0;
  s_.setZero();
  b_.setZero();
  sigma_.setZero();
  sigma_pending_ = false;
}

bool IntegralSlidingSurface::Update(const Eigen::Ref<const Eigen::VectorXd>& x,
                                    const Eigen::Ref<const Eigen::VectorXd>& x_delayed,
                                    const Eigen::Ref<const Eigen::VectorXd>& consensus, bool event) {
  const Eigen::Index n = MA_minus_M_.cols();
  if (!set_up_ || x.size() != n || x_delayed.size() != n || consensus.size() != n) return false;
  if (update_ == SlidingSurfaceUpdate::kAtEvents && !event) return true;  // (2.29): s held between events
  if (sigma_pending_) b_ -= sigma_;  // b(k) = b(k−1) − σ(k−1)   [(2.29): b(k_l) = b(k_{l−1}) − σ(k_{l−1})]
  s_.noalias() = M_ * x;
  s_ -= Mx0_;
  s_ += b_;  // s(k) = M x(k) − M x(0) + b(k)   (2.4) / (2.29)
  sigma_.noalias() = MA_minus_M_ * x;
  work_.noalias() = MA_d_ * x_delayed;
  sigma_ += work_;
  work_.noalias() = MBK_ * consensus;
  sigma_ += work_;  // σ(k) = (MA − M) x(k) + M A_d x(k − d(k)) + M B K c(k)
  sigma_pending_ = true;
  return true;
}

}  // namespace concord::online
