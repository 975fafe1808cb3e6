// Benchmark (not a test): the Chapter 2 LMI (2.19) solved in process by
// concord's SolveSdp and by SDPA 7.3's library (Debian libsdpa-dev, the
// in-process peer), on the same problem read from the same SDPA file, in the
// same run: status, iterations, objective, median wall time of R solves
// each, ratio concord / SDPA. Problem input to SDPA (its API calls) is inside
// SDPA's timed region, as reading the file is outside both.
//
//   bench_sdp_ch2_vs_sdpa [R=50] [FILE.dat-s ...]
//
// Default files: the (2.19) exports of tests/design/data/chapter2_grid
// at (ε, τ_M) = (0, 0.5), (0, 1) and (0.1, 0.5). SDPA is a benchmark-only
// dependency (README.md, "Building by hand"): this program is built only
// when CMake finds /usr/lib/libsdpa.a.
#include <sdpa_call.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "concord/design/sdp_solver.h"
#include "concord/design/sdpa_format.h"
#include "concord/problems/command_line_contract.h"

namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Outcome {
  std::string status;
  int iterations = 0;
  double objective = NAN;
  double wall_s = NAN;
};

Outcome RunSdpa(const concord::design::SdpProblem& p) {
  Outcome o;
  const auto t0 = Clock::now();
  SDPA s;
  s.setParameterType(SDPA::PARAMETER_DEFAULT);
  s.setDisplay(nullptr);
  s.setResultFile(nullptr);
  s.setNumThreads(1);
  s.inputConstraintNumber(p.num_variables());
  s.inputBlockNumber(p.num_blocks());
  for (int b = 0; b < p.num_blocks(); ++b) {
    const int n = p.block_sizes[b];
    s.inputBlockSize(b + 1, n);
    s.inputBlockType(b + 1, n < 0 ? SDPA::LP : SDPA::SDP);
  }
  s.initializeUpperTriangleSpace();
  for (int i = 0; i < p.num_variables(); ++i) s.inputCVec(i + 1, p.c(i));
  for (int k = 0; k <= p.num_variables(); ++k) {
    for (const concord::design::SdpEntry& e : p.F[k].entries) {
      s.inputElement(k, e.block + 1, e.row + 1, e.col + 1, e.value);
    }
  }
  s.initializeUpperTriangle();
  s.initializeSolve();
  s.solve();
  o.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  char phase[64];
  s.getPhaseString(phase);
  o.status = phase;
  o.iterations = s.getIteration();
  o.objective = s.getPrimalObj();
  s.terminate();
  return o;
}

Outcome RunConcord(const concord::design::SdpProblem& p) {
  Outcome o;
  const auto t0 = Clock::now();
  const concord::design::SdpResult r = concord::design::SolveSdp(p);
  o.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  o.status = std::string(concord::problems::StatusWordSdp(r.status));
  o.iterations = r.iterations;
  o.objective = r.primal_objective;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 50;
  std::vector<std::string> files;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (k == 1 && std::all_of(a.begin(), a.end(), ::isdigit)) {
      reps = std::max(1, std::atoi(a.c_str()));
    } else {
      files.push_back(a);
    }
  }
  if (files.empty()) {
    const std::string dir = std::string(CONCORD_SOURCE_DIR) + "/tests/design/data/chapter2_grid/";
    files = {dir + "lmi219_eps0_tau0.5.dat-s", dir + "lmi219_eps0_tau1.dat-s", dir + "lmi219_eps0.1_tau0.5.dat-s"};
  }
  std::printf("concord SolveSdp vs SDPA %s library, in process, median wall time of %d solves each\n", "7.3", reps);
  std::printf("%-28s | %-12s %5s %14s %10s | %-8s %5s %14s %10s | %7s\n", "problem", "concord", "iters", "objective",
              "wall_ms", "sdpa", "iters", "objective", "wall_ms", "ratio");
  for (const std::string& f : files) {
    const concord::design::SdpProblem p = concord::design::ReadSdpaFile(f);
    std::vector<double> tc, ts;
    Outcome c, s;
    for (int r = 0; r < reps; ++r) {
      c = RunConcord(p);
      tc.push_back(c.wall_s);
      s = RunSdpa(p);
      ts.push_back(s.wall_s);
    }
    const double wc = Median(tc), ws = Median(ts);
    const std::string name = f.substr(f.find_last_of('/') + 1);
    std::printf("%-28s | %-12s %5d %14.8g %10.3f | %-8s %5d %14.8g %10.3f | %7.2f\n", name.c_str(), c.status.c_str(),
                c.iterations, c.objective, 1e3 * wc, s.status.c_str(), s.iterations, s.objective, 1e3 * ws, wc / ws);
    std::fflush(stdout);
  }
  return 0;
}
