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
#include "concord/problems/problem_loader.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/results_writer.h"
#include "concord/problems/scenario_registry.h"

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
  io::CreateOutputFolder(options.out_dir, "output folder");

  nlohmann::json scenarios = nlohmann::json::array();
  std::ostringstream overview, body;
  overview << "<table>\n<tr><th>scenario</th><th>chapter</th><th>controller</th><th>agents</th><th>graph</th>"
              "<th>sections</th></tr>\n";
  bool all_ok = true;
  for (const fs::path& file : files) {
    const std::string stem = file.stem().string();
    if (!options.only.empty() && std::find(options.only.begin(), options.only.end(), stem) == options.only.end())
      continue;
    ++result.scenarios;
    nlohmann::json sj = {{"file", file.filename().string()}};
    if (InterruptRequested()) {
      // After a SIGINT: listed, not run; the report is written as far as it got.
      result.interrupted = true;
      all_ok = false;
      sj["status"] = "interrupted";
      sj["error"] = "not run: interrupted (SIGINT)";
      scenarios.push_back(sj);
      overview << "<tr><td>" << HtmlEscape(stem) << "</td><td colspan=\"5\">not run: interrupted</td></tr>\n";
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
      overview << "<tr><td>" << HtmlEscape(stem) << "</td><td colspan=\"5\">invalid: " << HtmlEscape(e.what())
               << "</td></tr>\n";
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
    std::string section_cell;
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
      section_cell += (section_cell.empty() ? "" : "; ") + r.title + ": " +
                      (r.status == "not_implemented" || r.status == "not_applicable" ? r.message : r.status);
    }
    sj["sections"] = sections;
    scenarios.push_back(sj);

    const auto& checks = facts["checks"];
    std::string graph =
        facts["graph_kind"].get<std::string>() + (facts["directed"].get<bool>() ? ", directed" : ", undirected");
    if (checks["spanning_tree_from_leader"].get<bool>())
      graph += ", spanning tree from leader";
    else if (checks["strongly_connected"].get<bool>())
      graph += ", strongly connected";
    overview << "<tr><td><a href=\"#" << HtmlEscape(problem.name) << "\">" << HtmlEscape(problem.name)
             << "</a></td><td>" << problem.chapter << "</td><td>" << HtmlEscape(problem.controller_kind) << "</td><td>"
             << problem.num_agents() << "</td><td>" << HtmlEscape(graph) << "</td><td>" << HtmlEscape(section_cell)
             << "</td></tr>\n";

    body << "<h2 id=\"" << HtmlEscape(problem.name) << "\">" << HtmlEscape(problem.name) << "</h2>\n<p>"
         << HtmlEscape(problem.description) << "</p>\n<p>File <code>" << HtmlEscape(file.filename().string())
         << "</code>; " << problem.num_agents() << " agents (" << HtmlEscape(problem.model_kind) << ", state "
         << problem.state_dim << ", input " << problem.input_dim << "); " << problem.time.steps << " steps of "
         << problem.time.step_s << " s.</p>\n";
    nlohmann::json eig = {{"laplacian_eigenvalues", facts["laplacian_eigenvalues"]}, {"checks", checks}};
    if (facts.contains("pinned_laplacian_eigenvalues"))
      eig["pinned_laplacian_eigenvalues"] = facts["pinned_laplacian_eigenvalues"];
    body << "<h3>Graph</h3>\n" << JsonToHtmlTable(eig);
    for (const SectionRecord& r : records) {
      body << "<h3>" << HtmlEscape(r.title) << " — " << HtmlEscape(r.status) << "</h3>\n";
      if (!r.message.empty()) body << "<pre>" << HtmlEscape(r.message) << "</pre>\n";
      if (!r.html.empty()) body << r.html << "\n";
      if (r.metrics.is_object() && !r.metrics.empty()) body << JsonToHtmlTable(r.metrics);
      for (const std::string& l : r.links)
        body << "<p><a href=\"" << HtmlEscape(problem.name + "/" + l) << "\">" << HtmlEscape(l) << "</a></p>\n";
      for (const std::string& f : r.figures)
        body << "<figure><img src=\"" << HtmlEscape(problem.name + "/" + f) << "\" alt=\"" << HtmlEscape(f)
             << "\"><figcaption>" << HtmlEscape(f) << "</figcaption></figure>\n";
    }
  }
  overview << "</table>\n";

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
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Concord reproduce</title>\n"
       << "<style>body{font-family:sans-serif;max-width:1200px;margin:1em auto}table{border-collapse:collapse}"
          "td,th{border:1px solid #ccc;padding:2px 8px;text-align:left;vertical-align:top}"
          "figure{display:inline-block;margin:8px}pre{white-space:pre-wrap}</style></head><body>\n"
       << "<h1>Concord — thesis scenarios</h1>\n<p>" << HtmlEscape(result.Summary()) << ". Scenarios from <code>"
       << HtmlEscape(problems_dir.string())
       << "</code>. Machine-readable: <a href=\"summary.json\">summary.json</a>.</p>\n"
       << overview.str() << body.str() << "</body></html>\n";
  io::WriteFileAtomically(options.out_dir / "index.html", html.str());
  return result;
}

}  // namespace concord::problems
