// The centralized ZBF-QP (6.19)–(6.21) over all 2N inputs on the fixed scene
// of issue 6, N = 10, 100, 1000, 5000: cold (fresh solver: pattern, CHOLMOD
// analysis, factorisations) and warm along 20 steps (same solver, previous
// solution as start with the row multipliers carried by row pattern,
// online::CarryRowMultipliers; analysis reused while the neighbour pairs do
// not change, else the previous ordering; `--steps K` for another number of
// steps), tolerance 1e-9 relative (SparseQpOptions::tolerance). The scene
// moves with the centralized solution applied (zero-order hold, 0.01 s).
// Times: wall clock (SparseQpResult::solve_time_s) and process CPU time (on
// a shared machine the CPU time is the steadier figure). CHOLMOD 3's
// supernodal factorisation asks OpenMP for a fixed team of threads; on a
// loaded 2-core machine run with OMP_THREAD_LIMIT=1, else the spinning
// threads cost more than they give.
// Flags: --amd/--metis/--auto-ordering, --supernodal/--simplicial,
// --export-dir DIR (write the step-0 and last-step QPs there, kept: the
// committed scenes of tests/data/zbf_centralized), --centering-floor X,
// --warm-margin X, --crossover-tolerance X (the
// active-set solver's ProjectionQpOptions::crossover_tolerance), --no-cvxopt.
// The step-0 QPs are exported and solved by cvxopt's solvers.qp
// (bench/qp_cvxopt.py) in the same run, with time ratios (cvxopt's wall time
// over ours) and objective differences printed.
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "concord/online/projection_qp.h"
#include "concord/online/sparse_qp_components.h"
#include "zbf_bench_scene.h"

using namespace concord;

int main(int argc, char** argv) {
  std::vector<int> sizes;
  bool run_cvxopt = true;
  int steps = 20;
  online::SparseQpOptions opt;
  online::ProjectionQpOptions proj_opt;
  std::string export_dir;
  for (int k = 1; k < argc; ++k) {
    if (std::string(argv[k]) == "--supernodal") {
      opt.supernodal_factorization = true;
    } else if (std::string(argv[k]) == "--simplicial") {
      opt.supernodal_factorization = false;
    } else if (std::string(argv[k]) == "--metis") {
      opt.ordering = online::SparseQpOptions::Ordering::kMetis;
    } else if (std::string(argv[k]) == "--auto-ordering") {
      opt.ordering = online::SparseQpOptions::Ordering::kAuto;
    } else if (std::string(argv[k]) == "--amd") {
      opt.ordering = online::SparseQpOptions::Ordering::kAmd;
    } else if (std::string(argv[k]) == "--centering-floor" && k + 1 < argc) {
      opt.centering_floor = std::atof(argv[++k]);
    } else if (std::string(argv[k]) == "--warm-margin" && k + 1 < argc) {
      opt.warm_start_interior_margin = std::atof(argv[++k]);
    } else if (std::string(argv[k]) == "--crossover-tolerance" && k + 1 < argc) {
      proj_opt.crossover_tolerance = std::atof(argv[++k]);
    } else if (std::string(argv[k]) == "--export-dir" && k + 1 < argc) {
      export_dir = argv[++k];
    } else if (std::string(argv[k]) == "--no-cvxopt") {
      run_cvxopt = false;
    } else if (std::string(argv[k]) == "--steps" && k + 1 < argc) {
      steps = std::atoi(argv[++k]);
    } else {
      sizes.push_back(std::atoi(argv[k]));
    }
  }
  if (sizes.empty()) sizes = {10, 100, 1000, 5000};
  proj_opt.fallback = opt;  // the interior point inside the active-set solver runs with the same flags
  const std::string dir = export_dir.empty()
                              ? (std::filesystem::temp_directory_path() / "concord_bench_qp_centralized").string()
                              : export_dir;
  std::filesystem::create_directories(dir);
  struct Exported {
    int n;
    std::string file;
    double objective, time_s;
  };
  std::vector<Exported> exported;
  for (const int n : sizes) {
    bench::Scene s = bench::MakeScene(n, 11);
    online::ZbfQpController ctrl;
    if (ctrl.Setup(n, bench::SceneOptions(n)) != Status::kSolved) return 1;
    online::SparseQpSolver solver(opt);
    online::SparseQpResult prev;
    Eigen::SparseMatrix<double> prev_a;
    std::vector<double> warm_ms, warm_cpu_ms;
    double cold_cpu_ms = 0.0, warm_setup_ms = 0.0;
    std::vector<int> warm_it;
    int reused = 0, order_reused = 0, not_solved = 0;
    double cold_ms = 0.0, cold_setup_ms = 0.0, cold_it = 0;
    std::size_t rows0 = 0;
    double fnnz = 0.0;
    std::vector<Eigen::Vector2d> u(n);
    // The active-set projection solver (projection_qp.h) on the same QPs:
    // cold at step 0 (fresh solver), then warm from its own previous
    // solution; compared with the interior-point solution of each step.
    online::ProjectionQpSolver projector(proj_opt);
    online::ProjectionQpResult prev_proj;
    double proj_cold_ms = 0.0, proj_cold_cpu_ms = 0.0, proj_max_dx = 0.0, proj_max_df = 0.0;
    int proj_cold_sweeps = 0, proj_cold_ip_it = 0, proj_fallbacks = 0, proj_not_solved = 0, proj_max_active = 0;
    std::vector<double> proj_warm_ms, proj_warm_cpu_ms;
    std::vector<int> proj_warm_sweeps;
    for (int k = 0; k <= steps; ++k) {
      bench::Nominal(s);
      online::SparseQpProblem qp;
      if (!ctrl.AssembleCentralized(s.p, s.v, s.u_nom, qp)) return 1;
      online::SparseQpResult r;
      if (k == 0) {
        online::SparseQpSolver cold(opt);
        const double c0 = bench::CpuNow();
        r = cold.Solve(qp);
        cold_cpu_ms = (bench::CpuNow() - c0) * 1e3;
        cold_ms = r.solve_time_s * 1e3;
        cold_setup_ms = r.setup_time_s * 1e3;
        cold_it = r.iterations;
        rows0 = qp.A.rows();
        {
          const online::SparseQpComponents comp = online::FindSparseQpComponents(qp);
          std::size_t largest = 0;
          for (const auto& v : comp.variables) largest = std::max(largest, v.size());
          std::printf("  N = %d scene at step 0: %d connected components of the QP, the largest %zu variables\n", n,
                      comp.count, largest);
        }
        fnnz = r.factor_nonzeros;
        // Prime the trajectory solver with the same cold solve (not timed again).
        r = solver.Solve(qp);
        const std::string f = dir + "/zbf_centralized_n" + std::to_string(n) + ".qp";
        bench::WriteMmqp(qp, f, "zbf_centralized_n" + std::to_string(n));
        exported.push_back({n, f, r.objective, cold_ms * 1e-3});
      } else {
        // Rows come and go with the neighbour pairs: multipliers carried by
        // row pattern (online::CarryRowMultipliers).
        online::SparseQpWarmStart w{prev.x, online::CarryRowMultipliers(prev_a, prev.y, qp.A)};
        const double c0 = bench::CpuNow();
        r = solver.Solve(qp, &w);
        warm_cpu_ms.push_back((bench::CpuNow() - c0) * 1e3);
        warm_ms.push_back(r.solve_time_s * 1e3);
        warm_setup_ms += r.setup_time_s * 1e3;
        warm_it.push_back(r.iterations);
        reused += r.analysis_reused;
        order_reused += r.ordering_reused;
      }
      if (r.status != Status::kSolved) ++not_solved;
      if (k == steps && !export_dir.empty()) {
        const std::string name = "zbf_centralized_n" + std::to_string(n) + "_step" + std::to_string(k);
        bench::WriteMmqp(qp, dir + "/" + name + ".qp", name);
      }
      {
        online::ProjectionQpResult pr;
        const double c0 = bench::CpuNow();
        if (k == 0) {
          online::ProjectionQpSolver cold(proj_opt);
          pr = cold.Solve(qp);
          proj_cold_cpu_ms = (bench::CpuNow() - c0) * 1e3;
          proj_cold_ms = pr.solve_time_s * 1e3;
          proj_cold_sweeps = pr.active_set_iterations;
          proj_cold_ip_it = pr.interior_point_iterations;
          pr = projector.Solve(qp);  // prime the trajectory solver (not timed again)
        } else {
          online::SparseQpWarmStart w{prev_proj.x, online::CarryRowMultipliers(prev_a, prev_proj.y, qp.A)};
          pr = projector.Solve(qp, &w);
          proj_warm_cpu_ms.push_back((bench::CpuNow() - c0) * 1e3);
          proj_warm_ms.push_back(pr.solve_time_s * 1e3);
          proj_warm_sweeps.push_back(pr.active_set_iterations);
        }
        proj_fallbacks += pr.used_interior_point;
        proj_not_solved += pr.status != Status::kSolved;
        proj_max_active = std::max(proj_max_active, pr.active_rows);
        if (pr.status == Status::kSolved && r.status == Status::kSolved) {
          proj_max_dx = std::max(proj_max_dx, (pr.x - r.x).lpNorm<Eigen::Infinity>());
          proj_max_df =
              std::max(proj_max_df, std::abs(pr.objective - r.objective) / std::max(1.0, std::abs(r.objective)));
        }
        prev_proj = pr;
      }
      prev = r;
      prev_a = qp.A;
      for (int i = 0; i < n; ++i) u[i] = r.x.segment<2>(2 * i);
      bench::Advance(s, u);
    }
    double wm = 0.0, wi = 0.0, wc = 0.0;
    for (double t : warm_ms) wm += t;
    for (double t : warm_cpu_ms) wc += t;
    for (int t : warm_it) wi += t;
    const double nw = std::max<std::size_t>(1, warm_ms.size());
    wm /= nw, wc /= nw, wi /= nw;
    std::printf(
        "centralized ZBF-QP N = %d (%d vars, %zu rows, factor nnz %.0f): cold %.1f ms wall, %.1f ms CPU (%d it, setup "
        "%.1f ms); warm mean %.1f ms wall (p99 %.1f), %.1f ms CPU (p99 %.1f), %.1f it, setup %.1f ms wall, analysis "
        "reused %d/%d, "
        "ordering reused %d/%d; not kSolved %d\n",
        n, 2 * n, rows0, fnnz, cold_ms, cold_cpu_ms, static_cast<int>(cold_it), cold_setup_ms, wm,
        bench::Percentile(warm_ms, 0.99), wc, bench::Percentile(warm_cpu_ms, 0.99), wi, warm_setup_ms / nw, reused,
        steps, order_reused, steps, not_solved);
    {
      double pm = 0.0, pc = 0.0, ps = 0.0;
      for (double t : proj_warm_ms) pm += t;
      for (double t : proj_warm_cpu_ms) pc += t;
      for (int t : proj_warm_sweeps) ps += t;
      const double np = std::max<std::size_t>(1, proj_warm_ms.size());
      pm /= np, pc /= np, ps /= np;
      std::printf(
          "  active-set projection (projection_qp.h) N = %d: cold %.1f ms wall, %.1f ms CPU (%d interior-point "
          "iterations, %d sweeps); warm mean "
          "%.2f ms wall (p99 %.2f), %.2f ms CPU, %.1f sweeps; largest active set %d rows; steps that needed the "
          "interior point "
          "%d, not kSolved %d; against the interior point: max |dx|inf %.2e, max |df|/max(1,|f|) %.2e; ratio "
          "interior point/active set: cold %.1fx, warm %.1fx (wall)\n",
          n, proj_cold_ms, proj_cold_cpu_ms, proj_cold_ip_it, proj_cold_sweeps, pm,
          bench::Percentile(proj_warm_ms, 0.99), pc, ps, proj_max_active, proj_fallbacks, proj_not_solved, proj_max_dx,
          proj_max_df, cold_ms / proj_cold_ms, wm / std::max(pm, 1e-9));
      // Issue 23's goals (wall time, 1e-9): cold ≤ 2.5 / 50 / 500 ms and warm ≤
      // 0.5 / 10 / 100 ms at N = 100 / 1000 / 5000.
      const double goal_cold = n == 100 ? 2.5 : n == 1000 ? 50.0 : n == 5000 ? 500.0 : 0.0;
      const double goal_warm = n == 100 ? 0.5 : n == 1000 ? 10.0 : n == 5000 ? 100.0 : 0.0;
      if (goal_cold > 0.0)
        std::printf("  goals at N = %d: cold %.1f ms against <= %.1f (%s), warm %.2f ms against <= %.1f (%s)\n", n,
                    proj_cold_ms, goal_cold, proj_cold_ms <= goal_cold ? "met" : "NOT met", pm, goal_warm,
                    pm <= goal_warm ? "met" : "NOT met");
    }
    std::fflush(stdout);
  }
  if (!run_cvxopt) return 0;
  const std::string script = std::filesystem::path(__FILE__).parent_path().string() + "/qp_cvxopt.py";
  for (const char* mode : {"", "--tight"}) {
    for (const Exported& e : exported) {
      const std::string cmd = "/usr/bin/python3 " + script + " " + mode + " " + e.file;
      FILE* pipe = popen(cmd.c_str(), "r");
      char line[512];
      if (pipe == nullptr || fgets(line, sizeof line, pipe) == nullptr) {
        std::printf("cvxopt: no output for %s\n", e.file.c_str());
        if (pipe) pclose(pipe);
        continue;
      }
      pclose(pipe);
      std::istringstream ss(line);
      std::string name, status;
      double obj, t, viol;
      int it;
      ss >> name >> status >> obj >> t >> it >> viol;
      std::printf(
          "cvxopt solvers.qp %s N = %d: %s, %.3f ms, %d it, max violation %.2e; ratio cvxopt/ours (cold) "
          "%.1fx; |f_cvxopt − f_ours|/max(1,|f_ours|) %.2e\n",
          *mode ? "(tight)" : "(default)", e.n, status.c_str(), t * 1e3, it, viol, t / e.time_s,
          std::abs(obj - e.objective) / std::max(1.0, std::abs(e.objective)));
      std::fflush(stdout);
    }
  }
  return 0;
}
