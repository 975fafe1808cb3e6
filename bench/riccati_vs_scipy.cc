// Riccati solvers against scipy on the real cases of tests/data/riccati/:
// time per case (median of 5 runs, 1 run for n > 200) for Concord and for
// scipy (/usr/bin/python3 with Debian's python3-scipy, timed by
// bench/riccati_vs_scipy.py in the same run on the same matrices), both
// relative residuals ‖Res‖_F/‖X‖_F (both solutions evaluated here, in long
// double), the time ratio scipy/Concord per case and its median.
// Usage: bench_riccati_vs_scipy [name ...]   (no names: all cases)

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/design/riccati.h"
#include "concord/problems/command_line_contract.h"

namespace {

using Mat = Eigen::MatrixXd;

bool IsComplex(const nlohmann::json& j) {
  if (j.is_object()) return true;
  if (j.is_array())
    for (const auto& e : j)
      if (IsComplex(e)) return true;
  return false;
}

Mat ToMatrix(const nlohmann::json& j) {
  Mat M(j.size(), j[0].size());
  for (size_t i = 0; i < j.size(); ++i)
    for (size_t k = 0; k < j[0].size(); ++k) M(i, k) = j[i][k].get<double>();
  return M;
}

// ‖Res(X)‖_F/‖X‖_F in long double, the same evaluator for both solvers'
// solutions (the double evaluation loses up to cond(R)·u, CAREX 2.2).
using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

double RelResidual(bool discrete, const Mat& Ad, const Mat& Bd, const Mat& Qd, const Mat& Rd, const Mat& Sd,
                   const Mat& Ed, const Mat& Xd) {
  const Eigen::Index n = Ad.rows(), m = Bd.cols();
  if (Xd.rows() != n || Xd.cols() != n) return std::nan("");
  const LMat A = Ad.cast<long double>(), B = Bd.cast<long double>(), Q = Qd.cast<long double>(),
             R = Rd.cast<long double>(), X = Xd.cast<long double>();
  const LMat E = Ed.size() ? LMat(Ed.cast<long double>()) : LMat::Identity(n, n);
  const LMat S = Sd.size() ? LMat(Sd.cast<long double>()) : LMat::Zero(n, m);
  LMat res;
  if (discrete) {
    const LMat M = A.transpose() * X * B + S;
    const LMat Rt = R + B.transpose() * X * B;
    res = A.transpose() * X * A - E.transpose() * X * E - M * Rt.partialPivLu().solve(M.transpose()) + Q;
  } else {
    const LMat M = E.transpose() * X * B + S;
    res = A.transpose() * X * E + E.transpose() * X * A - M * R.partialPivLu().solve(M.transpose()) + Q;
  }
  return static_cast<double>(res.norm() / X.norm());
}

std::string RunPython(const std::string& command) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe.get())) > 0) out.append(buf, n);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = std::filesystem::path(CONCORD_DATA_DIR) / "riccati";
  if (!std::filesystem::exists(dir)) {
    std::cerr << "missing " << dir << '\n';
    return 1;
  }
  std::vector<std::string> only(argv + 1, argv + argc);
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());

  std::string names;
  for (const auto& s : only) names += " '" + s + "'";
  const std::filesystem::path script = std::filesystem::path(__FILE__).parent_path() / "riccati_vs_scipy.py";
  const std::string py = RunPython("/usr/bin/python3 '" + script.string() + "' '" + dir.string() + "'" + names);
  nlohmann::json scipy = nlohmann::json::object();
  try {
    scipy = nlohmann::json::parse(py);
  } catch (const std::exception& e) {
    std::cerr << "scipy run failed: " << e.what() << '\n';
  }

  std::printf("%-20s %4s %4s %12s %12s %8s %11s %11s %s\n", "case", "n", "m", "concord_s", "scipy_s", "ratio",
              "concord_res", "scipy_res", "concord_status");
  double sum_c = 0, sum_s = 0;
  int faster = 0, compared = 0, better = 0, faster_and_better = 0;
  std::vector<double> ratios;
  for (const auto& path : files) {
    nlohmann::json j;
    std::ifstream(path) >> j;
    const std::string name = j["name"];
    if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
    bool cx = false;
    for (const char* k : {"A", "B", "Q", "R", "S", "E"})
      if (j.contains(k) && IsComplex(j[k])) cx = true;
    if (cx) continue;
    const Mat A = ToMatrix(j["A"]), B = ToMatrix(j["B"]), Q = ToMatrix(j["Q"]), R = ToMatrix(j["R"]);
    const Mat S = j.contains("S") ? ToMatrix(j["S"]) : Mat(), E = j.contains("E") ? ToMatrix(j["E"]) : Mat();
    const bool discrete = j["kind"] == "dare";
    const int runs = A.rows() > 200 ? 1 : 5;
    std::vector<double> times;
    concord::design::RiccatiResult r;
    for (int k = 0; k < runs; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      r = discrete ? concord::design::SolveDiscreteAlgebraicRiccati(A, B, Q, R, S, E)
                   : concord::design::SolveContinuousAlgebraicRiccati(A, B, Q, R, S, E);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(times.begin(), times.end());
    const double tc = times[times.size() / 2];
    double ts = std::nan(""), rs = std::nan("");
    const double rc = r.X.size() ? RelResidual(discrete, A, B, Q, R, S, E, r.X) : std::nan("");
    if (scipy.contains(name) && scipy[name].contains("time_s")) {
      ts = scipy[name]["time_s"];
      rs = RelResidual(discrete, A, B, Q, R, S, E, ToMatrix(scipy[name]["X"]));
      if (!std::isfinite(rs)) rs = std::numeric_limits<double>::infinity();
      sum_c += tc;
      sum_s += ts;
      ++compared;
      ratios.push_back(ts / tc);
      const bool at_least_as_accurate = rc <= std::max(rs, 1e-15);
      if (tc < ts) ++faster;
      if (at_least_as_accurate) ++better;
      if (tc < ts && at_least_as_accurate) ++faster_and_better;
    }
    std::printf("%-20s %4ld %4ld %12.3e %12.3e %8.2f %11.3e %11.3e %s\n", name.c_str(), static_cast<long>(A.rows()),
                static_cast<long>(B.cols()), tc, ts, ts / tc, rc, rs,
                std::string(concord::problems::StatusWordRiccati(r.status)).c_str());
  }
  std::sort(ratios.begin(), ratios.end());
  const double median_ratio = ratios.empty()      ? std::nan("")
                              : ratios.size() % 2 ? ratios[ratios.size() / 2]
                                                  : 0.5 * (ratios[ratios.size() / 2 - 1] + ratios[ratios.size() / 2]);
  std::printf(
      "\n%d cases compared (ratio = scipy_s / concord_s; residuals of both solutions in long double): Concord "
      "faster on %d, residual ≤ scipy's (or ≤ 1e-15) on %d, both on %d; median ratio %.2f; total time Concord "
      "%.3f s, scipy %.3f s (ratio %.2f)\n",
      compared, faster, better, faster_and_better, median_ratio, sum_c, sum_s, sum_s / sum_c);
  return 0;
}
