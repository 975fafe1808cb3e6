// `concord riccati FILE.json [--json]`: solves one CARE or DARE given in the
// format of tests/data/riccati/ (`kind`, `A`, `B`, `Q`, `R`, optional `S`,
// `E`). Every other field is metadata and ignored, except `n` and `m`, which
// must agree with the matrices. Complex matrices ({"re": …, "im": …}) are
// rejected as bad input: "complex matrices are not supported".

#include <Eigen/Core>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command.h"
#include "concord/design/riccati.h"
#include "concord/models/status.h"
#include "concord/problems/command_line_contract.h"
#include "concord/problems/input_error.h"
#include "concord/problems/problem.h"

namespace concord::tool {
namespace {

struct RiccatiArgs {
  std::string file;
};

using problems::InputError;

bool IsComplex(const nlohmann::json& j) {
  if (j.is_object()) return true;
  if (j.is_array())
    for (const auto& e : j)
      if (IsComplex(e)) return true;
  return false;
}

Eigen::MatrixXd ReadMatrix(const nlohmann::json& doc, const std::string& key) {
  const nlohmann::json& j = doc.at(key);
  if (IsComplex(j)) throw InputError("field '" + key + "': complex matrices are not supported");
  if (!j.is_array() || j.empty() || !j[0].is_array())
    throw InputError("field '" + key + "': expected a non-empty list of rows (list of lists of numbers)");
  const size_t rows = j.size(), cols = j[0].size();
  Eigen::MatrixXd M(rows, cols);
  for (size_t i = 0; i < rows; ++i) {
    if (!j[i].is_array() || j[i].size() != cols)
      throw InputError("field '" + key + "': row " + std::to_string(i) + " has " +
                       std::to_string(j[i].is_array() ? j[i].size() : 0) + " entries, row 0 has " +
                       std::to_string(cols));
    for (size_t k = 0; k < cols; ++k) {
      if (!j[i][k].is_number())
        throw InputError("field '" + key + "': entry (" + std::to_string(i) + ", " + std::to_string(k) +
                         ") is not a number");
      M(i, k) = j[i][k].get<double>();
    }
  }
  return M;
}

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
int Run(const RiccatiArgs& args, const CommonOptions& common) {
  std::ifstream in(args.file);
  if (!in) throw InputError("cannot open '" + args.file + "'");
  nlohmann::json doc;
  try {
    in >> doc;
  } catch (const nlohmann::json::exception& e) {
    throw InputError("'" + args.file + "' is not valid JSON: " + e.what());
  }
  if (!doc.is_object()) throw InputError("'" + args.file + "': expected a JSON object");
  for (const char* key : {"kind", "A", "B", "Q", "R"})
    if (!doc.contains(key)) throw InputError(std::string("missing field '") + key + "'");
  if (!doc["kind"].is_string() || (doc["kind"] != "care" && doc["kind"] != "dare"))
    throw InputError("field 'kind': expected \"care\" or \"dare\", got " + doc["kind"].dump());
  const bool discrete = doc["kind"] == "dare";
  const Eigen::MatrixXd A = ReadMatrix(doc, "A"), B = ReadMatrix(doc, "B"), Q = ReadMatrix(doc, "Q"),
                        R = ReadMatrix(doc, "R");
  const Eigen::MatrixXd S = doc.contains("S") && !doc["S"].is_null() ? ReadMatrix(doc, "S") : Eigen::MatrixXd();
  const Eigen::MatrixXd E = doc.contains("E") && !doc["E"].is_null() ? ReadMatrix(doc, "E") : Eigen::MatrixXd();
  for (const auto& [key, value] : {std::pair<const char*, Eigen::Index>{"n", A.rows()}, {"m", B.cols()}}) {
    if (!doc.contains(key)) continue;
    if (!doc[key].is_number_integer() || doc[key].get<long long>() != value)
      throw InputError(std::string("field '") + key + "' = " + doc[key].dump() + " disagrees with the matrices (" +
                       std::to_string(value) + ")");
  }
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
                       auto* sub =
                           app.add_subcommand("riccati", "Solve a CARE/DARE given as JSON (kind, A, B, Q, R, S, E)");
                       AddCommonOptions(sub, common);
                       auto args = std::make_shared<RiccatiArgs>();
                       sub->add_option("FILE", args->file, "Riccati case (JSON)")->required();
                       return std::function<int()>([args, &common]() -> int { return Run(*args, common); });
                     }});

}  // namespace
}  // namespace concord::tool
