#pragma once
// A results folder: time series as CSV (header row, time column first) or
// as MAT files (SeriesFormat), summary.json, SVG figures (svg_plot.h) and an
// index.html that shows the figures and the summary table. Viewable offline.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/problems/svg_plot.h"

namespace concord::problems {

// Columns of equal length; the first is time.
struct TimeSeriesTable {
  std::vector<std::string> columns;       // e.g. {"t_s", "x_0_1", "x_0_2", …}
  std::vector<std::vector<double>> rows;  // each of columns.size() values

  // Appends a row; throws std::invalid_argument when its length is wrong.
  void AddRow(std::vector<double> row);
  // Column by name (throws std::out_of_range).
  std::vector<double> Column(const std::string& name) const;
  // A table from named columns of equal length (throws std::invalid_argument
  // when the lengths differ).
  static TimeSeriesTable FromColumns(std::vector<std::string> names, const std::vector<std::vector<double>>& columns);
  // Every k-th row (k ≥ 1) and always the last one.
  TimeSeriesTable Thinned(int every) const;
};

// How a results folder holds its time series (`concord simulate --format`).
enum class SeriesFormat {
  kCsv,  // DIR/<name>.csv (the default)
  kMat,  // DIR/<name>.mat: MAT v5, compressed (WriteMat)
};
const char* SeriesFormatName(SeriesFormat f);  // "csv" | "mat"
// "csv" | "mat" → *format; false for anything else.
bool ParseSeriesFormat(const std::string& word, SeriesFormat* format);

class ResultsWriter {
 public:
  // Creates `dir` (and parents). Throws std::runtime_error on failure.
  explicit ResultsWriter(std::filesystem::path dir, std::string title = "",
                         SeriesFormat series_format = SeriesFormat::kCsv);

  const std::filesystem::path& dir() const { return dir_; }

  // DIR/<name>.csv; full double precision (17 significant digits); `every`
  // keeps every k-th row (the last row is always kept).
  void WriteCsv(const std::string& name, const TimeSeriesTable& table, int every = 1);
  // DIR/<name>.mat (MAT v5, compressed), the same rows as WriteCsv: `t`, the
  // first column (k×1, seconds); `<name>`, the other columns (k×(c−1), one
  // row per sample); `columns`, their names (a 1×(c−1) cell of strings).
  // `name` must be a MATLAB identifier other than `t` and `columns`.
  void WriteMat(const std::string& name, const TimeSeriesTable& table, int every = 1);
  // WriteCsv or WriteMat, by the folder's series format.
  void WriteSeries(const std::string& name, const TimeSeriesTable& table, int every = 1);
  // DIR/<name>.svg, listed in index.html with its caption; for a time series
  // (not options.equal_axes) also DIR/<name>.plot.js, the thinned data the
  // report's figure explorer zooms (plot_explorer.h), listed as an attachment.
  void WriteFigure(const std::string& name, const std::vector<PlotSeries>& series, const PlotOptions& options,
                   const std::string& caption = "");
  // DIR/<name> (name with its extension): another file of the run, e.g. an
  // animation's data and player, listed after the figures.
  void WriteAttachment(const std::string& name, const std::string& text);
  // DIR/summary.json (pretty-printed).
  void WriteSummary(const nlohmann::json& summary);
  // DIR/index.html: title, the summary as a table (nested objects flattened
  // to dotted names), the figures, links to the series files. Call last.
  void WriteIndex(const std::string& notes_html = "");
  // Closes a run: summary["files"] = the series files, summary.json, the figures,
  // the attachments and index.html (in that order); writes summary.json, then index.html with
  // `notes_text` (HTML-escaped) as its note; appends the names to *files when
  // given.
  void Finish(nlohmann::json& summary, const std::string& notes_text, std::vector<std::string>* files = nullptr);

  const std::vector<std::string>& figures() const { return figures_; }
  // The time-series files written (CSV or MAT), in order.
  const std::vector<std::string>& series_files() const { return series_files_; }
  SeriesFormat series_format() const { return series_format_; }
  const std::vector<std::string>& attachments() const { return attachments_; }

 private:
  std::filesystem::path dir_;
  std::string title_;
  nlohmann::json summary_;
  SeriesFormat series_format_;
  std::vector<std::string> figures_, captions_, series_files_, attachments_;
};

// HTML-escapes text.
std::string HtmlEscape(const std::string& text);

// A JSON value for one-line text summaries: null as "—", floating-point
// numbers to 4 significant digits, strings unquoted, anything else as JSON.
std::string BriefValueText(const nlohmann::json& v);
// A flat name → value table of a JSON object (nested objects as dotted
// names; values as report_value.h ValueHtml shows them: matrices as
// matrices, long lists summarised).
std::string JsonToHtmlTable(const nlohmann::json& object);

}  // namespace concord::problems
