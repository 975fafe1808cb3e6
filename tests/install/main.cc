// Uses the installed headers and libraries; exits non-zero when a number is off.
#include <concord/models/graph.h>
#include <concord/models/status.h>

#include <cmath>
#include <cstdio>

int main() {
  const concord::models::Graph ring = concord::models::MakeRing(6);
  const Eigen::VectorXcd ev = ring.LaplacianEigenvalues();
  // Analysis: {0, 1, 1, 3, 3, 4}.
  if (std::abs(ev[5].real() - 4.0) > 1e-12 || std::abs(ev[0].real()) > 1e-12) {
    std::fprintf(stderr, "unexpected spectrum\n");
    return 1;
  }
  if (concord::StatusName(concord::Status::kSolved) != "kSolved") return 1;
  std::printf("concord consumer: ring spectrum ok, lambda_max = %.3f\n", ev[5].real());
  return 0;
}
