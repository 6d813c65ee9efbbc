// Scoring summaries: the quantiles and interquartile mean the eval commands report (numpy's and
// scipy's definitions, values worked by hand), the worst episodes, the JSON fields, and the check
// that a re-played episode is the one the evaluation drove.
#include <stdexcept>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "env/core/episodes.h"

using namespace kerb::env;

namespace {

EpisodeScores scores(std::vector<double> returns) {
  EpisodeScores s;
  s.returns = std::move(returns);
  for (std::size_t i = 0; i < s.returns.size(); ++i) {
    s.lengths.push_back(100 + static_cast<int>(i));
    s.lap_finished.push_back(i % 2 == 0);
    s.seeds.push_back(500 + i);
    s.off_road_steps.push_back(static_cast<int>(15 * i));
    s.wrong_way_steps.push_back(static_cast<int>(50 * (i % 3)));
    s.standing_steps.push_back(i == 2 ? 120 : 0);
    s.skipped_tiles.push_back(i < 3 ? 0 : static_cast<int>(i));
  }
  return s;
}

}  // namespace

TEST(Episodes, DistributionUsesNumpysQuantilesAndScipysTrimmedMean) {
  // Sorted: 1 2 3 4 5 6 7 8 9 10. numpy.percentile(x, 25) = 3.25, 50 -> 5.5, 5 -> 1.45, 95 -> 9.55;
  // trim_mean(x, 0.25) cuts 2 at each end: mean(3..8) = 5.5.
  const ScoreDistribution d = scores({10, 1, 9, 2, 8, 3, 7, 4, 6, 5}).distribution();
  EXPECT_DOUBLE_EQ(d.min, 1);
  EXPECT_DOUBLE_EQ(d.max, 10);
  EXPECT_NEAR(d.q05, 1.45, 1e-12);
  EXPECT_NEAR(d.q25, 3.25, 1e-12);
  EXPECT_NEAR(d.median, 5.5, 1e-12);
  EXPECT_NEAR(d.q75, 7.75, 1e-12);
  EXPECT_NEAR(d.q95, 9.55, 1e-12);
  EXPECT_NEAR(d.iqm, 5.5, 1e-12);
  // An outlier moves the mean, not the IQM: 1 2 3 100 cuts 1 at each end.
  EXPECT_NEAR(scores({100, 1, 2, 3}).distribution().iqm, 2.5, 1e-12);
  EXPECT_DOUBLE_EQ(scores({7}).distribution().median, 7);
  EXPECT_DOUBLE_EQ(scores({}).distribution().iqm, 0);
}

TEST(Episodes, WorstListsTheLowestFirstAndTheJsonCarriesIt) {
  const EpisodeScores s = scores({50, 20, 90, 20, 10, 70, 60});
  EXPECT_EQ(s.worst(3), (std::vector<std::size_t>{4, 1, 3}));  // ties in seed order
  EXPECT_EQ(s.worst(10).size(), 7u);
  const auto j = nlohmann::json::parse(scores_json(s, "dir", "carracing", true, 500, "deterministic"));
  EXPECT_EQ(j["returns"].size(), 7u);  // the older fields stay
  EXPECT_NEAR(j["distribution"]["median"].get<double>(), 50, 1e-12);
  ASSERT_EQ(j["worst"].size(), 5u);
  EXPECT_EQ(j["worst"][0]["seed"].get<std::uint64_t>(), 504u);
  EXPECT_EQ(j["worst"][0]["length"].get<int>(), 104);
  EXPECT_TRUE(j["worst"][0]["lap_finished"].get<bool>());
  EXPECT_EQ(j["worst"][4]["seed"].get<std::uint64_t>(), 506u);
  const std::string line = scores_summary(s, true);
  EXPECT_NE(line.find("worst 10.0 on track 504"), std::string::npos) << line;
  EXPECT_NE(line.find("lap finished 57%"), std::string::npos) << line;
  // Off the road 0 15 30 45 60 75 90 steps, backwards 0 50 100 0 50 100 0, standing only in the
  // third: 3, 4 and 1 at 50 or more.
  EXPECT_NE(line.find("3 episodes >= 50 steps off the road, 4 driving backwards, 1 standing still, 4 skipping tiles"),
            std::string::npos)
      << line;
  EXPECT_EQ(j["skipped_tiles"][5].get<int>(), 5);
  EXPECT_EQ(j["worst"][0]["skipped_tiles"].get<int>(), 4);
  EXPECT_EQ(j["standing_steps"][2].get<int>(), 120);
  EXPECT_EQ(j["worst"][0]["standing_steps"].get<int>(), 0);
  EXPECT_EQ(j["off_road_steps"][6].get<int>(), 90);
  EXPECT_EQ(j["worst"][0]["wrong_way_steps"].get<int>(), 50);
  EXPECT_EQ(j["worst"][0]["off_road_steps"].get<int>(), 60);
  const auto pendulum = nlohmann::json::parse(scores_json(s, "dir", "pendulum", true, 500, "deterministic"));
  EXPECT_FALSE(pendulum.contains("off_road_steps"));
}

TEST(Episodes, CheckReplayRefusesAnotherEpisode) {
  const EpisodeScores s = scores({50, 20, 90});
  EpisodeScores same = scores({20});
  same.lengths[0] = 101;
  EXPECT_NO_THROW(check_replay(s, 1, same));
  EpisodeScores other = same;
  other.returns[0] = 20.5;
  EXPECT_THROW(check_replay(s, 1, other), std::runtime_error);
  other = same;
  other.lengths[0] = 102;
  EXPECT_THROW(check_replay(s, 1, other), std::runtime_error);
}
