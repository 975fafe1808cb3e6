#include "concord/online/sliding_surface.h"

#include "concord/models/options_check.h"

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

Status IntegralSlidingSurfaceOptions::Validate(std::string* why) const {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  auto fail = [&](std::string text) {
    if (why != nullptr) *why = std::move(text);
    return Status::kInvalidInput;
  };
  if (n == 0 || m == 0) {
    return fail("IntegralSlidingSurfaceOptions.A/B: expects n ≥ 1 and m ≥ 1, got A " + Size(A) + ", B " + Size(B));
  }
  std::string message;
  if (!CheckMatrix("A", A, n, n, &message) || !CheckMatrix("A_d", A_d, n, n, &message) ||
      !CheckMatrix("B", B, n, m, &message) || !CheckMatrix("M", M, m, n, &message) ||
      !CheckMatrix("K", K, m, n, &message)) {
    return fail(message);
  }
  if (!(mb_identity_tolerance >= 0.0)) {
    return fail("IntegralSlidingSurfaceOptions.mb_identity_tolerance must be ≥ 0, got " +
                models::OptionsCheck::Format(mb_identity_tolerance));
  }
  const double mb_err = (M * B - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff();
  if (!(mb_err <= mb_identity_tolerance)) {
    return fail("IntegralSlidingSurfaceOptions.M must satisfy M B = I to mb_identity_tolerance = " +
                models::OptionsCheck::Format(mb_identity_tolerance) +
                ", got max |M B − I| = " + models::OptionsCheck::Format(mb_err));
  }
  return Status::kSolved;
}

Status IntegralSlidingSurface::Setup(const IntegralSlidingSurfaceOptions& o) {
  set_up_ = false;
  if (o.Validate(&message_) != Status::kSolved) return Status::kInvalidInput;
  const Eigen::Index m = o.B.cols();
  const Eigen::MatrixXd MB = o.M * o.B;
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
