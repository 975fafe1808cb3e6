// `concord identify hysteresis DATA.csv [--json]`: fits the backlash-like
// hysteresis (3.2) parameters a, c, H and u(0) to a logged record (columns
// t, omega, u) by nonlinear least squares (design/hysteresis_identification.h).
// Exit 0 when the fit converged, 1 otherwise, 2 for bad input.

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.h"
#include "concord/design/hysteresis_identification.h"
#include "concord/problems/input_error.h"

namespace concord::tool {
namespace {

struct IdentifyArgs {
  std::string file;
  std::vector<double> initial;  // a, c, H (optional)
};

int RunIdentifyHysteresis(const IdentifyArgs& args, CommonOptions& common) {
  common.input = args.file;
  if (!common.sets.empty())
    throw problems::InputError::At("--set",
                                   "--set does not apply to identify hysteresis (a CSV record has no "
                                   "settable fields)");
  const design::HysteresisRecord rec = design::ReadHysteresisRecordCsv(args.file);
  design::HysteresisIdentificationOptions o;
  if (!args.initial.empty()) {
    if (args.initial.size() != 3) throw problems::InputError::At("--initial", "--initial expects three numbers a,c,H");
    o.initial.a = args.initial[0];
    o.initial.c = args.initial[1];
    o.initial.H = args.initial[2];
  }
  const design::HysteresisIdentificationResult r = design::IdentifyBacklashHysteresis(rec.t, rec.omega, rec.u, o);
  const int code = r.status == Status::kSolved ? 0 : 1;
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  if (common.json) {
    nlohmann::json j;
    j["command"] = "identify hysteresis";
    j["file"] = args.file;
    j["status"] = r.status == Status::kSolved ? "converged" : std::string(StatusName(r.status));
    j["samples"] = r.samples;
    j["a"] = r.estimate.a;
    j["c"] = r.estimate.c;
    j["H"] = r.estimate.H;
    j["u0"] = r.estimate.u0;
    j["std"] = {{"a", number(r.standard_deviation[0])},
                {"c", number(r.standard_deviation[1])},
                {"H", number(r.standard_deviation[2])},
                {"u0", number(r.standard_deviation[3])}};
    j["covariance_available"] = r.covariance_available;
    j["initial_cost"] = r.initial_cost;
    j["final_cost"] = r.final_cost;
    j["residual_rms"] = r.residual_rms;
    j["iterations"] = r.iterations;
    j["solve_time_s"] = r.solve_time_s;
    j["c_greater_than_H"] = r.estimate.c > r.estimate.H;
    j["message"] = r.message;
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << "backlash-like hysteresis (3.2) fitted to " << r.samples << " samples of " << args.file << '\n'
              << r.Summary() << '\n'
              << "c > H (assumed after (3.2)): " << (r.estimate.c > r.estimate.H ? "yes" : "no") << '\n';
  }
  return code;
}

const bool kRegistered = RegisterCommand(
    {"identify", 60, [](CLI::App& app, CommonOptions& common) {
       auto* sub = app.add_subcommand("identify", "fit model parameters to logged data");
       sub->require_subcommand(1);
       auto* hyst =
           sub->add_subcommand("hysteresis", "fit a, c, H, u(0) of the backlash-like hysteresis (3.2) to DATA.csv");
       AddCommonOptions(hyst, common);
       auto args = std::make_shared<IdentifyArgs>();
       hyst->add_option("DATA", args->file, "CSV with columns t, omega, u (optional header line)")->required();
       hyst->add_option("--initial", args->initial, "starting point a c H (default 1 1 0)")
           ->expected(3)
           ->delimiter(',');
       return std::function<int()>([args, &common]() -> int { return RunIdentifyHysteresis(*args, common); });
     }});

}  // namespace
}  // namespace concord::tool
