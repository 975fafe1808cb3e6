#include "concord/problems/scenario_page.h"

#include <sstream>

#include "concord/problems/results_writer.h"

namespace concord::problems {

namespace {

std::string E(const std::string& s) { return HtmlEscape(s); }

std::string VerdictBadge(const std::string& word) {
  std::string text = word == "not_comparable" ? "not comparable" : word == "no_claims" ? "no claims" : word;
  return "<span class=\"verdict " + E(word) + "\">" + E(text) + "</span>";
}

std::string Where(const ThesisClaim& c) {
  std::string w = "Section " + c.section;
  if (!c.equation.empty()) w += ", " + c.equation;
  return w;
}

std::string RelationText(const ThesisClaim& c) {
  switch (c.relation) {
    case ClaimRelation::kEquals:
      return c.tolerance > 0 ? "equal within " + ValueText(c.tolerance) : "equal";
    case ClaimRelation::kAtLeast:
      return "at least" + (c.tolerance > 0 ? " (within " + ValueText(c.tolerance) + ")" : std::string());
    case ClaimRelation::kAtMost:
      return "at most" + (c.tolerance > 0 ? " (within " + ValueText(c.tolerance) + ")" : std::string());
    case ClaimRelation::kAbove:
      return "above";
    case ClaimRelation::kBelow:
      return "below";
  }
  return "";
}

std::string PrintedHtml(const ThesisClaim& c) {
  if (c.printed.is_boolean()) return c.printed.get<bool>() ? "holds" : "does not hold";
  if (c.relation == ClaimRelation::kEquals) return ValueHtml(c.printed);
  return E(RelationText(c)) + " " + ValueHtml(c.printed);
}

std::string VerdictTable(const std::vector<ClaimVerdict>& verdicts) {
  std::ostringstream h;
  h << "<table class=\"verdicts\">\n<tr><th>the thesis says</th><th>printed</th><th>Concord</th><th>verdict</th>"
       "<th>evidence</th></tr>\n";
  for (const ClaimVerdict& v : verdicts) {
    h << "<tr id=\"claim-" << E(v.claim.id) << "\"><td>" << E(v.claim.statement) << "<br><small>" << E(Where(v.claim))
      << "</small></td><td>" << PrintedHtml(v.claim) << "</td><td>" << ValueHtml(v.concord_value) << "<br><small><code>"
      << E(v.claim.concord) << "</code></small></td><td>" << VerdictBadge(VerdictWord(v.verdict)) << "</td><td>"
      << E(v.reason);
    if (!v.evidence.empty()) {
      h << "<ul class=\"evidence\">";
      for (const auto& [path, value] : v.evidence.items())
        h << "<li><code>" << E(path) << "</code> = " << ValueHtml(value) << "</li>";
      h << "</ul>";
    }
    if (!v.claim.note.empty()) h << "<p class=\"note\">" << E(v.claim.note) << "</p>";
    h << "</td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

std::string KeyNumberTable(const std::vector<std::pair<KeyNumber, nlohmann::json>>& numbers) {
  std::ostringstream h;
  h << "<table class=\"keys\">\n";
  for (const auto& [k, value] : numbers) {
    h << "<tr><th>" << E(k.label);
    if (!k.equation.empty()) h << " <span class=\"eq\">" << E(k.equation) << "</span>";
    h << "</th><td>" << ValueHtml(value) << "</td><td><small><code>" << E(k.path) << "</code></small></td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

std::string FileName(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string Directory(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string VerdictCounts(const std::vector<ClaimVerdict>& verdicts) {
  int n[3] = {0, 0, 0};
  for (const ClaimVerdict& v : verdicts) ++n[static_cast<int>(v.verdict)];
  std::string out;
  const char* words[3] = {"reproduced", "refuted", "not comparable"};
  for (int k = 0; k < 3; ++k)
    if (n[k] > 0) {
      if (!out.empty()) out += ", ";
      out += std::to_string(n[k]);
      out += ' ';
      out += words[k];
    }
  return out;
}

}  // namespace

std::string ReportStyle() {
  return "<style>body{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em}"
         "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;"
         "vertical-align:top}th{background:#f4f4f4}"
         ".verdict{font-weight:bold;padding:1px 6px;border-radius:3px;white-space:nowrap}"
         ".verdict.reproduced{background:#d8f0d8;color:#145214}.verdict.refuted{background:#f8d8d8;color:#7a1010}"
         ".verdict.not_comparable{background:#eee;color:#444}.verdict.no_claims{color:#666;font-weight:normal}"
         ".verdict.invalid,.verdict.interrupted{background:#fde9c8;color:#6b4100}"
         "table.matrix{border:none;border-left:2px solid #333;border-right:2px solid #333;margin:2px 0;"
         "display:inline-table}table.matrix td{border:none;padding:1px 8px;text-align:right;font-family:monospace}"
         "table.keys th{font-weight:normal;background:#fafafa}.eq{color:#555}"
         "ul.evidence{margin:4px 0;padding-left:1.2em;font-size:90%}p.note{font-size:90%;color:#444;margin:4px 0}"
         "figure{display:inline-block;margin:8px;vertical-align:top}figure img{width:560px;max-width:100%}"
         "figcaption{font-size:90%;color:#333}pre{white-space:pre-wrap}details{margin:1em 0}"
         "summary{cursor:pointer;font-weight:bold}table.scenarios td:nth-child(6){min-width:340px;font-size:92%}"
         "table.scenarios td:nth-child(3){max-width:220px}</style>";
}

std::string RenderScenarioPage(const ScenarioPage& page) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << E(page.name) << " — Concord</title>\n"
    << ReportStyle() << "</head><body>\n";
  // The top page is one folder up in the results folder (DIR/index.html).
  h << "<p><a href=\"../"
    << "index.html\">← all scenarios</a></p>\n<h1>" << E(page.name) << "</h1>\n<p><b>" << E(page.title) << "</b></p>\n";
  if (!page.description.empty()) h << "<p>" << E(page.description) << "</p>\n";
  if (!page.facts.empty()) h << "<p><small>" << E(page.facts) << "</small></p>\n";

  h << "<h2 id=\"verdicts\">Verdicts on the thesis</h2>\n";
  if (page.verdicts.empty()) {
    h << "<p>This scenario lists no printed values of the thesis to be judged by (<code>thesis_claims</code> in its "
         "file).</p>\n";
  } else {
    h << "<p>" << VerdictBadge(ScenarioVerdictWord(page.verdicts)) << " " << E(VerdictCounts(page.verdicts))
      << ". Each verdict is computed from the printed value in the scenario file and this run's numbers.</p>\n"
      << VerdictTable(page.verdicts);
  }

  h << "<h2 id=\"figures\">Figures</h2>\n";
  int figures = 0;
  for (const std::string& a : page.animations) {
    const std::string player = Directory(a) + "swarm_player.js";
    h << "<div class=\"concord-swarm\" id=\"swarm-" << figures << "\"></div>\n<script src=\"" << E(a)
      << "\"></script>\n<script src=\"" << E(player) << "\"></script>\n";
    ++figures;
  }
  // Grouped by run (the simulation as given, then each variant's folder).
  for (const PageSection& s : page.sections) {
    std::string group = "\x01";
    for (const std::string& f : s.figures) {
      const std::string dir = Directory(f);
      if (dir != group) {
        group = dir;
        h << "<h3 class=\"figures\">" << E(s.title) << (dir.empty() ? "" : " — " + E(dir.substr(0, dir.size() - 1)))
          << "</h3>\n";
      }
      const auto data = page.plot_data.find(f);
      h << "<figure";
      if (data != page.plot_data.end()) h << " data-plot=\"" << E(data->second) << "\"";
      h << "><a href=\"" << E(f) << "\"><img src=\"" << E(f) << "\" alt=\"" << E(FileName(f)) << "\"></a><figcaption>"
        << E(f) << "</figcaption>";
      if (data != page.plot_data.end()) h << "<script src=\"" << E(data->second) << "\"></script>";
      h << "</figure>\n";
      ++figures;
    }
  }
  if (figures == 0) h << "<p>No figures (output.figures: false, or the run wrote none).</p>\n";
  // The explorer sits at the top of the results folder, one level up.
  if (!page.plot_data.empty())
    h << "<script src=\"../"
      << "plot_explorer.js\"></script>\n";

  if (!page.key_numbers.empty()) h << "<h2 id=\"numbers\">Key numbers</h2>\n" << KeyNumberTable(page.key_numbers);

  h << "<h2 id=\"runs\">Runs</h2>\n";
  for (const PageSection& s : page.sections) {
    h << "<h3>" << E(s.title) << " — " << E(s.status) << "</h3>\n";
    if (!s.message.empty()) h << "<pre>" << E(s.message) << "</pre>\n";
    if (!s.html.empty()) h << s.html << "\n";
    if (!s.links.empty()) {
      h << "<p>Files:";
      for (const std::string& l : s.links) h << " <a href=\"" << E(l) << "\">" << E(l) << "</a>";
      h << "</p>\n";
    }
  }

  h << "<details id=\"raw\"><summary>Raw metrics (every number the run reported)</summary>\n";
  if (!page.graph.is_null()) h << "<h3>Graph</h3>\n" << JsonToHtmlTable(page.graph);
  for (const PageSection& s : page.sections)
    if (s.metrics.is_object() && !s.metrics.empty())
      h << "<h3>" << E(s.title) << "</h3>\n" << JsonToHtmlTable(s.metrics);
  h << "</details>\n</body></html>\n";
  return h.str();
}

std::string RenderIndexPage(const std::vector<IndexRow>& rows, const std::string& summary_line,
                            const std::string& problems_dir) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Concord reproduce</title>\n"
    << ReportStyle() << "</head><body>\n<h1>Concord — the thesis' scenarios</h1>\n<p>" << E(summary_line)
    << ". Scenarios from <code>" << E(problems_dir)
    << "</code>. Machine-readable: <a href=\"summary.json\">summary.json</a>. A verdict is computed from the values "
       "the thesis prints (listed in each scenario file) and the run's numbers.</p>\n";
  h << "<table class=\"scenarios\">\n<tr><th>scenario</th><th>chapter</th><th>method</th><th>agents</th>"
       "<th>verdict</th><th>headline numbers</th><th>run</th></tr>\n";
  for (const IndexRow& r : rows) {
    h << "<tr><td>";
    if (!r.link.empty())
      h << "<a href=\"" << E(r.link) << "\">" << E(r.name) << "</a>";
    else
      h << E(r.name);
    h << "</td><td>" << r.chapter << "</td><td>" << E(r.method) << "</td><td>" << r.agents << "</td><td>"
      << VerdictBadge(r.verdict);
    if (!r.verdicts.empty()) {
      h << "<br><small>" << E(VerdictCounts(r.verdicts)) << "</small><ul class=\"evidence\">";
      for (const ClaimVerdict& v : r.verdicts)
        h << "<li><a href=\"" << E(r.link) << "#claim-" << E(v.claim.id) << "\">" << E(v.claim.id)
          << "</a>: " << E(VerdictWord(v.verdict) == "not_comparable" ? "not comparable" : VerdictWord(v.verdict))
          << "</li>";
      h << "</ul>";
    }
    h << "</td><td>";
    for (const auto& [k, value] : r.headline) {
      h << E(k.label);
      if (k.equation.rfind("(", 0) == 0) h << ' ' << E(k.equation);  // an equation number, not a section
      h << " = <b>" << E(ValueText(value)) << "</b><br>";
    }
    h << "</td><td>" << E(r.run) << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";
  return h.str();
}

}  // namespace concord::problems
