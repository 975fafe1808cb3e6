// The swarm animation's data: frames thinned within both budgets, positions
// rounded, sizes checked; the player is self-contained.

#include "concord/problems/swarm_animation.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace concord::problems {
namespace {

TEST(SwarmFrameIndices, EvenlySpacedWithinBothBudgets) {
  SwarmAnimationOptions o;
  o.max_frames = 400;
  o.max_coordinates = 250000;
  const auto all = SwarmFrameIndices(100, 2, o);
  ASSERT_EQ(all.size(), 100u);  // fewer samples than frames: every one
  const auto few = SwarmFrameIndices(3001, 1000, o);
  EXPECT_LE(few.size() * 1000 * 2, 250000u);  // the coordinate budget binds: 125 frames
  EXPECT_GE(few.size(), 120u);
  EXPECT_EQ(few.front(), 0u);
  EXPECT_EQ(few.back(), 3000u);
  const auto many = SwarmFrameIndices(100000, 2, o);
  EXPECT_LE(many.size(), 400u);
  EXPECT_EQ(many.back(), 99999u);
  for (size_t k = 1; k < many.size(); ++k) EXPECT_GT(many[k], many[k - 1]);
}

TEST(SwarmDataScript, PushesRoundedPositionsAndChecksSizes) {
  SwarmTrack t;
  t.title = "two </script> robots";
  t.t_s = {0.0, 0.5};
  t.positions = {{{0.12345, -1.0}, {2.0, 3.0}}, {{0.2, -0.9996}, {2.1, 2.9}}};
  t.goals = {{1.0, 1.0}, {-1.0, -1.0}};
  t.obstacle_centres = {{0.0, 0.0}};
  t.obstacle_radii_m = {0.1};
  const std::string js = SwarmDataScript(t);
  EXPECT_EQ(js.find("</script>"), std::string::npos);  // cannot end the page's script
  const std::string prefix = "(window.concordSwarms = window.concordSwarms || []).push(";
  ASSERT_EQ(js.rfind(prefix, 0), 0u);
  const size_t end = js.rfind(");");
  const nlohmann::json data = nlohmann::json::parse(js.substr(prefix.size(), end - prefix.size()));
  EXPECT_EQ(data["robots"], 2);
  ASSERT_EQ(data["xy"].size(), 8u);
  EXPECT_DOUBLE_EQ(data["xy"][0].get<double>(), 0.123);  // rounded to 1 mm
  EXPECT_DOUBLE_EQ(data["xy"][5].get<double>(), -1.0);
  EXPECT_EQ(data["goals"].size(), 4u);
  EXPECT_EQ(data["obstacles"][0].size(), 3u);
  t.goals.pop_back();
  EXPECT_THROW(SwarmDataScript(t), std::invalid_argument);
}

TEST(SwarmPlayerScript, SelfContainedWithPlayPauseAndScrub) {
  const std::string js = SwarmPlayerScript();
  for (const char* needle : {"concord-swarm", "data-frame", "type = \"range\"", "play", "pause", "canvas"})
    EXPECT_NE(js.find(needle), std::string::npos) << needle;
  for (const char* banned : {"fetch(", "XMLHttpRequest", "http://", "https://", "import "})
    EXPECT_EQ(js.find(banned), std::string::npos) << banned;  // works offline from file://
}

}  // namespace
}  // namespace concord::problems
