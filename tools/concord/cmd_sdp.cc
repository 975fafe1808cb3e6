// `concord sdp FILE.dat-s [--json]`: solves an SDP in SDPA sparse format
// (SDPA primal convention: minimise cᵀy s.t. Σ y_i F_i − F_0 ⪰ 0).
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.h"
#include "concord/design/sdp_solver.h"
#include "concord/design/sdpa_format.h"
#include "concord/io/input_error.h"
#include "concord/models/status.h"
#include "concord/problems/command_line_contract.h"
#include "concord/problems/problem.h"

namespace concord::tool {
namespace {

struct SdpArgs {
  std::string file;
};

const bool kRegistered = RegisterCommand(
    {"sdp", 40, [](CLI::App& app, CommonOptions& common) {
       auto* sub =
           app.add_subcommand("sdp", "Solve an SDP in SDPA sparse format (.dat-s) with the barrier solver on Ipopt");
       AddCommonOptions(sub, common);
       auto args = std::make_shared<SdpArgs>();
       sub->add_option("FILE", args->file, "SDPA sparse file (.dat-s)")->required();
       return std::function<int()>([args, &common]() -> int {
         common.input = args->file;
         if (!common.sets.empty())
           throw io::InputError::At("--set",
                                    "--set does not apply to `concord sdp` (an SDPA file has no settable fields)");
         const design::SdpProblem problem = design::ReadSdpaFile(args->file);  // std::invalid_argument → exit 2
         const design::SdpResult r = design::SolveSdp(problem);
         const int code = problems::ExitCodeFor(r.status);
         if (common.json) {
           nlohmann::json j;
           j["status"] = std::string(problems::StatusWordSdp(r.status));
           j["objective"] = problems::FiniteOrNull(r.primal_objective);
           j["dual_objective"] = problems::FiniteOrNull(r.dual_objective);
           std::vector<double> x(r.y.data(), r.y.data() + r.y.size());
           j["x"] = x;
           if (r.dimacs_valid) {
             j["dimacs"] = std::vector<double>(r.dimacs.err, r.dimacs.err + 6);
           } else {
             j["dimacs"] = nullptr;
           }
           j["iterations"] = r.iterations;
           j["solve_time_s"] = r.solve_time_s;
           j["phase1_iterations"] = r.phase1_iterations;
           j["barrier_updates"] = r.outer_iterations;
           j["ipopt_status"] = r.ipopt_status_name;
           j["message"] = r.message;
           if (r.status == Status::kDualInfeasible) {
             const Eigen::VectorXd& d = r.dual_infeasibility_certificate;
             j["certificate"] = {{"kind", "dual_infeasible"},
                                 {"d", std::vector<double>(d.data(), d.data() + d.size())}};
           } else if (r.status == Status::kPrimalInfeasible) {
             nlohmann::json blocks = nlohmann::json::array();
             for (const Eigen::MatrixXd& B : r.primal_infeasibility_certificate) {
               nlohmann::json rows = nlohmann::json::array();
               for (Eigen::Index i = 0; i < B.rows(); ++i) {
                 rows.push_back(std::vector<double>(B.cols()));
                 for (Eigen::Index k = 0; k < B.cols(); ++k) rows.back()[k] = B(i, k);
               }
               blocks.push_back(rows);
             }
             j["certificate"] = {{"kind", "primal_infeasible"}, {"X", blocks}};
           }
           std::cout << j.dump() << '\n';
         } else {
           std::cout << problems::StatusWordSdp(r.status) << '\n' << r.Summary() << '\n';
         }
         return code;
       });
     }});

}  // namespace
}  // namespace concord::tool
