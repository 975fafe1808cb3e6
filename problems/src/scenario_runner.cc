#include "concord/problems/scenario_runner.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "concord/problems/input_error.h"
#include "concord/problems/interrupt.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/scenario_gains.h"
#include "concord/problems/scenario_registry.h"

namespace concord::problems {
namespace {

std::map<std::string, ScenarioKind>& Kinds() {
  static std::map<std::string, ScenarioKind> kinds;
  return kinds;
}

bool UsesGains(const ScenarioKind& kind, const Problem& p) {
  if (kind.gains == OfflineGains::kNone) return false;
  return kind.uses_gains ? kind.uses_gains(p) : true;
}

bool Definite(const ScenarioKind& kind, const nlohmann::json& s) {
  return kind.definite ? kind.definite(s) : s.at("completed").get<bool>() && s.at("finite").get<bool>();
}

bool ReportFinding(const ScenarioKind& kind, const nlohmann::json& s) {
  return kind.report_finding ? kind.report_finding(s) : Definite(kind, s);
}

std::string Title(const Problem& p) { return "Chapter " + std::to_string(p.chapter) + ": " + p.name; }

// A summary value by dotted name ("periodic.final_scaled_disagreement"), or null.
const nlohmann::json* Lookup(const nlohmann::json& s, const std::string& dotted) {
  const nlohmann::json* v = &s;
  size_t start = 0;
  while (true) {
    const size_t dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!v->is_object() || !v->contains(key)) return nullptr;
    v = &(*v)[key];
    if (dot == std::string::npos) return v;
    start = dot + 1;
  }
}

// The shared header (docs/results_format.md) over the chapter's keys.
void PutHeader(nlohmann::json& s, const Problem& p, const RunRecord& run, bool finite) {
  s["scenario"] = p.name;
  s["chapter"] = p.chapter;
  s["controller_kind"] = p.controller_kind;
  s["status"] = run.failure ? models::RunStatusWord(run.failure->status) : "completed";
  s["completed"] = run.completed;
  s["finite"] = run.completed && finite;
  s["horizon_s"] = run.horizon_s;
  s["t_reached_s"] = run.t_reached_s;
  s["wall_time_s"] = run.wall_time_s;
  // A chapter may add details to its failure object (e.g. the last finite state).
  const nlohmann::json f = RunFailureJson(run.failure);
  if (f.is_object() && s.contains("failure") && s["failure"].is_object()) {
    for (const auto& item : f.items()) s["failure"][item.key()] = item.value();
  } else {
    s["failure"] = f;
  }
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The in-process design for a kind with offline gains (as `concord design`).
DesignOutcome DesignInProcess(const Problem& p, ProgressReporter* progress) {
  const Designer* designer = FindDesigner(p.controller_kind);
  if (designer == nullptr) throw std::runtime_error("no designer registered for " + p.controller_kind);
  if (progress != nullptr) progress->Begin("design " + p.name);
  DesignRequest req;
  req.problem = &p;
  DesignOutcome d = (*designer)(req);
  if (progress != nullptr) progress->End();
  return d;
}

std::string TextOf(const ScenarioKind& kind, const nlohmann::json& s) {
  return kind.text ? kind.text(s) : s.value("scenario", "") + ": " + s.value("status", "");
}

}  // namespace

nlohmann::json RunFailureJson(const std::optional<models::RunFailure>& f) {
  if (!f) return nullptr;
  return {{"status", models::RunStatusWord(f->status)},
          {"time_s", FiniteOrNull(f->time_s)},
          {"agent", f->agent >= 0 ? nlohmann::json(f->agent + 1) : nlohmann::json(nullptr)},
          {"reason", f->reason}};
}

const std::vector<std::string>& SummaryHeaderKeys() {
  static const std::vector<std::string> keys = {"scenario", "chapter",   "controller_kind", "status",      "completed",
                                                "finite",   "horizon_s", "t_reached_s",     "wall_time_s", "failure"};
  return keys;
}

ScenarioOutcome RunScenario(const ScenarioKind& kind, const ScenarioRequest& request) {
  if (request.problem == nullptr || request.recorder == nullptr)
    throw std::invalid_argument("RunScenario: a problem and a recorder are required");
  const Problem& p = *request.problem;
  ProgressReporter* progress = request.progress;
  const auto t0 = std::chrono::steady_clock::now();
  ScenarioOutcome out;
  RunRecord run;
  run.horizon_s = p.time.horizon_s;

  // 1. The offline gains.
  ScenarioInputs inputs;
  inputs.problem = &p;
  gains::IsmcGains ismc;
  gains::LqrConsensusGains lqr;
  nlohmann::json design_report = nullptr;
  if (UsesGains(kind, p)) {
    if (!request.gains_text.empty()) {
      if (kind.gains == OfflineGains::kIsmc) ismc = ParseIsmcGainsText(p, request.gains_text);
      if (kind.gains == OfflineGains::kLqrConsensus) lqr = ParseLqrConsensusGainsText(p, request.gains_text);
      inputs.gains_source = "text";
    } else if (!request.gains_path.empty()) {
      if (kind.gains == OfflineGains::kIsmc) ismc = LoadIsmcGains(p, request.gains_path);
      if (kind.gains == OfflineGains::kLqrConsensus) lqr = LoadLqrConsensusGains(p, request.gains_path);
      inputs.gains_source = request.gains_path;
    } else {
      const DesignOutcome d = DesignInProcess(p, progress);
      design_report = d.report;
      if (d.gains.is_null() || InterruptRequested()) {
        run.failure = d.gains.is_null() ? models::RunFailure{models::RunStatus::kNoCertifiedDesign, 0.0, -1,
                                                             "the design found no certified gains; nothing simulated"}
                                        : models::RunFailure{models::RunStatus::kInterrupted, 0.0, -1,
                                                             "interrupted after the design; nothing simulated"};
        run.wall_time_s = Seconds(t0);
        nlohmann::json& s = out.summary;
        PutHeader(s, p, run, false);
        s["design"] = design_report;
        out.text = p.name + ": " + models::RunStatusWord(run.failure->status) + " — " + run.failure->reason;
        request.recorder->Finish(s, out.text);
        out.exit_code = 1;
        return out;
      }
      if (kind.gains == OfflineGains::kIsmc) ismc = IsmcGainsFromDesign(p, d.gains);
      if (kind.gains == OfflineGains::kLqrConsensus) lqr = LqrConsensusGainsFromDesign(p, d.gains);
      inputs.gains_source = "design_in_process";
    }
    if (kind.gains == OfflineGains::kIsmc) inputs.ismc_gains = &ismc;
    if (kind.gains == OfflineGains::kLqrConsensus) inputs.lqr_consensus_gains = &lqr;
  }
  // 2. A fresh scenario.
  const std::unique_ptr<Scenario> scenario = kind.make();
  scenario->Configure(inputs);

  // 3. The loop.
  if (progress != nullptr) progress->Begin("simulate " + p.name);
  if (SampledScenario* sampled = scenario->sampled()) {
    const long steps = sampled->steps();
    const long every = std::max(1L, steps / 100);
    for (long k = 0; k < steps; ++k) {
      if (InterruptRequested()) {
        run.failure = models::RunFailure{models::RunStatus::kInterrupted, static_cast<double>(k) * p.time.step_s, -1,
                                         "interrupted before the horizon"};
        break;
      }
      run.failure = sampled->Step(k);
      if (run.failure) break;
      run.steps_done = k + 1;
      if (progress != nullptr && (k + 1) % every == 0) progress->Update(static_cast<double>(k + 1) / steps);
    }
    sampled->Finish(run.steps_done);
    run.completed = !run.failure;
    run.t_reached_s = run.completed ? run.horizon_s : run.steps_done * p.time.step_s;
    if (run.failure && std::isfinite(run.failure->time_s)) run.t_reached_s = run.failure->time_s;
  } else if (ContinuousScenario* continuous = scenario->continuous()) {
    models::ClosedLoopIntegrationOptions o = continuous->IntegrationOptions();
    if (progress != nullptr) o.progress = [progress](double f) { progress->Update(f); };
    o.stop_requested = InterruptRequested;
    run.integration = models::IntegrateClosedLoop(*continuous, continuous->InitialState(), o);
    continuous->AfterIntegration(run.integration);
    run.completed = run.integration.completed;
    run.failure = run.integration.failure;
    run.t_reached_s = run.integration.t_reached;
  } else {
    throw std::logic_error("scenario of " + kind.controller_kind + " has neither a sampled nor a continuous loop");
  }
  if (progress != nullptr) progress->End();
  run.wall_time_s = Seconds(t0);

  // 4. The summary: the chapter's keys under the shared header.
  nlohmann::json& s = out.summary;
  s = scenario->Metrics(run);
  PutHeader(s, p, run, scenario->SignalsFinite());
  if (!inputs.gains_source.empty()) s["gains_source"] = inputs.gains_source;
  if (!design_report.is_null()) s["design"] = design_report;

  // 5. Files.
  scenario->Write(*request.recorder, run);
  out.text = TextOf(kind, s);
  request.recorder->Finish(s, out.text);
  out.exit_code = Definite(kind, s) ? 0 : 1;
  return out;
}

void CheckScenarioProblem(const Problem& p) {
  const ScenarioKind* kind = FindScenario(p.controller_kind);
  if (kind == nullptr) return;
  if (kind->check) {
    kind->check(p);
  } else if (kind->gains == OfflineGains::kNone && kind->make) {
    ScenarioInputs inputs;
    inputs.problem = &p;
    kind->make()->Configure(inputs);
  }
}

const ScenarioKind* FindScenario(const std::string& controller_kind) {
  const auto it = Kinds().find(controller_kind);
  return it == Kinds().end() ? nullptr : &it->second;
}

bool RegisterScenario(ScenarioKind kind) {
  const std::string name = kind.controller_kind;
  Kinds()[name] = std::move(kind);
  const ScenarioKind* k = &Kinds()[name];
  RegisterSimulator(name, [k](const SimulateRequest& r) {
    FolderRecorder recorder(r.out_dir, Title(*r.problem), r.problem->output.at("figures").get<bool>(), r.series_format);
    ScenarioRequest req;
    req.problem = r.problem;
    req.gains_path = r.gains_path;
    req.recorder = &recorder;
    req.progress = r.progress;
    const ScenarioOutcome o = RunScenario(*k, req);
    SimulateOutcome out;
    out.exit_code = o.exit_code;
    out.summary = o.summary;
    out.text = o.text;
    return out;
  });
  RegisterReportSection(
      name,
      {k->report_title, [k](const ReportContext& ctx) {
         const Problem& p = *ctx.problem;
         ReportSection sec;
         sec.title = "Chapter " + std::to_string(p.chapter) + " (" + p.name + "): " + k->report_title;
         const std::vector<ScenarioVariant> variants = k->variants ? k->variants(p) : std::vector<ScenarioVariant>{};
         struct Done {
           std::string name, caption;
           nlohmann::json summary;
         };
         std::vector<Done> runs;
         // The nominal run: the simulation section's, when it ran (no second run).
         if (ctx.simulation_summary != nullptr) {
           runs.push_back({k->nominal_name, k->nominal_caption, *ctx.simulation_summary});
           sec.links.push_back("simulation/index.html");
         } else {
           FolderRecorder recorder(ctx.scenario_dir / k->nominal_name, Title(p), p.output.at("figures").get<bool>());
           ScenarioRequest req{&p, ctx.gains_path, "", &recorder, ctx.progress};
           runs.push_back({k->nominal_name, k->nominal_caption, RunScenario(*k, req).summary});
           for (const std::string& f : recorder.files())
             (f.ends_with(".svg") ? sec.figures : sec.links).push_back(k->nominal_name + "/" + f);
         }
         for (const ScenarioVariant& v : variants) {
           const Problem q = v.apply(p);
           FolderRecorder recorder(ctx.scenario_dir / v.name, Title(q) + " (" + v.caption + ")",
                                   q.output.at("figures").get<bool>());
           ScenarioRequest req{&q, ctx.gains_path, "", &recorder, ctx.progress};
           runs.push_back({v.name, v.caption, RunScenario(*k, req).summary});
           for (const std::string& f : recorder.files())
             (f.ends_with(".svg") ? sec.figures : sec.links).push_back(v.name + "/" + f);
         }
         std::ostringstream html;
         const nlohmann::json& nominal = runs.front().summary;
         const nlohmann::json* design = ctx.design_report != nullptr
                                            ? ctx.design_report
                                            : (nominal.contains("design") ? &nominal["design"] : nullptr);
         if (k->report_notes) html << k->report_notes(p, nominal, design);
         if (k->report_figures)
           for (const std::string& f : k->report_figures(p, design, ctx.scenario_dir)) sec.figures.push_back(f);
         bool all = true;
         for (const Done& d : runs) {
           const std::string prefix = variants.empty() ? "" : d.name + ".";
           for (const std::string& key : k->report_metrics)
             if (const nlohmann::json* v = Lookup(d.summary, key)) sec.metrics[prefix + key] = *v;
           html << "<p><b>" << HtmlEscape(d.caption) << ":</b> " << HtmlEscape(TextOf(*k, d.summary)) << "</p>\n";
           all = all && ReportFinding(*k, d.summary);
         }
         sec.html = html.str();
         sec.exit_code = all ? 0 : 1;
         return sec;
       }});
  return true;
}

}  // namespace concord::problems
