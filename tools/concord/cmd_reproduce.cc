// concord reproduce [--out DIR] [--problems DIR] [--only NAME[,NAME…]]… [--json] [--set …]:
// every shipped scenario — load, validate, inspect, then every registered
// design / simulation / report section — into DIR/index.html and
// DIR/summary.json (problems/reproduce.h).

#include <iostream>
#include <memory>

#include "command.h"
#include "concord/problems/interrupt.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/reproduce.h"

namespace concord::tool {
namespace {

struct ReproduceArgs {
  std::string out = "results";
  std::string problems;
  std::vector<std::string> only;
};

const bool kRegistered = RegisterCommand(
    {"reproduce", 10, [](CLI::App& app, CommonOptions& common) {
       auto* sub =
           app.add_subcommand("reproduce", "Run every thesis scenario and write a report with figures and metrics");
       AddCommonOptions(sub, common);
       auto args = std::make_shared<ReproduceArgs>();
       sub->add_option("--out", args->out, "report folder (default results/)");
       sub->add_option(
           "--problems", args->problems,
           "scenario folder (default: installed share/concord/problems, else the source tree's problems/data)");
       sub->add_option(
           "--only", args->only,
           "run only these scenarios (file stems; repeatable or comma-separated; an unknown name is bad input)");
       return std::function<int()>([args, &common]() -> int {
         problems::InstallInterruptHandler();  // SIGINT: the report as far as it got, marked interrupted
         problems::ProgressReporter progress = problems::ProgressReporter::Automatic(common.json);
         problems::ReproduceOptions options;
         options.out_dir = args->out;
         options.problems_dir = args->problems;
         options.sets = common.sets;
         options.only = args->only;
         options.progress = &progress;
         const problems::ReproduceResult result = problems::RunReproduce(options);
         if (common.json) {
           nlohmann::json j = result.summary;
           j["exit_code"] = result.exit_code;
           j["index_html"] = (options.out_dir / "index.html").string();
           std::cout << j.dump() << '\n';
         } else {
           for (const auto& s : result.summary["scenarios"]) {
             std::cout << s["file"].get<std::string>() << ": " << s["status"].get<std::string>();
             if (s.contains("sections"))
               for (const auto& sec : s["sections"]) {
                 std::cout << "; " << sec["title"].get<std::string>() << " " << sec["status"].get<std::string>();
                 if (sec["status"] == "not_implemented") std::cout << " (" << sec["message"].get<std::string>() << ")";
               }
             if (s.contains("error")) std::cout << ": " << s["error"].get<std::string>();
             std::cout << '\n';
           }
           std::cout << result.Summary() << "\nreport: " << (options.out_dir / "index.html").string() << '\n';
         }
         return result.exit_code;
       });
     }});

}  // namespace
}  // namespace concord::tool
