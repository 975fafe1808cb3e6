// concord design PROBLEM.yaml [-o GAINS.json|GAINS.mat] [--export-sdpa FILE] [--json] [--set …]:
// offline synthesis for the problem's controller kind, dispatched to the
// designer that chapter code registered (problems/scenario_registry.h).
// -o writes the gains file: JSON, or a MAT file when the name ends in .mat.

#include <iostream>
#include <memory>

#include "command.h"
#include "concord/problems/problem_loader.h"
#include "concord/problems/scenario_registry.h"

namespace concord::tool {
namespace {

struct DesignArgs {
  std::string file;
  std::string gains;
  std::string export_sdpa;
};

const bool kRegistered = RegisterCommand(
    {"design", 30, [](CLI::App& app, CommonOptions& common) {
       auto* sub = app.add_subcommand("design", "Offline synthesis of the controller gains for a problem file");
       AddCommonOptions(sub, common);
       auto args = std::make_shared<DesignArgs>();
       sub->add_option("PROBLEM", args->file, "problem file (YAML or JSON)")->required();
       sub->add_option(
           "-o,--output", args->gains,
           "write the gains file (JSON, with its certificate) here; a name ending in .mat writes a MAT file");
       sub->add_option("--export-sdpa", args->export_sdpa,
                       "write the SDP the design solved in SDPA sparse format (designers without an SDP refuse it)");
       return std::function<int()>([args, &common]() -> int {
         common.input = args->file;
         const problems::Problem problem = problems::LoadProblemFile(args->file, common.sets);
         const problems::Designer* designer = problems::FindDesigner(problem.controller_kind);
         if (designer == nullptr) {
           const problems::ControllerKind* kind = problems::FindControllerKind(problem.controller_kind);
           std::string message = "controller kind '" + problem.controller_kind + "' has no designer yet";
           if (kind != nullptr && kind->design_issue > 0)
             message += " (issue #" + std::to_string(kind->design_issue) + ")";
           if (kind != nullptr && kind->design_issue == 0)
             message += " (chapter " + std::to_string(kind->chapter) + "'s method designs nothing offline)";
           std::cerr << "concord design: " << message << '\n';
           if (common.json)
             std::cout << nlohmann::json{{"controller_kind", problem.controller_kind},
                                         {"status", "not_implemented"},
                                         {"message", message}}
                              .dump()
                       << '\n';
           return 1;
         }
         problems::DesignRequest request;
         request.problem = &problem;
         request.gains_path = args->gains;
         request.export_sdpa_path = args->export_sdpa;
         request.json = common.json;
         const problems::DesignOutcome outcome = (*designer)(request);
         if (common.json) {
           std::cout << outcome.report.dump() << '\n';
         } else if (!outcome.text.empty()) {
           std::cout << outcome.text << (outcome.text.back() == '\n' ? "" : "\n");
         } else {
           std::cout << outcome.report.dump(2) << '\n';
         }
         return outcome.exit_code;
       });
     }});

}  // namespace
}  // namespace concord::tool
