// The config registry: YAML and --set share one set of keys; errors name the key or the line.
#include <gtest/gtest.h>

#include "ppo/config.h"

using namespace kerb::ppo;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Config, RoundTripThroughYaml) {
  PpoConfig a = defaults_for("pendulum");
  a.lr = 1.25e-4;
  a.mlp_hidden = {32, 16};
  a.optimizer = "nonstationary_adam";
  PpoConfig b;
  apply_yaml_text(b, to_yaml(a), "test");
  EXPECT_EQ(to_yaml(a), to_yaml(b));
}

TEST(Config, ErrorsNameTheKeyOrLine) {
  PpoConfig c;
  EXPECT_NE(error_of([&] { set_key(c, "learning_rat", "1"); }).find("unknown config key 'learning_rat'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { set_key(c, "gama", "0.9"); }).find("did you mean 'gamma'"), std::string::npos);
  EXPECT_NE(error_of([&] { set_key(c, "epochs", "two"); }).find("'epochs': 'two' is not an integer"), std::string::npos);
  EXPECT_NE(error_of([&] { set_key(c, "norm_adv", "maybe"); }).find("true or false"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_yaml_text(c, "lr: 1e-4\nbogus: 3\n", "run.yaml"); }).find("run.yaml:2"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_yaml_text(c, "lr: [1, 2\n", "run.yaml"); }).find("malformed YAML"), std::string::npos);
  c = PpoConfig{};
  c.gamma = 1.5;
  EXPECT_NE(error_of([&] { validate(c); }).find("'gamma'"), std::string::npos);
  c = PpoConfig{};
  c.optimizer = "adamw";
  EXPECT_NE(error_of([&] { validate(c); }).find("'optimizer'"), std::string::npos);
  c = defaults_for("pendulum");
  c.trunk = "nature";
  EXPECT_NE(error_of([&] { validate(c); }).find("must be mlp for pendulum"), std::string::npos);
  c = defaults_for("ant");
  c.norm_adv_over = "epoch";
  EXPECT_NE(error_of([&] { validate(c); }).find("'norm_adv_over' must be minibatch or batch"), std::string::npos);
  c = defaults_for("ant");
  c.friction_low = 3;
  EXPECT_NE(error_of([&] { validate(c); }).find("'friction_low'"), std::string::npos);
  c = defaults_for("pendulum");
  c.friction_change_every = 1000;
  EXPECT_NE(error_of([&] { validate(c); }).find("are for the MuJoCo tasks, not pendulum"), std::string::npos);
  c = defaults_for("hopper");
  c.progress_plane = 20;
  EXPECT_NE(error_of([&] { validate(c); }).find("'progress_plane' is for carracing, not hopper"), std::string::npos);
  c = defaults_for("ant");
  c.indicator_bar = true;
  EXPECT_NE(error_of([&] { validate(c); }).find("'indicator_bar' is for carracing, not ant"), std::string::npos);
  c = defaults_for("carracing");
  c.progress_plane = -1;
  EXPECT_NE(error_of([&] { validate(c); }).find("'progress_plane' must be in [0, 100000]"), std::string::npos);
  EXPECT_EQ(error_of([&] { validate(defaults_for("carracing")); }), "no error");
  EXPECT_EQ(error_of([&] { validate(defaults_for("pendulum")); }), "no error");
}

// Found by fuzz_config: a list holding a mapping (`[256, 256episodes:]`) or a key that is not a
// plain name made yaml-cpp throw its own exception out of the config reader (a crash in ppo-train).
TEST(Config, NestedStructuresAreErrorsNamingTheLine) {
  PpoConfig c;
  EXPECT_NE(error_of([&] { apply_yaml_text(c, "lr: 1e-4\nmlp_hidden: [256, 256episodes:]\n", "run.yaml"); })
                .find("run.yaml:2: 'mlp_hidden' lists something that is not a plain value"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_yaml_text(c, "mlp_hidden: [[64], 64]\n", "run.yaml"); }).find("not a plain value"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_yaml_text(c, "[lr]: 1\n", "run.yaml"); }).find("run.yaml:1: a key must be a plain name"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_yaml_text(c, "{a: 1}: 2\n", "run.yaml"); }).find("a key must be a plain name"),
            std::string::npos);
}

TEST(Config, LongsAcceptScientificAndUnderscores) {
  PpoConfig c;
  set_key(c, "total_steps", "2e6");
  EXPECT_EQ(c.total_steps, 2000000);
  set_key(c, "total_steps", "1_000_000");
  EXPECT_EQ(c.total_steps, 1000000);
  EXPECT_THROW(set_key(c, "total_steps", "1.5"), std::invalid_argument);
}

// A number a key's type cannot hold is an error naming the key and the range, not a wrap or a clamp
// (--steps 1e20 used to become 0 updates and "done").
TEST(Config, IntegersOutsideTheirTypeAreErrorsNamingKeyAndRange) {
  PpoConfig c;
  EXPECT_NE(error_of([&] { set_key(c, "total_steps", "100000000000000000000"); })
                .find("'total_steps': '100000000000000000000' is outside what the key can hold, [-9223372036854775808, "
                      "9223372036854775807]"),
            std::string::npos);
  EXPECT_NE(error_of([&] { set_key(c, "total_steps", "1e20"); }).find("outside what the key can hold"), std::string::npos);
  EXPECT_NE(error_of([&] { set_key(c, "epochs", "5e9"); }).find("'epochs': '5e9' is outside what the key can hold, [-2147483648, 2147483647]"),
            std::string::npos);
  EXPECT_NE(error_of([&] { set_key(c, "seed", "-1"); }).find("[0, 18446744073709551615]"), std::string::npos);
  set_key(c, "seed", "18446744073709551615");  // exact, where a double would round
  EXPECT_EQ(c.seed, 18446744073709551615ull);
  EXPECT_NE(error_of([&] { set_key(c, "epochs", "nan"); }).find("is not an integer"), std::string::npos);
  c = PpoConfig{};
  c.total_steps = 1'000'000'000'001;
  EXPECT_NE(error_of([&] { validate(c); }).find("'total_steps' must be in [1, 1e12]"), std::string::npos);
}

TEST(Config, RecipesAreFilesOfKnownKeys) {
  for (const auto& name : recipe_names()) {
    // On the defaults of the task the recipe names (carracing_4m), else of a MuJoCo task, as ppo-train does.
    PpoConfig probe = defaults_for("ant");
    ASSERT_NO_THROW(apply_yaml_file(probe, recipe_path(name))) << name;
    PpoConfig c = defaults_for(probe.env, probe.continuous);
    ASSERT_NO_THROW(apply_yaml_file(c, recipe_path(name))) << name;
    EXPECT_NO_THROW(validate(c)) << name;
    EXPECT_EQ(resolve_config_path(name), recipe_path(name));
  }
  PpoConfig c = defaults_for("hopper");
  apply_yaml_file(c, recipe_path("dohare"));
  EXPECT_EQ(c.mlp_hidden, (std::vector<int>{256, 256}));
  EXPECT_EQ(c.activation, "relu");
  EXPECT_EQ(c.init, "lecun");
  EXPECT_EQ(c.minibatches, 16);
  EXPECT_EQ(c.max_grad_norm, 0);
  EXPECT_FALSE(c.norm_obs);
  EXPECT_THROW(recipe_path("sb3"), std::invalid_argument);
  try {
    resolve_config_path("no-such-file.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cleanrl, dohare"), std::string::npos) << e.what();
  }
  PpoConfig bad = defaults_for("hopper");
  set_key(bad, "activation", "sigmoid");
  EXPECT_THROW(validate(bad), std::invalid_argument);
  PpoConfig pixels = defaults_for("carracing");
  set_key(pixels, "norm_obs", "true");
  EXPECT_THROW(validate(pixels), std::invalid_argument);
  PpoConfig peak = defaults_for("carracing");
  set_key(peak, "beta_action", "median");
  EXPECT_NE(error_of([&] { validate(peak); }).find("beta_action"), std::string::npos);
}
