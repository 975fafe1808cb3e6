// concord simulate PROBLEM.yaml [--gains GAINS.json] --out DIR [--format csv|mat] [--json] [--set …]:
// runs the online controllers on the problem, dispatched to the simulator
// that chapter code registered (problems/scenario_registry.h). Without
// --gains the simulator runs the design first, in process. --format picks
// how the results folder holds the time series: CSV files (the default) or
// MAT files (docs/results_format.md).

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "command.h"
#include "concord/design/gains_mat_writer.h"
#include "concord/io/input_error.h"
#include "concord/io/output_folder.h"
#include "concord/problems/interrupt.h"
#include "concord/problems/problem_loader.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/scenario_registry.h"

namespace concord::tool {
namespace {

struct SimulateArgs {
  std::string file;
  std::string gains;
  std::string out;
  std::string format = "csv";
};

const bool kRegistered = RegisterCommand(
    {"simulate", 40, [](CLI::App& app, CommonOptions& common) {
       auto* sub = app.add_subcommand("simulate", "Run the online controllers on a problem; write a results folder");
       AddCommonOptions(sub, common);
       auto args = std::make_shared<SimulateArgs>();
       sub->add_option("PROBLEM", args->file, "problem file (YAML or JSON)")->required();
       sub->add_option("--gains", args->gains, "gains file from `concord design -o` (default: design in process)");
       sub->add_option("--out", args->out, "results folder (CSV, summary.json, SVG figures, index.html)")->required();
       sub->add_option("--format", args->format,
                       "time series as csv (default) or mat (MAT v5 files: t, the series, its column names)");
       return std::function<int()>([args, &common]() -> int {
         common.input = args->file;
         problems::SeriesFormat series_format = problems::SeriesFormat::kCsv;
         if (!problems::ParseSeriesFormat(args->format, &series_format))
           throw io::InputError("--format", "must be one of csv, mat", "'" + args->format + "'");
         problems::InstallInterruptHandler();  // SIGINT: a consistent folder whose summary says interrupted
         const problems::Problem problem = problems::LoadProblemFile(args->file, common.sets);
         const problems::Simulator* simulator = problems::FindSimulator(problem.controller_kind);
         if (simulator == nullptr) {
           const problems::ControllerKind* kind = problems::FindControllerKind(problem.controller_kind);
           std::string message = "controller kind '" + problem.controller_kind + "' has no simulator yet";
           if (kind != nullptr && kind->simulate_issue > 0)
             message += " (issue #" + std::to_string(kind->simulate_issue) + ")";
           std::cerr << "concord simulate: " << message << '\n';
           if (common.json)
             std::cout << nlohmann::json{{"controller_kind", problem.controller_kind},
                                         {"status", "not_implemented"},
                                         {"message", message}}
                              .dump()
                       << '\n';
           return 1;
         }
         if (!args->gains.empty() && !std::ifstream(args->gains))  // before the results folder is made
           throw io::InputError::At(args->gains, "cannot read the gains file '" + args->gains + "'");
         if (design::IsMatFilePath(args->gains))  // `design -o X.mat` exports; the reader reads the JSON file
           throw io::InputError::At(args->gains, "--gains " + args->gains +
                                                     ": a MAT gains file is an export for other tools; --gains "
                                                     "reads the JSON gains file (concord design -o gains.json)");
         io::CreateOutputFolder(args->out, "results folder");
         problems::ProgressReporter progress = problems::ProgressReporter::Automatic(common.json);
         problems::SimulateRequest request;
         request.problem = &problem;
         request.gains_path = args->gains;
         request.out_dir = args->out;
         request.series_format = series_format;
         request.json = common.json;
         request.progress = &progress;
         const problems::SimulateOutcome outcome = (*simulator)(request);
         progress.End();
         if (common.json) {
           std::cout << outcome.summary.dump() << '\n';
         } else if (!outcome.text.empty()) {
           std::cout << outcome.text << (outcome.text.back() == '\n' ? "" : "\n");
         } else {
           std::cout << outcome.summary.dump(2) << '\n';
         }
         return outcome.exit_code;
       });
     }});

}  // namespace
}  // namespace concord::tool
