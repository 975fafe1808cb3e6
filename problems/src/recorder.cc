#include "concord/problems/recorder.h"

namespace concord::problems {

FolderRecorder::FolderRecorder(const std::filesystem::path& dir, const std::string& title, bool figures,
                               SeriesFormat series_format)
    : writer_(dir, title, series_format), figures_(figures) {}

void FolderRecorder::Csv(const std::string& name, const TimeSeriesTable& table, int every) {
  writer_.WriteSeries(name, table, every);
}

void FolderRecorder::Figure(const std::string& name, const std::vector<PlotSeries>& series, const PlotOptions& options,
                            const std::string& caption) {
  if (figures_) writer_.WriteFigure(name, series, options, caption);
}

void FolderRecorder::Text(const std::string& name, const std::string& text) {
  if (figures_) writer_.WriteAttachment(name, text);
}

void FolderRecorder::Finish(nlohmann::json& summary, const std::string& text) {
  files_.clear();
  writer_.Finish(summary, text, &files_);
}

void MemoryRecorder::Csv(const std::string& name, const TimeSeriesTable& table, int every) {
  if (!tables_.count(name)) order_.push_back(name + ".csv");
  tables_[name] = table.Thinned(every);
}

void MemoryRecorder::Figure(const std::string& name, const std::vector<PlotSeries>& series, const PlotOptions&,
                            const std::string&) {
  if (!figures_) return;
  if (!figure_series_.count(name)) order_.push_back(name + ".svg");
  figure_series_[name] = series;
}

void MemoryRecorder::Text(const std::string& name, const std::string& text) {
  if (!figures_) return;
  if (!texts_.count(name)) order_.push_back(name);
  texts_[name] = text;
}

void MemoryRecorder::Finish(nlohmann::json& summary, const std::string& text) {
  summary["files"] = order_;
  summary_ = summary;
  text_ = text;
}

std::vector<std::string> MemoryRecorder::files() const { return order_; }

}  // namespace concord::problems
