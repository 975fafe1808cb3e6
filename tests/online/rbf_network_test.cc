#include "concord/online/rbf_network.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "support/allocation_counter.h"

namespace concord::online {
namespace {

RbfNetworkOptions Layout(int input_size, RbfCentreLayout layout, int nodes, double lo, double hi, double width) {
  RbfNetworkOptions o;
  o.input_size = input_size;
  o.layout = layout;
  o.nodes = nodes;
  o.lo = lo;
  o.hi = hi;
  o.width = width;
  return o;
}

// Direct evaluation from the definition, independent of RbfNetwork.
double DirectPhi(const std::vector<double>& z, const std::vector<double>& c, double w) {
  double d2 = 0.0;
  for (std::size_t m = 0; m < z.size(); ++m) d2 += (z[m] - c[m]) * (z[m] - c[m]);
  return std::exp(-d2 / (w * w));
}

TEST(RbfNetwork, DiagonalLayoutIsTheThesisReadingOf41NodesIn3D) {
  RbfNetwork net;
  ASSERT_EQ(net.Setup(Layout(3, RbfCentreLayout::kDiagonal, 41, -2, 2, 0.1)), Status::kSolved);
  ASSERT_EQ(net.node_count(), 41);
  ASSERT_EQ(net.input_size(), 3);
  for (int k = 0; k < 41; ++k) {
    for (int m = 0; m < 3; ++m) EXPECT_NEAR(net.centres()(m, k), -2.0 + 0.1 * k, 1e-15) << k;
  }
  EXPECT_EQ(net.centres()(0, 40), 2.0);
  EXPECT_EQ(net.widths()[7], 0.1);
}

TEST(RbfNetwork, MatchesADirectEvaluationOnEveryLayout) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  const RbfNetworkOptions grid = Layout(2, RbfCentreLayout::kGrid, 5, -1.0, 1.0, 0.7);
  const RbfNetworkOptions diag = Layout(3, RbfCentreLayout::kDiagonal, 41, -2.0, 2.0, 0.9);
  RbfNetworkOptions list = Layout(2, RbfCentreLayout::kList, 41, -2.0, 2.0, 0.1);
  list.centres = Eigen::MatrixXd::Random(2, 6);
  list.widths = Eigen::VectorXd::LinSpaced(6, 0.3, 1.3);
  for (const RbfNetworkOptions& o : {grid, diag, list}) {
    RbfNetwork net;
    ASSERT_EQ(net.Setup(o), Status::kSolved);
    const int q = net.node_count();
    Eigen::VectorXd phi(q), weights = Eigen::VectorXd::LinSpaced(q, -1.0, 2.0);
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> z(o.input_size);
      for (double& v : z) v = u(rng);
      net.Evaluate(z.data(), phi);
      double norm2 = 0.0, out = 0.0;
      for (int k = 0; k < q; ++k) {
        std::vector<double> c(net.centres().col(k).data(), net.centres().col(k).data() + o.input_size);
        const double w = o.widths.size() > 0 ? o.widths[k] : o.width;
        const double direct = DirectPhi(z, c, w);
        EXPECT_NEAR(phi[k], direct, 1e-15 * (1 + direct));
        norm2 += direct * direct;  // ‖φ‖² by direct sum
        out += weights[k] * direct;
      }
      EXPECT_NEAR(net.SquaredNorm(z.data()), norm2, 1e-14 * (1 + norm2));
      EXPECT_NEAR(net.Output(weights, z.data()), out, 1e-13 * (1 + std::fabs(out)));
    }
  }
}

TEST(RbfNetwork, GridLayoutHoldsEveryCombinationOnce) {
  const Eigen::MatrixXd c = GridRbfCentres(3, 4, -3.0, 3.0);
  ASSERT_EQ(c.cols(), 64);
  std::set<std::vector<double>> seen;
  for (int k = 0; k < c.cols(); ++k) seen.insert({c(0, k), c(1, k), c(2, k)});
  EXPECT_EQ(seen.size(), 64u);
  EXPECT_EQ(c(0, 1), -1.0);  // first coordinate varies fastest
  EXPECT_EQ(c.minCoeff(), -3.0);
  EXPECT_EQ(c.maxCoeff(), 3.0);
}

TEST(RbfNetwork, SquaredNormHasTheAnalyticValueOnAndOffTheDiagonal) {
  // On the diagonal Z = s·1 in ℝ³: ‖φ‖² = Σ_k exp(−2·3(s − s_k)²/w²); at a
  // node with w = 0.1 and spacing 0.1 the neighbours add 2e^{−6}, 2e^{−24}, …
  RbfNetwork net;
  ASSERT_EQ(net.Setup(Layout(3, RbfCentreLayout::kDiagonal, 41, -2.0, 2.0, 0.1)), Status::kSolved);
  const double on[3] = {0.5, 0.5, 0.5};
  EXPECT_NEAR(net.SquaredNorm(on), 1.0 + 2.0 * std::exp(-6.0) + 2.0 * std::exp(-24.0), 1e-15);
  // Off the diagonal the layer is nearly silent (docs/thesis_notes.md, Chapter 5): at
  // Z = (0.5, −0.5, 0.5) every centre is at least √(2/3) ≈ 0.82 away.
  const double off[3] = {0.5, -0.5, 0.5};
  double expected = 0.0;
  for (int k = 0; k < 41; ++k) {
    const double s = -2.0 + 0.1 * k;
    const double d2 = 2 * (0.5 - s) * (0.5 - s) + (-0.5 - s) * (-0.5 - s);
    expected += std::exp(-2.0 * d2 / 0.01);
  }
  EXPECT_NEAR(net.SquaredNorm(off), expected, 1e-300);
  EXPECT_LT(net.SquaredNorm(off), 1e-50);
}

TEST(RbfNetwork, EvaluationDoesNotAllocate) {
  RbfNetwork net;
  ASSERT_EQ(net.Setup(Layout(3, RbfCentreLayout::kDiagonal, 41, -2.0, 2.0, 0.1)), Status::kSolved);
  Eigen::VectorXd phi(41), w = Eigen::VectorXd::Ones(41);
  const double z[3] = {0.1, 0.2, 0.3};
  double sink = 0.0;
  const long before = concord::testing::AllocationCount();
  for (int k = 0; k < 100; ++k) {
    net.Evaluate(z, phi);
    sink += net.SquaredNorm(z) + net.Output(w, z) + phi[3];
  }
  const long after = concord::testing::AllocationCount();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
  // The counter itself works: an operator new is seen (the malloc side is
  // checked in ismc_scaled_consensus_controller_test.cc).
  auto owned = std::make_unique<double[]>(1000);
  EXPECT_GT(concord::testing::AllocationCount(), after);
  EXPECT_EQ(owned[999], 0.0);
}

TEST(RbfNetwork, RejectsBadOptionsWithTheField) {
  RbfNetwork net;
  std::string why;
  EXPECT_EQ(net.Setup(Layout(3, RbfCentreLayout::kDiagonal, 41, -2.0, 2.0, 0.0), &why), Status::kInvalidInput);
  EXPECT_NE(why.find("width"), std::string::npos) << why;
  EXPECT_FALSE(net.is_set_up());
  // A full grid of 41³ nodes is allowed (68921 nodes), but not beyond the guard.
  EXPECT_EQ(net.Setup(Layout(3, RbfCentreLayout::kGrid, 41, -2.0, 2.0, 0.1), &why), Status::kSolved);
  EXPECT_EQ(net.node_count(), 68921);
  RbfNetworkOptions guarded = Layout(3, RbfCentreLayout::kGrid, 41, -2.0, 2.0, 0.1);
  guarded.max_nodes = 1000;
  EXPECT_EQ(net.Setup(guarded, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("max_nodes"), std::string::npos) << why;
  RbfNetworkOptions o = Layout(2, RbfCentreLayout::kDiagonal, 5, -2.0, 2.0, 0.1);
  o.widths = Eigen::VectorXd::Ones(4);
  EXPECT_EQ(net.Setup(o, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("widths"), std::string::npos) << why;
  o.widths.resize(0);
  o.layout = RbfCentreLayout::kList;
  o.centres = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_EQ(net.Setup(o, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("expects a finite matrix of size 2×q"), std::string::npos) << why;
}

}  // namespace
}  // namespace concord::online
