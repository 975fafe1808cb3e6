// SVG plots, the results folder (CSV and MAT series) and the progress reporter.

#include "concord/problems/svg_plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "concord/problems/progress_reporter.h"
#include "concord/problems/results_writer.h"
#include "support/checkers.h"

namespace concord::problems {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::vector<PlotSeries> ThreeSines() {
  std::vector<PlotSeries> s(3);
  for (int k = 0; k < 3; ++k) {
    s[k].label = "x_" + std::to_string(k);
    for (int i = 0; i <= 100; ++i) {
      s[k].x.push_back(0.1 * i);
      s[k].y.push_back(std::sin(0.1 * i + k));
    }
  }
  return s;
}

// Minimal well-formedness: every opened element is closed in order.
bool WellFormed(const std::string& xml) {
  std::vector<std::string> stack;
  std::regex tag(R"(<(/?)([a-zA-Z][a-zA-Z0-9]*)[^>]*?(/?)>)");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::string closing = (*it)[1], name = (*it)[2], self = (*it)[3];
    if (!self.empty()) continue;
    if (closing.empty()) {
      stack.push_back(name);
    } else {
      if (stack.empty() || stack.back() != name) return false;
      stack.pop_back();
    }
  }
  return stack.empty();
}

TEST(SvgPlot, OnePolylinePerSeriesLegendTicksLabels) {
  PlotOptions o;
  o.title = "states";
  o.y_label = "x";
  const std::string svg = RenderSvgPlot(ThreeSines(), o);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_TRUE(WellFormed(svg));
  EXPECT_EQ(Count(svg, "<polyline"), 3);
  EXPECT_EQ(Count(svg, ">x_0</text>") + Count(svg, ">x_1</text>") + Count(svg, ">x_2</text>"), 3);
  EXPECT_NE(svg.find(">states</text>"), std::string::npos);
  EXPECT_NE(svg.find(">t (s)</text>"), std::string::npos);
  // x from 0 to 10: ticks 0, 2, 4, 6, 8, 10 with their numbers.
  for (const char* t : {">0</text>", ">2</text>", ">10</text>"}) EXPECT_NE(svg.find(t), std::string::npos) << t;
  // Each polyline has the 101 points of its series.
  std::regex pts(R"re(points="([^"]*)")re");
  int lines = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), pts); it != std::sregex_iterator(); ++it, ++lines)
    EXPECT_EQ(Count((*it)[1], ","), 101);
  EXPECT_EQ(lines, 3);
}

TEST(SvgPlot, NonFiniteValuesSplitLinesAndLogAxisDropsNonPositive) {
  PlotSeries s;
  s.label = "err";
  for (int i = 0; i < 10; ++i) {
    s.x.push_back(i);
    s.y.push_back(i == 5 ? std::nan("") : std::pow(10.0, -i));
  }
  PlotOptions o;
  o.log_y = true;
  const std::string svg = RenderSvgPlot({s}, o);
  EXPECT_TRUE(WellFormed(svg));
  EXPECT_EQ(Count(svg, "<polyline"), 2);  // split at the NaN
  EXPECT_NE(svg.find(">1e-8</text>"), std::string::npos);
  EXPECT_NE(svg.find("(log scale)"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(SvgPlot, MarkersAndEscaping) {
  PlotSeries ev;
  ev.label = "events <agent 1> & more";
  ev.markers = true;
  ev.x = {1, 2, 3};
  ev.y = {1, 1, 1};
  const std::string svg = RenderSvgPlot({ev}, PlotOptions{});
  EXPECT_TRUE(WellFormed(svg));
  EXPECT_EQ(Count(svg, "<circle"), 3);
  EXPECT_NE(svg.find("events &lt;agent 1&gt; &amp; more"), std::string::npos);
}

// The x and y pixel lengths of one unit, from the first and last ticks' labels and positions.
double PixelsPerUnit(const std::string& svg, const std::string& group, const char* coordinate) {
  const size_t g = svg.find("<g class=\"" + group + "\">");
  const size_t end = svg.find("</g>", g);
  const std::regex tick(
      std::string("<text ") +
      (coordinate[0] == 'x' ? "x=\"([-0-9.e]+)\" y=\"[-0-9.e]+\"" : "x=\"[-0-9.e]+\" y=\"([-0-9.e]+)\"") +
      "[^>]*>([-0-9.e]+)</text>");
  std::vector<std::pair<double, double>> ticks;  // (pixel, value)
  const std::string part = svg.substr(g, end - g);
  for (auto it = std::sregex_iterator(part.begin(), part.end(), tick); it != std::sregex_iterator(); ++it)
    ticks.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  if (ticks.size() < 2) return 0.0;
  return std::abs((ticks.back().first - ticks.front().first) / (ticks.back().second - ticks.front().second));
}

// A circle of radius 4 on a wide picture: equal axes give one unit the same
// length on both axes (the y label positions are shifted by 4 px, which
// cancels in the difference), so the circle is drawn as a circle.
TEST(SvgPlot, EqualAxesDrawCirclesAsCircles) {
  PlotSeries circle;
  circle.label = "circle";
  for (int k = 0; k <= 100; ++k) {
    circle.x.push_back(4 * std::cos(2 * M_PI * k / 100));
    circle.y.push_back(4 * std::sin(2 * M_PI * k / 100));
  }
  PlotOptions o;
  o.width_px = 900;
  o.height_px = 400;
  const std::string plain = RenderSvgPlot({circle}, o);
  o.equal_axes = true;
  const std::string equal = RenderSvgPlot({circle}, o);
  EXPECT_TRUE(WellFormed(equal));
  const double px = PixelsPerUnit(equal, "xticks", "x"), py = PixelsPerUnit(equal, "yticks", "y");
  ASSERT_GT(px, 0);
  EXPECT_NEAR(px / py, 1.0, 1e-3);
  EXPECT_GT(PixelsPerUnit(plain, "xticks", "x") / PixelsPerUnit(plain, "yticks", "y"), 1.5);  // an ellipse
}

// A long series is thinned to about max_points_per_series, keeping its ends
// and its extremes; a marker series never is.
TEST(SvgPlot, LongSeriesAreThinnedKeepingExtremes) {
  PlotSeries s;
  s.label = "long";
  for (int i = 0; i < 100000; ++i) {
    s.x.push_back(i);
    s.y.push_back(i == 71234 ? 50.0 : i == 3 ? -50.0 : std::sin(0.01 * i));
  }
  const PlotSeries t = ThinnedForPlot(s, 2000);
  EXPECT_LE(t.x.size(), 2000u);
  EXPECT_GE(t.x.size(), 1000u);
  EXPECT_EQ(t.x.front(), 0.0);
  EXPECT_EQ(t.x.back(), 99999.0);
  EXPECT_EQ(*std::max_element(t.y.begin(), t.y.end()), 50.0);
  EXPECT_EQ(*std::min_element(t.y.begin(), t.y.end()), -50.0);
  EXPECT_TRUE(std::is_sorted(t.x.begin(), t.x.end()));
  PlotOptions o;
  const std::string svg = RenderSvgPlot({s}, o);
  EXPECT_LT(svg.size(), 60000u);  // not the 100000 points
  s.markers = true;
  EXPECT_EQ(ThinnedForPlot(s, 2000).x.size(), s.x.size());
}

// Series without a label get no legend entry (a swarm's robots).
TEST(SvgPlot, UnlabelledSeriesHaveNoLegendEntry) {
  std::vector<PlotSeries> robots(50);
  for (auto& r : robots) r.x = {0, 1}, r.y = {0, 1};
  robots[0].label = "the only label";
  const std::string svg = RenderSvgPlot(robots, PlotOptions{});
  const size_t legend = svg.find("<g class=\"legend\">");
  ASSERT_NE(legend, std::string::npos);
  EXPECT_EQ(Count(svg.substr(legend), "<text"), 1);
}

TEST(SvgPlot, NiceTicks) {
  const std::vector<double> t = NiceTicks(0.0, 1.0, 5);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_DOUBLE_EQ(t[1], 0.2);
  const std::vector<double> u = NiceTicks(-3.3, 7.1, 6);
  EXPECT_DOUBLE_EQ(u.front(), -2.0);
  EXPECT_DOUBLE_EQ(u[1] - u[0], 2.0);
}

TEST(ResultsWriter, FolderWithCsvSummaryFigureAndIndex) {
  const std::filesystem::path dir = std::filesystem::path(CONCORD_BINARY_DIR) / "results_writer_test_tmp";
  std::filesystem::remove_all(dir);
  ResultsWriter w(dir, "demo");
  TimeSeriesTable table;
  table.columns = {"t_s", "x_0", "x_1"};
  for (int i = 0; i < 10; ++i) table.AddRow({0.1 * i, 1.0 * i, 0.1 + i});
  EXPECT_THROW(table.AddRow({1.0}), std::invalid_argument);
  w.WriteCsv("states", table, 3);
  w.WriteFigure("states", ThreeSines(), PlotOptions{"states", "t (s)", "x"});
  w.WriteSummary({{"final_disagreement", 1.5e-3}, {"events_per_agent", {3, 4}}, {"periodic", {{"events", 10}}}});
  w.WriteIndex();
  std::ifstream csv(dir / "states.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "t_s,x_0,x_1");
  int rows = 0;
  std::string last;
  while (std::getline(csv, line)) ++rows, last = line;
  EXPECT_EQ(rows, 4);  // rows 0, 3, 6 and the last (9)
  EXPECT_EQ(last.substr(0, 3), "0.9");
  std::ifstream js(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_DOUBLE_EQ(j["final_disagreement"].get<double>(), 1.5e-3);
  std::ifstream ih(dir / "index.html");
  std::stringstream html;
  html << ih.rdbuf();
  EXPECT_NE(html.str().find("<img src=\"states.svg\""), std::string::npos);
  EXPECT_NE(html.str().find("periodic.events"), std::string::npos);
  EXPECT_NE(html.str().find("href=\"states.csv\""), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "states.svg"));
}

// The MAT series hold the CSV's rows (read back by scipy.io.loadmat,
// tests/tools/mat_readback.py dump); the folder lists and links them.
TEST(ResultsWriter, MatSeriesHoldTheCsvRowsAndNamesMustBeMatlabIdentifiers) {
  SeriesFormat f = SeriesFormat::kCsv;
  EXPECT_TRUE(ParseSeriesFormat("mat", &f));
  EXPECT_EQ(f, SeriesFormat::kMat);
  EXPECT_FALSE(ParseSeriesFormat("MAT", &f));
  EXPECT_FALSE(ParseSeriesFormat("", &f));
  EXPECT_STREQ(SeriesFormatName(SeriesFormat::kCsv), "csv");
  const std::filesystem::path dir = concord::testing::ScratchFolder("results_writer", "mat");
  ResultsWriter w(dir, "demo", SeriesFormat::kMat);
  TimeSeriesTable table;
  table.columns = {"t_s", "x_0", "x_1"};
  for (int i = 0; i < 10; ++i) table.AddRow({0.1 * i, 1.0 * i, 0.1 + i});
  w.WriteSeries("states", table, 3);
  EXPECT_THROW(w.WriteMat("t", table), std::invalid_argument);
  EXPECT_THROW(w.WriteMat("columns", table), std::invalid_argument);
  EXPECT_THROW(w.WriteMat("2states", table), std::invalid_argument);
  EXPECT_EQ(w.series_files(), std::vector<std::string>{"states.mat"});
  nlohmann::json summary = nlohmann::json::object();
  w.Finish(summary, "note");
  EXPECT_EQ(summary["files"], nlohmann::json({"states.mat", "summary.json", "index.html"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "states.csv"));
  EXPECT_NE(concord::testing::ReadText(dir / "index.html").find("href=\"states.mat\""), std::string::npos);
  const auto r =
      concord::testing::RunCommand("/usr/bin/python3 '" + concord::testing::SourcePath("tests/tools/mat_readback.py") +
                                   "' dump '" + (dir / "states.mat").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(r.out);
  EXPECT_EQ(m.size(), 3u) << m.dump();
  EXPECT_EQ(m["t"]["shape"], nlohmann::json({4, 1}));  // rows 0, 3, 6 and the last (9)
  EXPECT_EQ(m["t"]["value"], nlohmann::json({0.0, 0.1 * 3, 0.1 * 6, 0.1 * 9}));
  EXPECT_EQ(m["states"]["shape"], nlohmann::json({4, 2}));
  EXPECT_EQ(m["states"]["value"],
            nlohmann::json({0.0, 3.0, 6.0, 9.0, 0.1 + 0, 0.1 + 3, 0.1 + 6, 0.1 + 9}));  // by column
  ASSERT_EQ(m["columns"]["value"].size(), 2u);
  EXPECT_EQ(m["columns"]["value"][0]["value"], "x_0");
  EXPECT_EQ(m["columns"]["value"][1]["value"], "x_1");
}

TEST(ProgressReporter, SilentWhenDisabledOrJson) {
  ProgressReporter off(false);
  off.Begin("x");
  off.Update(0.5);
  off.End();
  EXPECT_EQ(off.draws(), 0);
  // Tests run with stderr redirected or not; --json always silences.
  ProgressReporter json = ProgressReporter::Automatic(true);
  EXPECT_FALSE(json.enabled());
  ProgressReporter on(true);
  on.Begin("task");
  on.Update(0.5, "half");
  on.End();
  EXPECT_EQ(on.draws(), 3);
}

}  // namespace
}  // namespace concord::problems
