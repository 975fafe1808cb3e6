#include "concord/problems/results_writer.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "concord/io/atomic_file.h"
#include "concord/io/output_folder.h"
#include "concord/mat/mat_file.h"
#include "concord/problems/plot_explorer.h"
#include "concord/problems/report_value.h"

namespace concord::problems {

void TimeSeriesTable::AddRow(std::vector<double> row) {
  if (row.size() != columns.size())
    throw std::invalid_argument("TimeSeriesTable::AddRow expects " + std::to_string(columns.size()) + " values, got " +
                                std::to_string(row.size()));
  rows.push_back(std::move(row));
}

std::vector<double> TimeSeriesTable::Column(const std::string& name) const {
  for (size_t c = 0; c < columns.size(); ++c) {
    if (columns[c] != name) continue;
    std::vector<double> out;
    out.reserve(rows.size());
    for (const auto& r : rows) out.push_back(r[c]);
    return out;
  }
  throw std::out_of_range("TimeSeriesTable: no column '" + name + "'");
}

TimeSeriesTable TimeSeriesTable::FromColumns(std::vector<std::string> names,
                                             const std::vector<std::vector<double>>& columns) {
  if (names.size() != columns.size())
    throw std::invalid_argument("TimeSeriesTable::FromColumns: " + std::to_string(names.size()) + " names for " +
                                std::to_string(columns.size()) + " columns");
  TimeSeriesTable t;
  t.columns = std::move(names);
  const size_t rows = columns.empty() ? 0 : columns.front().size();
  for (const auto& c : columns)
    if (c.size() != rows) throw std::invalid_argument("TimeSeriesTable::FromColumns: columns of unequal length");
  t.rows.assign(rows, std::vector<double>(columns.size()));
  for (size_t c = 0; c < columns.size(); ++c)
    for (size_t r = 0; r < rows; ++r) t.rows[r][c] = columns[c][r];
  return t;
}

TimeSeriesTable TimeSeriesTable::Thinned(int every) const {
  TimeSeriesTable out;
  out.columns = columns;
  every = std::max(1, every);
  for (size_t r = 0; r < rows.size(); ++r)
    if (r % every == 0 || r + 1 == rows.size()) out.rows.push_back(rows[r]);
  return out;
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string BriefValueText(const nlohmann::json& v) {
  if (v.is_null()) return "—";
  if (v.is_number_float()) {
    std::ostringstream o;
    o << std::setprecision(4) << v.get<double>();
    return o.str();
  }
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

namespace {

void Flatten(const nlohmann::json& obj, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      Flatten(*it, name, out);
    } else {
      out.emplace_back(name, ValueHtml(*it));
    }
  }
}

// Complete or absent: a temporary file, then rename (io/atomic_file.h).
void WriteText(const std::filesystem::path& path, const std::string& text) { io::WriteFileAtomically(path, text); }

}  // namespace

std::string JsonToHtmlTable(const nlohmann::json& object) {
  std::vector<std::pair<std::string, std::string>> rows;
  if (object.is_object()) Flatten(object, "", rows);
  std::ostringstream s;
  s << "<table>\n<tr><th>metric</th><th>value</th></tr>\n";
  for (const auto& [k, v] : rows) s << "<tr><td>" << HtmlEscape(k) << "</td><td>" << v << "</td></tr>\n";
  s << "</table>\n";
  return s.str();
}

const char* SeriesFormatName(SeriesFormat f) { return f == SeriesFormat::kMat ? "mat" : "csv"; }

bool ParseSeriesFormat(const std::string& word, SeriesFormat* format) {
  if (word == "csv") {
    *format = SeriesFormat::kCsv;
  } else if (word == "mat") {
    *format = SeriesFormat::kMat;
  } else {
    return false;
  }
  return true;
}

ResultsWriter::ResultsWriter(std::filesystem::path dir, std::string title, SeriesFormat series_format)
    : dir_(std::move(dir)), title_(std::move(title)), series_format_(series_format) {
  io::CreateOutputFolder(dir_, "results folder");
  if (title_.empty()) title_ = dir_.filename().string();
}

void ResultsWriter::WriteCsv(const std::string& name, const TimeSeriesTable& table, int every) {
  std::ostringstream s;
  for (size_t c = 0; c < table.columns.size(); ++c) s << (c ? "," : "") << table.columns[c];
  s << "\n" << std::setprecision(17);
  for (const auto& row : table.Thinned(every).rows) {
    for (size_t c = 0; c < row.size(); ++c) s << (c ? "," : "") << row[c];
    s << "\n";
  }
  WriteText(dir_ / (name + ".csv"), s.str());
  series_files_.push_back(name + ".csv");
}

void ResultsWriter::WriteMat(const std::string& name, const TimeSeriesTable& table, int every) {
  if (!mat::IsMatName(name) || name == "t" || name == "columns")
    throw std::invalid_argument("ResultsWriter::WriteMat: series name '" + name +
                                "' is no MATLAB identifier or is t or columns");
  if (table.columns.empty()) throw std::invalid_argument("ResultsWriter::WriteMat: '" + name + "' has no columns");
  const TimeSeriesTable rows = table.Thinned(every);
  const Eigen::Index k = static_cast<Eigen::Index>(rows.rows.size());
  const Eigen::Index c = static_cast<Eigen::Index>(rows.columns.size()) - 1;
  Eigen::MatrixXd t(k, 1), values(k, c);
  for (Eigen::Index r = 0; r < k; ++r) {
    const std::vector<double>& row = rows.rows[static_cast<size_t>(r)];
    t(r, 0) = row[0];
    for (Eigen::Index j = 0; j < c; ++j) values(r, j) = row[static_cast<size_t>(j) + 1];
  }
  mat::MatFileWriter out(dir_ / (name + ".mat"));  // complete or absent, as every file here
  out.WriteMatrix("t", t);
  out.WriteMatrix(name, values);
  out.Write("columns", mat::MatValue::Strings({rows.columns.begin() + 1, rows.columns.end()}));
  out.Commit();
  series_files_.push_back(name + ".mat");
}

void ResultsWriter::WriteSeries(const std::string& name, const TimeSeriesTable& table, int every) {
  if (series_format_ == SeriesFormat::kMat) {
    WriteMat(name, table, every);
  } else {
    WriteCsv(name, table, every);
  }
}

void ResultsWriter::WriteFigure(const std::string& name, const std::vector<PlotSeries>& series,
                                const PlotOptions& options, const std::string& caption) {
  WriteSvgPlot((dir_ / (name + ".svg")).string(), series, options);
  figures_.push_back(name + ".svg");
  // A time series (not a planar figure) can be zoomed on the report's pages:
  // its thinned data beside it (plot_explorer.h).
  if (!options.equal_axes) WriteAttachment(name + ".plot.js", PlotDataScript(series, options, name));
  captions_.push_back(caption.empty() ? options.title : caption);
}

void ResultsWriter::WriteAttachment(const std::string& name, const std::string& text) {
  WriteText(dir_ / name, text);
  if (std::find(attachments_.begin(), attachments_.end(), name) == attachments_.end()) attachments_.push_back(name);
}

void ResultsWriter::WriteSummary(const nlohmann::json& summary) {
  summary_ = summary;
  WriteText(dir_ / "summary.json", summary.dump(2) + "\n");
}

void ResultsWriter::Finish(nlohmann::json& summary, const std::string& notes_text, std::vector<std::string>* files) {
  nlohmann::json listed = nlohmann::json::array();
  for (const std::string& f : series_files_) listed.push_back(f);
  listed.push_back("summary.json");
  for (const std::string& f : figures_) listed.push_back(f);
  for (const std::string& f : attachments_) listed.push_back(f);
  listed.push_back("index.html");
  summary["files"] = listed;
  WriteSummary(summary);
  WriteIndex("<p>" + HtmlEscape(notes_text) + "</p>");
  if (files != nullptr) {
    for (const auto& f : listed) files->push_back(f.get<std::string>());
  }
}

void ResultsWriter::WriteIndex(const std::string& notes_html) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << HtmlEscape(title_) << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1100px;margin:1em auto}table{border-collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}figure{display:inline-block;margin:8px}"
       "</style></head><body>\n<h1>"
    << HtmlEscape(title_) << "</h1>\n"
    << notes_html;
  if (!summary_.is_null())
    s << "<h2>Summary</h2>\n" << JsonToHtmlTable(summary_) << "<p><a href=\"summary.json\">summary.json</a></p>\n";
  if (!figures_.empty()) {
    s << "<h2>Figures</h2>\n";
    for (size_t i = 0; i < figures_.size(); ++i)
      s << "<figure><img src=\"" << HtmlEscape(figures_[i]) << "\" alt=\"" << HtmlEscape(captions_[i])
        << "\"><figcaption>" << HtmlEscape(captions_[i]) << "</figcaption></figure>\n";
  }
  // An animation's data and player (swarm_animation.h), loaded as plain scripts (works from file://).
  if (std::find(attachments_.begin(), attachments_.end(), "swarm_data.js") != attachments_.end() &&
      std::find(attachments_.begin(), attachments_.end(), "swarm_player.js") != attachments_.end())
    s << "<h2>Animation</h2>\n<div class=\"concord-swarm\"></div>\n<script src=\"swarm_data.js\"></script>\n"
         "<script src=\"swarm_player.js\"></script>\n";
  if (!series_files_.empty()) {
    s << "<h2>Time series</h2>\n<ul>\n";
    for (const auto& f : series_files_)
      s << "<li><a href=\"" << HtmlEscape(f) << "\">" << HtmlEscape(f) << "</a></li>\n";
    s << "</ul>\n";
  }
  s << "</body></html>\n";
  WriteText(dir_ / "index.html", s.str());
}

}  // namespace concord::problems
