#include "concord/problems/reproduce.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "concord/io/atomic_file.h"
#include "concord/io/output_folder.h"
#include "concord/problems/inspect.h"
#include "concord/problems/interrupt.h"
#include "concord/problems/plot_explorer.h"
#include "concord/problems/problem_loader.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/results_writer.h"
#include "concord/problems/scenario.h"
#include "concord/problems/scenario_page.h"
#include "concord/problems/scenario_registry.h"
#include "concord/problems/thesis_claim.h"

#ifndef CONCORD_SOURCE_DIR
#define CONCORD_SOURCE_DIR ""
#endif

namespace concord::problems {

namespace fs = std::filesystem;

std::string ReproduceResult::Summary() const {
  std::ostringstream s;
  s << "reproduce: " << loaded << "/" << scenarios << " scenarios loaded, " << sections_run << " sections run ("
    << sections_failed << " without a definite answer), " << not_implemented << " not implemented yet";
  if (interrupted) s << "; interrupted (SIGINT): the scenarios after it did not run";
  return s.str();
}

fs::path DefaultProblemsDir() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("CONCORD_PROBLEMS_DIR"); env != nullptr && *env) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "concord" / "problems");
  if (std::string(CONCORD_SOURCE_DIR).size() > 0)
    candidates.push_back(fs::path(CONCORD_SOURCE_DIR) / "problems" / "data");
  for (const fs::path& c : candidates)
    if (fs::is_directory(c, ec)) return c;
  std::string tried;
  for (const fs::path& c : candidates) tried += (tried.empty() ? "" : ", ") + c.string();
  throw std::runtime_error("no problems folder found (tried " + tried + "); use --problems DIR");
}

std::vector<fs::path> ScenarioFiles(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))  // a missing input is bad input
    throw InputError::At(dir.string(), "cannot read the problems folder '" + dir.string() + "': not a folder");
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".yaml" || ext == ".yml" || ext == ".json")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

struct SectionRecord {
  std::string title;
  std::string status;  // "ok", "no_definite_answer", "invalid_input", "error", "not_implemented", "not_applicable"
  int exit_code = -1;
  nlohmann::json metrics;
  std::string message;
  std::string html;
  std::vector<std::string> figures;  // relative to the scenario folder
  std::vector<std::string> links;
  double seconds = 0.0;
};

nlohmann::json ToJson(const SectionRecord& r) {
  nlohmann::json j = {{"title", r.title}, {"status", r.status}};
  if (r.exit_code >= 0) j["exit_code"] = r.exit_code;
  if (!r.metrics.is_null()) j["metrics"] = r.metrics;
  if (!r.message.empty()) j["message"] = r.message;
  if (!r.figures.empty()) j["figures"] = r.figures;
  if (!r.links.empty()) j["links"] = r.links;
  if (r.exit_code >= 0) j["seconds"] = r.seconds;
  return j;
}

std::string StatusFor(int code) { return code == 0 ? "ok" : code == 2 ? "invalid_input" : "no_definite_answer"; }

template <typename F>
void Guarded(SectionRecord& rec, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    f();
  } catch (const InputError& e) {
    rec.exit_code = 2;
    rec.status = "invalid_input";
    rec.message = e.what();
  } catch (const std::invalid_argument& e) {
    rec.exit_code = 2;
    rec.status = "invalid_input";
    rec.message = e.what();
  } catch (const std::exception& e) {
    rec.exit_code = 1;
    rec.status = "error";
    rec.message = e.what();
  }
  rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<std::string> SvgFilesIn(const fs::path& dir, const std::string& prefix) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".svg") out.push_back(prefix + e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string NotImplemented(int issue) {
  return issue > 0 ? "not implemented yet (issue #" + std::to_string(issue) + ")" : "not implemented yet";
}

}  // namespace

ReproduceResult RunReproduce(const ReproduceOptions& options) {
  ReproduceResult result;
  const fs::path problems_dir = options.problems_dir.empty() ? DefaultProblemsDir() : options.problems_dir;
  const std::vector<fs::path> files = ScenarioFiles(problems_dir);
  // --only names file stems, repeated or comma-separated; an unknown one is bad input.
  std::vector<std::string> only;
  for (const std::string& o : options.only) {
    std::stringstream list(o);
    for (std::string name; std::getline(list, name, ',');)
      if (!name.empty()) only.push_back(name);
  }
  for (const std::string& name : only) {
    const bool known =
        std::any_of(files.begin(), files.end(), [&](const fs::path& f) { return f.stem().string() == name; });
    if (!known) {
      std::string names;
      for (const fs::path& f : files) names += (names.empty() ? "" : ", ") + f.stem().string();
      throw InputError::At("--only", "--only " + name + ": no scenario of that name in " + problems_dir.string() +
                                         " (known: " + names + ")");
    }
  }
  io::CreateOutputFolder(options.out_dir, "output folder");

  nlohmann::json scenarios = nlohmann::json::array();
  std::vector<IndexRow> rows;
  bool all_ok = true;
  for (const fs::path& file : files) {
    const std::string stem = file.stem().string();
    if (!only.empty() && std::find(only.begin(), only.end(), stem) == only.end()) continue;
    ++result.scenarios;
    nlohmann::json sj = {{"file", file.filename().string()}};
    if (InterruptRequested()) {
      // After a SIGINT: listed, not run; the report is written as far as it got.
      result.interrupted = true;
      all_ok = false;
      sj["status"] = "interrupted";
      sj["error"] = "not run: interrupted (SIGINT)";
      scenarios.push_back(sj);
      IndexRow row;
      row.name = stem;
      row.verdict = "interrupted";
      row.run = "not run: interrupted (SIGINT)";
      rows.push_back(row);
      continue;
    }
    Problem problem;
    try {
      problem = LoadProblemFile(file.string(), options.sets);
      // A scenario too slow for the report says so with output.reproduce_horizon_s;
      // an explicit --set time.* of the user wins.
      const bool user_time = std::any_of(options.sets.begin(), options.sets.end(),
                                         [](const std::string& s) { return s.rfind("time.", 0) == 0; });
      if (problem.output.contains("reproduce_horizon_s") && !user_time) {
        std::ostringstream set;
        set.precision(17);
        set << "time.horizon_s=" << problem.output["reproduce_horizon_s"].get<double>();
        std::vector<std::string> sets = options.sets;
        sets.push_back(set.str());
        problem = LoadProblemFile(file.string(), sets);
        sj["reproduce_horizon_s"] = problem.time.horizon_s;
      }
    } catch (const std::exception& e) {
      all_ok = false;
      sj["status"] = "invalid";
      sj["error"] = e.what();
      scenarios.push_back(sj);
      IndexRow row;
      row.name = stem;
      row.verdict = "invalid";
      row.run = std::string("invalid: ") + e.what();
      rows.push_back(row);
      continue;
    }
    ++result.loaded;
    const nlohmann::json facts = InspectProblem(problem);
    const fs::path scenario_dir = options.out_dir / problem.name;
    io::CreateOutputFolder(scenario_dir, "scenario folder");
    sj["name"] = problem.name;
    sj["status"] = "loaded";
    sj["chapter"] = problem.chapter;
    sj["controller_kind"] = problem.controller_kind;
    sj["inspect"] = facts;
    const ControllerKind* kind = FindControllerKind(problem.controller_kind);
    std::vector<SectionRecord> records;

    // design
    SectionRecord design;
    design.title = "design";
    std::string gains_file;
    if (const Designer* d = FindDesigner(problem.controller_kind); d != nullptr) {
      if (options.progress) options.progress->Begin(problem.name + ": design");
      Guarded(design, [&] {
        DesignRequest req;
        req.problem = &problem;
        req.gains_path = (scenario_dir / "gains.json").string();
        req.json = true;
        const DesignOutcome out = (*d)(req);
        design.exit_code = out.exit_code;
        design.status = StatusFor(out.exit_code);
        design.metrics = out.report;
        design.message = out.text;
        if (fs::exists(req.gains_path)) {
          gains_file = req.gains_path;
          design.links.push_back("gains.json");
        }
      });
      if (options.progress) options.progress->End();
    } else {
      design.status = kind && kind->design_issue == 0 ? "not_applicable" : "not_implemented";
      design.message = design.status == "not_applicable" ? "this method designs nothing offline"
                                                         : NotImplemented(kind ? kind->design_issue : 0);
    }
    records.push_back(design);

    // simulation
    SectionRecord sim;
    sim.title = "simulation";
    if (const Simulator* s = FindSimulator(problem.controller_kind); s != nullptr) {
      if (options.progress) options.progress->Begin(problem.name + ": simulate");
      Guarded(sim, [&] {
        SimulateRequest req;
        req.problem = &problem;
        req.gains_path = gains_file;
        req.out_dir = scenario_dir / "simulation";
        io::CreateOutputFolder(req.out_dir, "results folder");
        ProgressReporter silent(false);
        req.progress = options.progress ? options.progress : &silent;
        req.json = true;
        const SimulateOutcome out = (*s)(req);
        sim.exit_code = out.exit_code;
        sim.status = StatusFor(out.exit_code);
        sim.metrics = out.summary;
        sim.message = out.text;
        sim.figures = SvgFilesIn(req.out_dir, "simulation/");
        if (fs::exists(req.out_dir / "index.html")) sim.links.push_back("simulation/index.html");
        if (fs::exists(req.out_dir / "summary.json")) sim.links.push_back("simulation/summary.json");
        if (out.summary.contains("files") && out.summary["files"].is_array())
          for (const auto& f : out.summary["files"]) {
            const std::string name = f.is_string() ? f.get<std::string>() : std::string();
            if (name.ends_with(".csv") || name.ends_with(".js")) sim.links.push_back("simulation/" + name);
          }
      });
      if (options.progress) options.progress->End();
    } else {
      sim.status = "not_implemented";
      sim.message = NotImplemented(kind ? kind->simulate_issue : 0);
    }
    records.push_back(sim);

    // extra report sections
    for (const ReportSectionProvider& provider : FindReportSections(problem.controller_kind)) {
      SectionRecord rec;
      rec.title = provider.title;
      if (options.progress) options.progress->Begin(problem.name + ": " + provider.title);
      Guarded(rec, [&] {
        ReportContext ctx;
        ctx.problem = &problem;
        ctx.scenario_dir = scenario_dir;
        if (sim.metrics.is_object() && !sim.metrics.empty()) ctx.simulation_summary = &sim.metrics;
        if (design.metrics.is_object() && !design.metrics.empty()) ctx.design_report = &design.metrics;
        ctx.gains_path = gains_file;
        ProgressReporter silent(false);
        ctx.progress = options.progress ? options.progress : &silent;
        const ReportSection out = provider.run(ctx);
        rec.exit_code = out.exit_code;
        rec.status = StatusFor(out.exit_code);
        rec.metrics = out.metrics;
        rec.html = out.html;
        rec.figures = out.figures;
        rec.links = out.links;
      });
      if (options.progress) options.progress->End();
      records.push_back(rec);
    }

    nlohmann::json sections = nlohmann::json::array();
    std::string run_cell;
    for (const SectionRecord& r : records) {
      sections.push_back(ToJson(r));
      if (r.status == "not_implemented") ++result.not_implemented;
      if (r.exit_code >= 0) {
        ++result.sections_run;
        if (r.exit_code != 0) {
          ++result.sections_failed;
          all_ok = false;
        }
      }
      if (r.status != "ok" && r.status != "not_applicable")
        run_cell +=
            (run_cell.empty() ? "" : "; ") + r.title + ": " + (r.status == "not_implemented" ? r.message : r.status);
    }
    sj["sections"] = sections;

    // The verdicts on the thesis' claims, from the run's numbers.
    nlohmann::json run = {{"inspect", facts}};
    if (design.metrics.is_object() && !design.metrics.empty()) run["design"] = design.metrics;
    if (sim.metrics.is_object() && !sim.metrics.empty()) run["simulation"] = sim.metrics;
    const std::vector<ClaimVerdict> verdicts = JudgeClaims(ThesisClaimsOf(problem), run);
    sj["verdict"] = ScenarioVerdictWord(verdicts);
    sj["claims"] = nlohmann::json::array();
    for (const ClaimVerdict& v : verdicts) sj["claims"].push_back(v.ToJson());
    scenarios.push_back(sj);

    const ScenarioKind* scenario_kind = FindScenario(problem.controller_kind);
    ScenarioPage page;
    page.name = problem.name;
    page.title = "Chapter " + std::to_string(problem.chapter) + ": " +
                 (scenario_kind != nullptr ? scenario_kind->report_title : problem.controller_kind);
    page.description = problem.description;
    std::ostringstream facts_line;
    facts_line << "File " << file.filename().string() << "; " << problem.num_agents() << " agents ("
               << problem.model_kind << ", state " << problem.state_dim << ", input " << problem.input_dim << "); "
               << problem.time.steps << " steps of " << problem.time.step_s << " s (" << problem.time.horizon_s
               << " s); controller " << problem.controller_kind << ".";
    page.facts = facts_line.str();
    page.verdicts = verdicts;
    IndexRow row;
    if (scenario_kind != nullptr)
      for (const KeyNumber& k : scenario_kind->report_key_numbers) {
        const nlohmann::json* v = FindAtPath(run, k.path);
        if (v == nullptr) continue;  // a section that did not run, or an objective without it
        page.key_numbers.emplace_back(k, *v);
        if (k.headline) row.headline.emplace_back(k, *v);
      }
    for (const SectionRecord& r : records) {
      page.sections.push_back({r.title, r.status, r.message, r.html, r.metrics, r.figures, r.links});
      for (const std::string& f : r.figures) {
        const std::string data = f.substr(0, f.size() - std::string(".svg").size()) + ".plot.js";
        if (f.ends_with(".svg") && fs::exists(scenario_dir / data)) page.plot_data[f] = data;
      }
    }
    for (const std::string& f : sim.links)
      if (f.ends_with("swarm_data.js")) page.animations.push_back(f);
    nlohmann::json graph_facts = {{"laplacian_eigenvalues", facts["laplacian_eigenvalues"]},
                                  {"checks", facts["checks"]}};
    if (facts.contains("pinned_laplacian_eigenvalues"))
      graph_facts["pinned_laplacian_eigenvalues"] = facts["pinned_laplacian_eigenvalues"];
    page.graph = graph_facts;
    io::WriteFileAtomically(scenario_dir / "index.html", RenderScenarioPage(page));

    row.name = problem.name;
    row.link = problem.name + "/index.html";
    row.chapter = problem.chapter;
    row.method = scenario_kind != nullptr ? scenario_kind->report_title : problem.controller_kind;
    row.agents = problem.num_agents();
    row.verdict = ScenarioVerdictWord(verdicts);
    row.verdicts = verdicts;
    row.run = run_cell.empty() ? "ok" : run_cell;
    rows.push_back(row);
  }

  result.interrupted = result.interrupted || InterruptRequested();
  result.exit_code = all_ok && !result.interrupted ? 0 : 1;
  result.summary = {{"problems_dir", problems_dir.string()},
                    {"interrupted", result.interrupted},
                    {"scenarios", scenarios},
                    {"counts",
                     {{"scenarios", result.scenarios},
                      {"loaded", result.loaded},
                      {"sections_run", result.sections_run},
                      {"sections_failed", result.sections_failed},
                      {"not_implemented", result.not_implemented}}}};
  io::WriteFileAtomically(options.out_dir / "summary.json", result.summary.dump(2) + "\n");
  io::WriteFileAtomically(options.out_dir / "plot_explorer.js", PlotExplorerScript());
  // The top page by chapter (files that did not load first, as chapter 0), then by name.
  std::stable_sort(rows.begin(), rows.end(), [](const IndexRow& a, const IndexRow& b) {
    return a.chapter != b.chapter ? a.chapter < b.chapter : a.name < b.name;
  });
  io::WriteFileAtomically(options.out_dir / "index.html",
                          RenderIndexPage(rows, result.Summary(), problems_dir.string()));
  return result;
}

}  // namespace concord::problems
