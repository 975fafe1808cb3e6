// concord inspect PROBLEM.yaml [--json] [--set path=value]…: loads and
// validates a problem file and prints what it holds.

#include <iostream>
#include <memory>

#include "command.h"
#include "concord/problems/inspect.h"
#include "concord/problems/problem_format.h"
#include "concord/problems/problem_loader.h"

namespace concord::tool {
namespace {

struct InspectArgs {
  std::string file;
  bool schema_markdown = false;
};

const bool kRegistered = RegisterCommand(
    {"inspect", 20, [](CLI::App& app, CommonOptions& common) {
       auto* sub =
           app.add_subcommand("inspect", "Load and validate a problem file; print agents, graph, checks, spectra");
       AddCommonOptions(sub, common);
       auto args = std::make_shared<InspectArgs>();
       sub->add_option("PROBLEM", args->file, "problem file (YAML or JSON)");
       sub->add_flag("--format-reference", args->schema_markdown,
                     "Print the problem-file field reference (the generated part of docs/problem_format.md)");
       return std::function<int()>([args, &common]() -> int {
         common.input = args->file;
         if (args->schema_markdown) {
           std::cout << problems::ProblemFormatReference();
           return 0;
         }
         if (args->file.empty()) throw problems::InputError("inspect: a PROBLEM file is required");
         const problems::Problem problem = problems::LoadProblemFile(args->file, common.sets);
         const nlohmann::json facts = problems::InspectProblem(problem);
         if (common.json) {
           std::cout << facts.dump() << '\n';
         } else {
           std::cout << problems::InspectText(facts);
         }
         return 0;
       });
     }});

}  // namespace
}  // namespace concord::tool
