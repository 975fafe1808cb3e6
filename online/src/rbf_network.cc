#include "concord/online/rbf_network.h"

#include <cmath>
#include <sstream>

namespace concord::online {
namespace {

double NodePoint(int k, int nodes, double lo, double hi) {
  if (nodes == 1) return 0.5 * (lo + hi);
  if (k == nodes - 1) return hi;
  return lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(nodes - 1);
}

}  // namespace

Status RbfNetworkOptions::Validate(std::string* message) const {
  std::ostringstream why;
  if (input_size < 1) {
    why << "RbfNetworkOptions.input_size = " << input_size << " must be ≥ 1";
  } else if (layout != RbfCentreLayout::kList && nodes < 1) {
    why << "RbfNetworkOptions.nodes = " << nodes << " must be ≥ 1";
  } else if (layout != RbfCentreLayout::kList && !(std::isfinite(lo) && std::isfinite(hi) && lo <= hi)) {
    why << "RbfNetworkOptions: lo = " << lo << ", hi = " << hi << " must be finite with lo ≤ hi";
  } else if (layout == RbfCentreLayout::kList &&
             (centres.rows() != input_size || centres.cols() < 1 || !centres.allFinite())) {
    why << "RbfNetworkOptions.centres: expects a finite matrix of size " << input_size << "×q with q ≥ 1, got "
        << centres.rows() << "×" << centres.cols();
  } else if (max_nodes < 1) {
    why << "RbfNetworkOptions.max_nodes = " << max_nodes << " must be ≥ 1";
  } else if (layout == RbfCentreLayout::kGrid &&
             std::pow(static_cast<double>(nodes), input_size) > static_cast<double>(max_nodes)) {
    why << "RbfNetworkOptions: a grid of " << nodes << "^" << input_size << " nodes exceeds max_nodes = " << max_nodes;
  } else if (widths.size() == 0 && !(std::isfinite(width) && width > 0.0)) {
    why << "RbfNetworkOptions.width = " << width << " must be finite and > 0";
  } else if (widths.size() > 0 && !(widths.allFinite() && widths.minCoeff() > 0.0)) {
    why << "RbfNetworkOptions.widths must all be finite and > 0";
  }
  if (why.tellp() == 0 && widths.size() > 0) {
    long q = 0;
    switch (layout) {
      case RbfCentreLayout::kDiagonal:
        q = nodes;
        break;
      case RbfCentreLayout::kGrid:
        q = static_cast<long>(std::llround(std::pow(static_cast<double>(nodes), input_size)));
        break;
      case RbfCentreLayout::kList:
        q = centres.cols();
        break;
    }
    if (widths.size() != q) why << "RbfNetworkOptions.widths: expects size " << q << ", got " << widths.size();
  }
  if (why.tellp() == 0) return Status::kSolved;
  if (message != nullptr) *message = why.str();
  return Status::kInvalidInput;
}

Eigen::MatrixXd DiagonalRbfCentres(int input_size, int nodes, double lo, double hi) {
  Eigen::MatrixXd c(input_size, nodes);
  for (int k = 0; k < nodes; ++k) c.col(k).setConstant(NodePoint(k, nodes, lo, hi));
  return c;
}

Eigen::MatrixXd GridRbfCentres(int input_size, int nodes, double lo, double hi) {
  long q = 1;
  for (int d = 0; d < input_size; ++d) q *= nodes;
  Eigen::MatrixXd c(input_size, q);
  for (long k = 0; k < q; ++k) {
    long rest = k;
    for (int d = 0; d < input_size; ++d) {
      c(d, k) = NodePoint(static_cast<int>(rest % nodes), nodes, lo, hi);
      rest /= nodes;
    }
  }
  return c;
}

Status RbfNetwork::Setup(const RbfNetworkOptions& options, std::string* message) {
  centres_.resize(0, 0);
  widths_.resize(0);
  inv_w2_.resize(0);
  const Status s = options.Validate(message);
  if (s != Status::kSolved) return s;
  Eigen::MatrixXd c;
  switch (options.layout) {
    case RbfCentreLayout::kDiagonal:
      c = DiagonalRbfCentres(options.input_size, options.nodes, options.lo, options.hi);
      break;
    case RbfCentreLayout::kGrid:
      c = GridRbfCentres(options.input_size, options.nodes, options.lo, options.hi);
      break;
    case RbfCentreLayout::kList:
      c = options.centres;
      break;
  }
  widths_ = options.widths.size() > 0 ? options.widths : Eigen::VectorXd::Constant(c.cols(), options.width);
  inv_w2_ = widths_.array().square().inverse().matrix();
  centres_ = std::move(c);
  return Status::kSolved;
}

double RbfNetwork::SquaredDistance(const double* z, int k) const {
  const double* c = centres_.col(k).data();
  double d2 = 0.0;
  for (int m = 0; m < centres_.rows(); ++m) {
    const double e = z[m] - c[m];
    d2 += e * e;
  }
  return d2;
}

void RbfNetwork::Evaluate(const double* z, Eigen::Ref<Eigen::VectorXd> phi) const {
  for (int k = 0; k < node_count(); ++k) phi[k] = std::exp(-SquaredDistance(z, k) * inv_w2_[k]);
}

double RbfNetwork::SquaredNorm(const double* z) const {
  double sum = 0.0;
  for (int k = 0; k < node_count(); ++k) sum += std::exp(-2.0 * SquaredDistance(z, k) * inv_w2_[k]);
  return sum;
}

double RbfNetwork::Output(const Eigen::Ref<const Eigen::VectorXd>& weights, const double* z) const {
  double sum = 0.0;
  for (int k = 0; k < node_count(); ++k) sum += weights[k] * std::exp(-SquaredDistance(z, k) * inv_w2_[k]);
  return sum;
}

}  // namespace concord::online
