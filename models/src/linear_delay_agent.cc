#include "concord/models/linear_delay_agent.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace concord::models {
namespace {

void CheckMatrix(const char* name, const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols) {
  if (M.rows() != rows || M.cols() != cols) {
    std::ostringstream msg;
    msg << "LinearDelayModel expects " << name << " of size " << rows << "×" << cols << ", got " << M.rows() << "×"
        << M.cols();
    throw std::invalid_argument(msg.str());
  }
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      if (!std::isfinite(M(i, j))) {
        std::ostringstream msg;
        msg << "LinearDelayModel: " << name << "(" << i << "," << j << ") = " << M(i, j) << " is not finite";
        throw std::invalid_argument(msg.str());
      }
    }
  }
}

}  // namespace

void LinearDelayModel::Check() const {
  const Eigen::Index n = A.rows();
  if (n < 1) throw std::invalid_argument("LinearDelayModel expects A of size n×n with n ≥ 1, got 0×0");
  CheckMatrix("A", A, n, n);
  CheckMatrix("A_d", A_d, n, n);
  if (B.cols() < 1) throw std::invalid_argument("LinearDelayModel expects B with at least one column");
  CheckMatrix("B", B, n, B.cols());
  if (D.cols() < 1) throw std::invalid_argument("LinearDelayModel expects D with at least one column");
  CheckMatrix("D", D, n, D.cols());
}

int RoundDelay(double delay, DelayRounding rule, int max_delay) {
  if (max_delay < 0) throw std::invalid_argument("RoundDelay expects max_delay ≥ 0, got " + std::to_string(max_delay));
  if (!std::isfinite(delay) || delay < 0.0) {
    std::ostringstream msg;
    msg << "RoundDelay expects a finite delay ≥ 0, got " << delay;
    throw std::invalid_argument(msg.str());
  }
  double r = 0.0;
  switch (rule) {
    case DelayRounding::kFloor:
      r = std::floor(delay);
      break;
    case DelayRounding::kNearest:
      r = std::round(delay);
      break;
    case DelayRounding::kCeil:
      r = std::ceil(delay);
      break;
  }
  return r >= max_delay ? max_delay : static_cast<int>(r);
}

LinearDelayAgent::LinearDelayAgent(LinearDelayModel model, int max_delay) : model_(std::move(model)) {
  model_.Check();
  if (max_delay < 0) {
    throw std::invalid_argument("LinearDelayAgent expects max_delay (τ_M) ≥ 0, got " + std::to_string(max_delay));
  }
  max_delay_ = max_delay;
  history_ = Eigen::MatrixXd::Zero(model_.state_size(), max_delay_ + 1);
  next_ = Eigen::VectorXd::Zero(model_.state_size());
}

void LinearDelayAgent::Reset(const Eigen::Ref<const Eigen::VectorXd>& x0) {
  if (x0.size() != model_.state_size()) {
    throw std::invalid_argument("LinearDelayAgent::Reset expects x0 of size " + std::to_string(model_.state_size()) +
                                ", got " + std::to_string(x0.size()));
  }
  if (!x0.allFinite()) throw std::invalid_argument("LinearDelayAgent::Reset: x0 is not finite");
  history_.colwise() = x0;
  head_ = max_delay_;
  k_ = 0;
}

void LinearDelayAgent::ResetHistory(const Eigen::Ref<const Eigen::MatrixXd>& history) {
  if (history.rows() != model_.state_size() || history.cols() != max_delay_ + 1) {
    std::ostringstream msg;
    msg << "LinearDelayAgent::ResetHistory expects history of size " << model_.state_size() << "×" << (max_delay_ + 1)
        << ", got " << history.rows() << "×" << history.cols();
    throw std::invalid_argument(msg.str());
  }
  if (!history.allFinite()) throw std::invalid_argument("LinearDelayAgent::ResetHistory: history is not finite");
  history_ = history;  // column j = x(j − τ_M): x(0) in the last column
  head_ = max_delay_;
  k_ = 0;
}

Eigen::Ref<const Eigen::VectorXd> LinearDelayAgent::Delayed(int d) const {
  if (d < 0 || d > max_delay_) {
    throw std::out_of_range("LinearDelayAgent::Delayed expects 0 ≤ d ≤ " + std::to_string(max_delay_) + ", got " +
                            std::to_string(d));
  }
  const int cols = max_delay_ + 1;
  const int col = ((head_ - d) % cols + cols) % cols;
  return history_.col(col);
}

Status LinearDelayAgent::Step(const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& w,
                              int delay) {
  if (u.size() != model_.input_size() || w.size() != model_.disturbance_size()) return Status::kInvalidInput;
  if (delay < 0 || delay > max_delay_) return Status::kInvalidInput;
  if (!u.allFinite() || !w.allFinite()) return Status::kInvalidInput;
  const int cols = max_delay_ + 1;
  const int delayed_col = ((head_ - delay) % cols + cols) % cols;
  // (2.1)
  next_.noalias() = model_.A * history_.col(head_);
  next_.noalias() += model_.A_d * history_.col(delayed_col);
  next_.noalias() += model_.B * u;
  next_.noalias() += model_.D * w;
  head_ = (head_ + 1) % cols;  // overwrites x(k − τ_M), no longer needed
  history_.col(head_) = next_;
  ++k_;
  return next_.allFinite() ? Status::kSolved : Status::kNumericalFailure;
}

}  // namespace concord::models
