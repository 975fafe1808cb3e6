// The figure explorer's data: the same thinned series the SVG draws, as a
// script keyed by its own address; the explorer is self-contained.

#include "concord/problems/plot_explorer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace concord::problems {
namespace {

TEST(PlotDataScript, TheSvgsThinnedSeriesWithNullForNonFinite) {
  PlotSeries s;
  s.label = "x </script>";
  for (int i = 0; i < 10000; ++i) {
    s.x.push_back(0.001 * i);
    s.y.push_back(i == 5 ? std::numeric_limits<double>::quiet_NaN() : std::sin(0.001 * i));
  }
  PlotOptions o;
  o.title = "t";
  o.max_points_per_series = 400;
  const std::string js = PlotDataScript({s}, o, "fig");
  EXPECT_EQ(js.find("</script>"), std::string::npos);
  const size_t start = js.find("= {"), end = js.rfind("};");
  ASSERT_NE(start, std::string::npos);
  const nlohmann::json data = nlohmann::json::parse(js.substr(start + 2, end - start - 1));
  ASSERT_EQ(data["series"].size(), 1u);
  const auto& x = data["series"][0]["x"];
  EXPECT_EQ(x.size(), ThinnedForPlot(s, 400).x.size());
  EXPECT_LE(x.size(), 400u);
  EXPECT_TRUE(data["series"][0]["y"][1].is_null() || data["series"][0]["y"][2].is_null());  // the NaN kept as null
  EXPECT_EQ(data["series"][0]["colour"], SeriesColour(s, 0));
  EXPECT_NE(js.find("document.currentScript"), std::string::npos);
}

TEST(PlotExplorerScript, SelfContained) {
  const std::string js = PlotExplorerScript();
  for (const char* needle : {"figure[data-plot]", "data-x-range", "dblclick", "readout"})
    EXPECT_NE(js.find(needle), std::string::npos) << needle;
  for (const char* banned : {"fetch(", "XMLHttpRequest", "http://", "https://", "import "})
    EXPECT_EQ(js.find(banned), std::string::npos) << banned;
}

}  // namespace
}  // namespace concord::problems
