#include "concord/problems/sweep_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "concord/io/atomic_file.h"
#include "concord/problems/results_writer.h"
#include "concord/problems/svg_plot.h"
#include "concord/problems/sweep_export.h"
#include "concord/problems/sweep_runner.h"

namespace concord::problems {
namespace {

using ordered = nlohmann::ordered_json;
namespace fs = std::filesystem;

std::string CsvField(const ordered& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) {
    // The shortest form that reads back as the same double (0.1, not 0.10000000000000001).
    char buf[40];
    for (int digits = 15; digits <= 17; ++digits) {
      std::snprintf(buf, sizeof buf, "%.*g", digits, v.get<double>());
      if (std::strtod(buf, nullptr) == v.get<double>()) break;
    }
    return buf;
  }
  const std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}

// A grid value (YAML flow text) as a table value: a number when it reads as
// one, else the text.
ordered GridValue(const std::string& text) {
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (!text.empty() && end == text.c_str() + text.size() && std::isfinite(d)) {
    if (d == std::floor(d) && std::abs(d) < 1e15 && text.find_first_of(".eE") == std::string::npos)
      return static_cast<long long>(d);
    return d;
  }
  if (text == "true" || text == "false") return text == "true";
  return text;
}

bool Numeric(const ordered& v) { return v.is_number() && std::isfinite(v.get<double>()); }

struct Row {
  long id;
  ordered values;  // column → value
  std::string worker;
  double wall_time_s;
};

std::string PlotFor(const std::vector<Row>& rows, const SweepManifest& m, const SweepPlot& plot) {
  // One series per combination of the other grid values (and sources), when
  // there are at most eight; else one series.
  std::map<std::string, PlotSeries> series;
  for (const Row& r : rows) {
    const ordered& x = r.values[plot.x];
    const ordered& y = r.values[plot.y];
    if (!Numeric(x) || !Numeric(y)) continue;
    std::string label;
    for (const SweepParameter& p : m.grid)
      if (p.path != plot.x) label += (label.empty() ? "" : ", ") + p.path + "=" + CsvField(r.values[p.path]);
    if (m.sources.size() > 1) label += (label.empty() ? "" : ", ") + r.values["source"].get<std::string>();
    PlotSeries& s = series[label];
    s.label = label.empty() ? plot.y : label;
    s.markers = true;
    const double xv = x.get<double>();
    s.x.push_back(plot.log_x && xv > 0 ? std::log10(xv) : xv);
    s.y.push_back(y.get<double>());
  }
  std::vector<PlotSeries> list;
  if (series.size() <= 8) {
    for (auto& [label, s] : series) list.push_back(std::move(s));
  } else {
    PlotSeries all{plot.y, {}, {}, true};
    for (auto& [label, s] : series) {
      all.x.insert(all.x.end(), s.x.begin(), s.x.end());
      all.y.insert(all.y.end(), s.y.begin(), s.y.end());
    }
    list.push_back(std::move(all));
  }
  if (list.empty()) return "<p>No numeric values of " + HtmlEscape(plot.y) + " against " + HtmlEscape(plot.x) + ".</p>";
  PlotOptions o;
  o.title = plot.y + " against " + plot.x;
  o.x_label = plot.log_x ? "log10 " + plot.x : plot.x;
  o.y_label = plot.y;
  return RenderSvgPlot(list, o);
}

std::vector<SweepPlot> DefaultPlots(const SweepManifest& m, const std::vector<Row>& rows) {
  std::vector<std::string> xs;
  for (const SweepParameter& p : m.grid)
    if (std::all_of(rows.begin(), rows.end(), [&](const Row& r) { return Numeric(r.values[p.path]); }))
      xs.push_back(p.path);
  if (xs.empty()) xs.push_back(m.seeds.empty() ? "case" : "seed");
  std::vector<SweepPlot> plots;
  for (const std::string& x : xs)
    for (const std::string& y : m.metrics)
      if (std::any_of(rows.begin(), rows.end(), [&](const Row& r) { return Numeric(r.values[y]); }))
        plots.push_back({x, y, false});
  return plots;
}

}  // namespace

nlohmann::ordered_json SweepTableSummary::ToJson() const {
  return {{"cases", cases},       {"present", present},        {"definite", definite},
          {"statuses", statuses}, {"missing", missing.size()}, {"table_written", written}};
}

SweepTableSummary WriteSweepTable(const SweepManifest& m, const fs::path& out) {
  SweepTableSummary summary;
  summary.cases = CaseCount(m);
  std::vector<std::string> columns = {"case", "source"};
  if (!m.seeds.empty()) columns.push_back("seed");
  for (const SweepParameter& p : m.grid) columns.push_back(p.path);
  for (const char* c : {"status", "definite", "failure"}) columns.push_back(c);
  for (const std::string& k : m.metrics)
    if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);

  std::vector<Row> rows;
  for (long id = 1; id <= summary.cases; ++id) {
    const SweepCase c = CaseById(m, id);
    const std::optional<ordered> record = ReadCaseResult(m, out, c);
    if (!record) {
      summary.missing.push_back(id);
      continue;
    }
    ++summary.present;
    const ordered& r = *record;
    Row row{id, ordered::object(), r.contains("timing") ? r["timing"].value("worker", std::string()) : "",
            r.contains("timing") ? r["timing"].value("wall_time_s", 0.0) : 0.0};
    row.values["case"] = id;
    row.values["source"] = m.sources[c.source].label;
    if (c.seed) row.values["seed"] = *c.seed;
    for (size_t k = 0; k < m.grid.size(); ++k)
      row.values[m.grid[k].path] = GridValue(m.grid[k].values[c.value_index[k]]);
    row.values["status"] = r["status"];
    row.values["definite"] = r["definite"];
    const ordered& s = r["summary"];
    std::string failure;
    if (s.is_object()) {
      const nlohmann::json reason = SummaryValue(s, "failure.reason");
      if (reason.is_string()) failure = reason.get<std::string>();
    } else {
      failure = r.value("message", std::string());
    }
    row.values["failure"] = failure;
    for (const std::string& k : m.metrics) row.values[k] = s.is_object() ? ordered(SummaryValue(s, k)) : ordered();
    summary.definite += r["definite"].get<bool>() ? 1 : 0;
    ++summary.statuses[r["status"].get<std::string>()];
    rows.push_back(std::move(row));
  }
  if (!summary.missing.empty()) return summary;

  // The table: CSV and JSON, no timings.
  std::ostringstream csv, timings;
  for (size_t k = 0; k < columns.size(); ++k) csv << (k ? "," : "") << CsvField(columns[k]);
  csv << '\n';
  timings << "case,worker,wall_time_s\n";
  ordered json_rows = ordered::array();
  for (const Row& r : rows) {
    ordered o = ordered::object();
    for (size_t k = 0; k < columns.size(); ++k) {
      const ordered& v = r.values.contains(columns[k]) ? r.values[columns[k]] : ordered();
      csv << (k ? "," : "") << CsvField(v);
      o[columns[k]] = v;
    }
    csv << '\n';
    json_rows.push_back(std::move(o));
    char t[40];
    std::snprintf(t, sizeof t, "%.6f", r.wall_time_s);
    timings << r.id << ',' << CsvField(r.worker) << ',' << t << '\n';
  }
  const ordered table = {{"schema", "concord.sweep.table"}, {"version", "1"},     {"sweep", m.name},
                         {"cases", summary.cases},          {"columns", columns}, {"rows", json_rows}};
  io::WriteFileAtomically(out / "results.csv", csv.str());
  io::WriteFileAtomically(out / "results.json", table.dump(1) + "\n");
  io::WriteFileAtomically(out / "timings.csv", timings.str());

  // The worst cases, with their problem files.
  std::vector<const Row*> worst;
  if (m.worst) {
    for (const Row& r : rows)
      if (Numeric(r.values[m.worst->metric])) worst.push_back(&r);
    std::stable_sort(worst.begin(), worst.end(), [&](const Row* a, const Row* b) {
      const double x = a->values[m.worst->metric].get<double>(), y = b->values[m.worst->metric].get<double>();
      return m.worst->ascending ? x < y : x > y;
    });
    if (static_cast<int>(worst.size()) > m.worst->count) worst.resize(m.worst->count);
  }

  // The page.
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>sweep " << HtmlEscape(m.name)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1000px;margin:auto}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;font-size:90%}</style>"
       "</head><body>\n<h1>sweep "
    << HtmlEscape(m.name) << "</h1>\n<p>" << summary.cases << " cases, " << summary.definite
    << " with a definite answer. The table: <a href=\"results.csv\">results.csv</a>, <a "
       "href=\"results.json\">results.json</a>; run times: <a href=\"timings.csv\">timings.csv</a>.</p>\n"
       "<table><tr><th>status</th><th>cases</th></tr>\n";
  for (const auto& [status, count] : summary.statuses)
    h << "<tr><td>" << HtmlEscape(status) << "</td><td>" << count << "</td></tr>\n";
  h << "</table>\n";
  for (const SweepPlot& plot : m.plots.empty() ? DefaultPlots(m, rows) : m.plots)
    h << "<figure>" << PlotFor(rows, m, plot) << "</figure>\n";
  if (m.worst) {
    h << "<h2>The " << worst.size() << " worst cases by " << HtmlEscape(m.worst->metric) << " ("
      << (m.worst->ascending ? "smallest" : "largest") << " first)</h2>\n<table><tr>";
    for (const std::string& c : columns) h << "<th>" << HtmlEscape(c) << "</th>";
    h << "<th>files</th><th>re-run</th></tr>\n";
    for (const Row* r : worst) {
      const ExportedCase e = ExportCase(m, CaseById(m, r->id), out, "worst");
      h << "<tr>";
      for (const std::string& col : columns)
        h << "<td>" << HtmlEscape(CsvField(r->values.contains(col) ? r->values[col] : ordered())) << "</td>";
      const std::string result = fs::relative(CaseResultPath(out, r->id), out).string();
      h << "<td><a href=\"" << HtmlEscape(result) << "\">result</a> <a href=\"" << HtmlEscape(e.problem_file)
        << "\">problem</a></td><td><code>" << HtmlEscape(e.command) << "</code></td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "</body></html>\n";
  io::WriteFileAtomically(out / "index.html", h.str());
  summary.written = true;
  return summary;
}

}  // namespace concord::problems
