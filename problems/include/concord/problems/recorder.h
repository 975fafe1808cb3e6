#pragma once
// Where a scenario run's time series, figures and summary go: a results
// folder (CSV, SVG, summary.json, index.html; results_writer.h), or memory,
// for callers that want the numbers and no files (the Python bindings, many
// cases in one process).

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/problems/results_writer.h"
#include "concord/problems/svg_plot.h"

namespace concord::problems {

class Recorder {
 public:
  virtual ~Recorder() = default;
  // Whether figures are wanted (output.figures); Figure() may be skipped otherwise.
  virtual bool figures() const = 0;
  // A time series (named for its file, e.g. "states"); `every` keeps every
  // k-th row (the last one always).
  virtual void Csv(const std::string& name, const TimeSeriesTable& table, int every = 1) = 0;
  virtual void Figure(const std::string& name, const std::vector<PlotSeries>& series, const PlotOptions& options,
                      const std::string& caption) = 0;
  // Any other file of the run, e.g. the data and player of an animation
  // (`name` with its extension; written when figures are wanted).
  virtual void Text(const std::string& name, const std::string& text) = 0;
  // Closes the run: the summary gets its "files" list and is kept (written).
  virtual void Finish(nlohmann::json& summary, const std::string& text) = 0;
  // What was recorded, relative to the run's folder.
  virtual std::vector<std::string> files() const = 0;
};

// A results folder (created when absent); its time series as CSV or MAT files.
class FolderRecorder final : public Recorder {
 public:
  FolderRecorder(const std::filesystem::path& dir, const std::string& title, bool figures,
                 SeriesFormat series_format = SeriesFormat::kCsv);
  bool figures() const override { return figures_; }
  void Csv(const std::string& name, const TimeSeriesTable& table, int every) override;
  void Figure(const std::string& name, const std::vector<PlotSeries>& series, const PlotOptions& options,
              const std::string& caption) override;
  void Text(const std::string& name, const std::string& text) override;
  void Finish(nlohmann::json& summary, const std::string& text) override;
  std::vector<std::string> files() const override { return files_; }
  const std::filesystem::path& dir() const { return writer_.dir(); }

 private:
  ResultsWriter writer_;
  bool figures_;
  std::vector<std::string> files_;
};

// Keeps everything in memory; figures are kept as their series.
class MemoryRecorder final : public Recorder {
 public:
  explicit MemoryRecorder(bool figures = false) : figures_(figures) {}
  bool figures() const override { return figures_; }
  void Csv(const std::string& name, const TimeSeriesTable& table, int every) override;
  void Figure(const std::string& name, const std::vector<PlotSeries>& series, const PlotOptions& options,
              const std::string& caption) override;
  void Text(const std::string& name, const std::string& text) override;
  void Finish(nlohmann::json& summary, const std::string& text) override;
  std::vector<std::string> files() const override;

  const std::map<std::string, TimeSeriesTable>& tables() const { return tables_; }
  const std::map<std::string, std::vector<PlotSeries>>& figure_series() const { return figure_series_; }
  const std::map<std::string, std::string>& texts() const { return texts_; }
  const nlohmann::json& summary() const { return summary_; }
  const std::string& text() const { return text_; }

 private:
  bool figures_;
  std::map<std::string, TimeSeriesTable> tables_;
  std::map<std::string, std::vector<PlotSeries>> figure_series_;
  std::map<std::string, std::string> texts_;
  std::vector<std::string> order_;
  nlohmann::json summary_;
  std::string text_;
};

}  // namespace concord::problems
