// make_env builds the env a run's config describes, the same for training and evaluation in what
// the agent observes.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "ppo/config.h"
#include "ppo/evaluate.h"

using namespace kerb::ppo;

// The observation a run's config asks for is the one its env gives, in training and evaluation.
TEST(MakeEnv, TheIndicatorBarIsInTheObservationOnlyWhenAskedFor) {
  PpoConfig c = defaults_for("carracing");
  for (const bool bar : {false, true}) {
    c.indicator_bar = bar;
    for (const bool for_evaluation : {false, true}) {
      const auto env = make_env(c, for_evaluation);
      std::vector<std::uint8_t> obs(env->spec().obs_bytes());
      env->reset(0, obs.data());
      // The newest frame's bottom rows: the bar is black below its gauges; the cropped frame shows
      // grass and road there (luminance ~ 100-165).
      const auto& shape = env->spec().obs_shape;  // (stack, rows, cols), oldest frame first
      const int rows = shape[1], cols = shape[2];
      const std::uint8_t* newest = obs.data() + static_cast<std::size_t>(shape[0] - 1) * rows * cols;
      double bottom = 0;
      for (int x = 0; x < cols; ++x) bottom += newest[(rows - 1) * cols + x];
      bottom /= cols;
      SCOPED_TRACE(std::string(bar ? "bar" : "crop") + (for_evaluation ? ", evaluation" : ", training"));
      if (bar)
        EXPECT_LT(bottom, 30);
      else
        EXPECT_GT(bottom, 80);
    }
  }
}
