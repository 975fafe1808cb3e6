// Per-agent QP (6.24) timing on the fixed scene of issue 6: N = 1000 agents,
// 20 control steps; every agent's QP of every step is re-solved `kReps`
// times and timed, giving mean and p99 per QP. Then a sample of the same QPs
// is exported and solved by cvxopt's solvers.qp (/usr/bin/python3,
// bench/qp_cvxopt.py) in the same run: accuracy and time ratios.
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "concord/online/dense_qp2d.h"
#include "zbf_bench_scene.h"

using namespace concord;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 1000;
  const int steps = 20, kReps = 50;
  bench::Scene s = bench::MakeScene(n, 42);
  online::ZbfQpController ctrl;
  if (ctrl.Setup(n, bench::SceneOptions(n)) != Status::kSolved) {
    std::fprintf(stderr, "%s\n", ctrl.message().c_str());
    return 1;
  }
  struct Qp {
    Eigen::Vector2d u_nom;
    std::vector<Eigen::Vector2d> a;
    std::vector<double> b;
  };
  std::vector<Qp> qps;
  std::vector<Eigen::Vector2d> u(n);
  int fallbacks = 0;
  for (int k = 0; k < steps; ++k) {
    bench::Nominal(s);
    if (ctrl.Step(s.p, s.v, s.u_nom, u) != Status::kSolved) fallbacks += ctrl.stats().fallbacks;
    for (int i = 0; i < n; ++i) {
      std::span<const Eigen::Vector2d> a;
      std::span<const double> b;
      ctrl.AgentConstraints(i, s.p, s.v, a, b);
      qps.push_back({s.u_nom[i], {a.begin(), a.end()}, {b.begin(), b.end()}});
    }
    bench::Advance(s, u);
  }
  const Eigen::Vector2d box(1.0, 1.0);
  std::vector<double> t_us;
  t_us.reserve(qps.size());
  double sink = 0.0, total_rows = 0.0;
  int max_rows = 0, active = 0, infeasible = 0;
  std::vector<online::DenseQp2dResult> results(qps.size());
  const double t_all0 = bench::Now();
  for (std::size_t k = 0; k < qps.size(); ++k) {
    const Qp& q = qps[k];
    const double t0 = bench::Now();
    for (int r = 0; r < kReps; ++r) {
      const auto res = online::SolveDenseQp2d(q.u_nom, q.a, q.b, box);
      sink += res.u.x();
      if (r == 0) results[k] = res;
    }
    t_us.push_back((bench::Now() - t0) / kReps * 1e6);
    total_rows += q.a.size();
    max_rows = std::max(max_rows, static_cast<int>(q.a.size()));
    active += results[k].num_active > 0;
    infeasible += results[k].status != Status::kSolved;
  }
  const double t_all = bench::Now() - t_all0;
  double mean = 0.0;
  for (double t : t_us) mean += t;
  mean /= t_us.size();
  std::printf(
      "per-agent QP (6.24), fixed scene, N = %d, %d steps: %zu QPs, rows mean %.1f max %d, "
      "%d with active constraints, %d infeasible (fallback), controller fallbacks %d\n",
      n, steps, qps.size(), total_rows / qps.size(), max_rows, active, infeasible, fallbacks);
  std::printf("  exact 2-D solver: mean %.3f us, p50 %.3f us, p99 %.3f us per QP (%d repetitions each; total %.3f s)\n",
              mean, bench::Percentile(t_us, 0.5), bench::Percentile(t_us, 0.99), kReps, t_all);

  // cvxopt on a sample of the same QPs (every k-th, 200 in all).
  const std::string dir = (std::filesystem::temp_directory_path() / "concord_bench_qp_per_agent").string();
  std::filesystem::create_directories(dir);
  const int sample = 200;
  const std::size_t stride = std::max<std::size_t>(1, qps.size() / sample);
  std::vector<std::size_t> picked;
  std::string files;
  for (std::size_t k = 0; k < qps.size() && picked.size() < static_cast<std::size_t>(sample); k += stride) {
    const Qp& q = qps[k];
    online::SparseQpProblem p;
    p.P.resize(2, 2);
    p.P.setIdentity();
    p.q = -q.u_nom;
    p.r = 0.5 * q.u_nom.squaredNorm();
    const int m = static_cast<int>(q.a.size());
    std::vector<Eigen::Triplet<double>> t;
    p.l.resize(m + 2);
    p.u.resize(m + 2);
    for (int r = 0; r < m; ++r) {
      t.emplace_back(r, 0, q.a[r].x());
      t.emplace_back(r, 1, q.a[r].y());
      p.l[r] = -std::numeric_limits<double>::infinity();
      p.u[r] = q.b[r];
    }
    t.emplace_back(m, 0, 1.0);
    t.emplace_back(m + 1, 1, 1.0);
    p.l.tail(2).setConstant(-1.0);
    p.u.tail(2).setConstant(1.0);
    p.A.resize(m + 2, 2);
    p.A.setFromTriplets(t.begin(), t.end());
    const std::string f = dir + "/agent_" + std::to_string(k) + ".qp";
    bench::WriteMmqp(p, f, "agent_" + std::to_string(k));
    files += " " + f;
    picked.push_back(k);
  }
  const std::string script = std::filesystem::path(__FILE__).parent_path().string() + "/qp_cvxopt.py";
  for (const char* mode : {"", "--tight"}) {
    const std::string cmd = "/usr/bin/python3 " + script + " " + mode + files;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (pipe == nullptr) {
      std::printf("  cvxopt: could not run %s\n", cmd.c_str());
      continue;
    }
    char line[512];
    std::vector<double> cv_t;
    double max_rel = 0.0, ours_sum = 0.0;
    int k = 0, not_optimal = 0;
    while (fgets(line, sizeof line, pipe) != nullptr && k < static_cast<int>(picked.size())) {
      std::istringstream ss(line);
      std::string name, status;
      double obj, t, viol;
      int iters;
      ss >> name >> status >> obj >> t >> iters >> viol;
      const online::DenseQp2dResult& ours = results[picked[k]];
      const double f_ours = 0.5 * (ours.u - qps[picked[k]].u_nom).squaredNorm();
      if (status != "optimal") ++not_optimal;
      if (ours.status == Status::kSolved)
        max_rel = std::max(max_rel, std::abs(obj - f_ours) / std::max(1e-12, std::abs(f_ours) + 1e-9));
      cv_t.push_back(t * 1e6);
      ours_sum += t_us[picked[k]];
      ++k;
    }
    pclose(pipe);
    double cv_mean = 0.0;
    for (double t : cv_t) cv_mean += t;
    cv_mean /= std::max<std::size_t>(1, cv_t.size());
    std::printf(
        "  cvxopt solvers.qp %s on %d of the same QPs: mean %.1f us, p99 %.1f us per QP; "
        "ratio cvxopt/exact (mean) %.0fx; max |f_cvxopt − f_exact|/(|f_exact|+1e-9) %.2e; %d not 'optimal'\n",
        *mode ? "(abstol 1e-10, reltol 1e-9, feastol 1e-10)" : "(default tolerances)", k, cv_mean,
        bench::Percentile(cv_t, 0.99), cv_mean / (ours_sum / std::max(1, k)), max_rel, not_optimal);
  }
  std::printf("  (checksum %.6f)\n", sink);
  return 0;
}
