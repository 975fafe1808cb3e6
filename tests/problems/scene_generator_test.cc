// The Chapter 6 scene generators (problems/scene_generator.h): the C++
// swap and crowd generators reproduce, from the same seeds, the scenes that
// problems/data/generate_ch6_scenarios.py (Python's random.Random) wrote into
// the shipped problem files (which keep 6 decimals); every random scene
// starts safe, checked here from the positions (every pair farther apart
// than D_s = 0.1 m, every robot farther than D_s + r from every obstacle);
// and the random scene keeps its stated ranges.

#include "concord/problems/scene_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "concord/problems/problem_loader.h"
#include "support/checkers.h"

namespace concord::problems {
namespace {

// Largest difference between two problems' starts and offsets (goals).
double SceneDifference(const Problem& a, const Problem& b) {
  EXPECT_EQ(a.num_agents(), b.num_agents());
  double d = 0;
  for (int i = 0; i < std::min(a.num_agents(), b.num_agents()); ++i)
    d = std::max(d, (a.agents[i].x0 - b.agents[i].x0).cwiseAbs().maxCoeff());
  const auto& oa = a.controller.at("offsets");
  const auto& ob = b.controller.at("offsets");
  EXPECT_EQ(oa.size(), ob.size());
  for (size_t i = 0; i < std::min(oa.size(), ob.size()); ++i)
    for (int k = 0; k < 2; ++k) d = std::max(d, std::abs(oa[i][k].get<double>() - ob[i][k].get<double>()));
  return d;
}

Problem Shipped(const std::string& name) {
  return LoadProblemFile(concord::testing::SourcePath("problems/data/" + name));
}

TEST(SceneGenerator, SwapReproducesTheShippedScenes) {
  // generate_ch6_scenarios.py: swap(n, radius, horizon, gamma, seed).
  struct Case {
    int n;
    double radius, horizon, gamma;
    std::uint64_t seed;
    const char* file;
  };
  for (const Case& c :
       {Case{10, 1.5, 60, 0.1, 10, "ch6_swap_n10.yaml"}, Case{100, 4.0, 160, 1.0, 100, "ch6_swap_n100.yaml"},
        Case{1000, 40.0, 240, 1.0, 1000, "ch6_swap_n1000.yaml"}}) {
    SwapSceneSpec spec;
    spec.agents = c.n;
    spec.radius_m = c.radius;
    spec.horizon_s = c.horizon;
    spec.gamma = c.gamma;
    spec.seed = c.seed;
    const Problem generated = LoadProblemString(SwapScene(spec), {}, "generated");
    EXPECT_LE(SceneDifference(generated, Shipped(c.file)), 5e-7) << c.file;
    EXPECT_DOUBLE_EQ(generated.controller.at("gamma").get<double>(), c.gamma);
  }
}

TEST(SceneGenerator, CrowdReproducesTheShippedScene) {
  CrowdSceneSpec spec;  // crowd(200, 5.0, 90, 1.0, 200)
  spec.agents = 200;
  spec.half_width_m = 5.0;
  spec.horizon_s = 90;
  spec.gamma = 1.0;
  spec.seed = 200;
  EXPECT_LE(SceneDifference(LoadProblemString(CrowdScene(spec), {}, "generated"), Shipped("ch6_crowd.yaml")), 5e-7);
}

TEST(SceneGenerator, RandomScenesStartSafeAndKeepTheirRanges) {
  RandomSceneSpec spec;
  spec.min_agents = 10;
  spec.max_agents = 120;
  spec.max_obstacles = 3;
  spec.obstacle_radius_min_m = 0.2;
  spec.obstacle_radius_max_m = 1.0;
  spec.qp = "alternate";
  std::set<int> sizes;
  int with_obstacles = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    spec.seed = seed;
    const Problem p = LoadProblemString(RandomScene(spec), {}, "seed " + std::to_string(seed));
    const int n = p.num_agents();
    sizes.insert(n);
    EXPECT_GE(n, spec.min_agents);
    EXPECT_LE(n, spec.max_agents);
    EXPECT_EQ(p.controller.at("qp").get<std::string>(), seed % 2 ? "distributed" : "centralized");
    const double ds = p.controller.at("safety_distance").get<double>();
    EXPECT_DOUBLE_EQ(ds, 0.1);
    const auto& offsets = p.controller.at("offsets");
    const nlohmann::json obstacles = p.controller.value("obstacles", nlohmann::json::array());
    with_obstacles += obstacles.empty() ? 0 : 1;
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd& xi = p.agents[i].x0;
      EXPECT_EQ(xi(2), 0.0);
      EXPECT_EQ(xi(3), 0.0);
      for (int j = i + 1; j < n; ++j)
        EXPECT_GE((xi.head(2) - p.agents[j].x0.head(2)).norm(), spec.min_separation_m)
            << seed << ": " << i << ", " << j;
      for (const auto& o : obstacles) {
        const double r = o.at("radius").get<double>();
        EXPECT_GE(r, spec.obstacle_radius_min_m);
        EXPECT_LE(r, spec.obstacle_radius_max_m);
        const Eigen::Vector2d c(o.at("position")[0].get<double>(), o.at("position")[1].get<double>());
        EXPECT_GT((xi.head(2) - c).norm(), ds + r) << "seed " << seed << " robot " << i;
      }
      const Eigen::Vector2d goal(offsets[i][0].get<double>(), offsets[i][1].get<double>());
      EXPECT_LE((goal - xi.head(2)).norm(), spec.goal_range_m + 1e-12) << "seed " << seed << " robot " << i;
      const double beta = p.agents[i].parameters.at("max_speed").get<double>();
      EXPECT_GE(beta, spec.speed_min);
      EXPECT_LE(beta, spec.speed_max);
    }
  }
  EXPECT_GE(sizes.size(), 20u);  // N is drawn, not fixed
  EXPECT_GE(with_obstacles, 10);
}

TEST(SceneGenerator, AnImpossibleSceneIsRefused) {
  CrowdSceneSpec spec;
  spec.agents = 400;
  spec.half_width_m = 1.0;  // 4 m² for 400 robots 0.4 m apart
  EXPECT_THROW(CrowdScene(spec), std::invalid_argument);
  RandomSceneSpec r;
  r.qp = "both";
  EXPECT_THROW(RandomScene(r), std::invalid_argument);
}

}  // namespace
}  // namespace concord::problems
