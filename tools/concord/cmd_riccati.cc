// `concord riccati FILE.json [--json] [--set FIELD=VALUE]…`: solves one CARE
// or DARE given in the format of tests/data/riccati/, read and checked by
// problems/riccati_case.h (`kind`, `A`, `B`, `Q`, `R`, optional `S`, `E`;
// `--set` overrides them before the checks).

#include <Eigen/Core>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command.h"
#include "concord/design/riccati.h"
#include "concord/models/status.h"
#include "concord/problems/command_line_contract.h"
#include "concord/problems/problem.h"
#include "concord/problems/riccati_case.h"

namespace concord::tool {
namespace {

struct RiccatiArgs {
  std::string file;
};

nlohmann::json MatrixJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index k = 0; k < M.cols(); ++k) row.push_back(M(i, k));
    rows.push_back(row);
  }
  return rows;
}

// A double for JSON: non-finite values become null.
int Run(const RiccatiArgs& args, CommonOptions& common) {
  common.input = args.file;
  const problems::RiccatiCase c = problems::ReadRiccatiCaseFile(args.file, common.sets);
  const bool discrete = c.discrete;
  const Eigen::MatrixXd &A = c.A, &B = c.B, &Q = c.Q, &R = c.R, &S = c.S, &E = c.E;
  const design::RiccatiResult r = discrete ? design::SolveDiscreteAlgebraicRiccati(A, B, Q, R, S, E)
                                           : design::SolveContinuousAlgebraicRiccati(A, B, Q, R, S, E);
  if (common.json) {
    nlohmann::json out;
    out["status"] = std::string(problems::StatusWordRiccati(r.status));
    out["kind"] = discrete ? "dare" : "care";
    out["X"] = r.X.size() ? MatrixJson(r.X) : nlohmann::json(nullptr);
    out["K"] = r.K.size() ? MatrixJson(r.K) : nlohmann::json(nullptr);
    out["rel_residual"] = problems::FiniteOrNull(r.rel_residual);
    out["rel_residual_precision"] = r.extended_precision_residual ? "long double" : "double";
    out["backward_error"] = problems::FiniteOrNull(r.backward_error);
    out["accuracy_estimate"] = problems::FiniteOrNull(r.accuracy_estimate);
    if (discrete)
      out["closed_loop_spectral_radius"] = problems::FiniteOrNull(r.closed_loop_spectral_radius);
    else
      out["closed_loop_spectral_abscissa"] = problems::FiniteOrNull(r.closed_loop_spectral_abscissa);
    out["solve_time_s"] = r.solve_time_s;
    out["newton_iterations"] = r.newton_iterations;
    out["method"] = r.method;
    out["message"] = r.message;
    std::cout << out.dump() << '\n';
  } else {
    std::cout << r.Summary() << '\n';
    if (r.X.size()) std::cout << "X =\n" << r.X << '\n';
  }
  return problems::ExitCodeFor(r.status);
}

const bool kRegistered =
    RegisterCommand({"riccati", /*order=*/60, [](CLI::App& app, CommonOptions& common) {
                       auto* sub = app.add_subcommand(
                           "riccati", "Solve a CARE/DARE given as JSON (kind, A, B, Q, R, S, E; --set overrides them)");
                       AddCommonOptions(sub, common);
                       auto args = std::make_shared<RiccatiArgs>();
                       sub->add_option("FILE", args->file, "Riccati case (JSON)")->required();
                       return std::function<int()>([args, &common]() -> int { return Run(*args, common); });
                     }});

}  // namespace
}  // namespace concord::tool
