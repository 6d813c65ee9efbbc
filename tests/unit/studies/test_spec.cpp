// Study files: parsing, sweep expansion, resolved run configs, and errors that name the line.
#include <gtest/gtest.h>

#include "yaml_errors.h"

#include "ppo/config.h"
#include "studies/spec.h"

using namespace kerb::studies;

namespace {

const char* kGood = R"(name: demo
description: a test study
base: {env: pendulum, lr_schedule: constant}
configs:
  - {name: adam, beta1: 0.9, beta2: 0.999}
  - {name: ns, optimizer: nonstationary_adam}
grid: {lr: [0.001, 0.0003]}
seeds: [3, 7]
budget: 40000
eval: {every: 10000, episodes: 4}
workers: 2
threads: 1
collapse: {threshold: -400, floor: -1400, delta: 0.25}
bootstrap: {reps: 500}
)";

std::string error_of(const std::string& text) {
  return kerb::test::yaml_error([](const std::string& t, const std::string& p) { return parse_study(t, p); }, text);
}
std::string with(const std::string& from, const std::string& to) { return kerb::test::replaced(kGood, from, to); }

}  // namespace

TEST(StudySpec, ExpandsConfigsTimesGridTimesSeeds) {
  const StudySpec s = parse_study(kGood, "t.yaml");
  EXPECT_EQ(s.name, "demo");
  ASSERT_EQ(s.configs.size(), 4u);
  EXPECT_EQ(s.configs[0].name, "adam,lr=0.001");
  EXPECT_EQ(s.configs[3].name, "ns,lr=0.0003");
  ASSERT_EQ(s.runs.size(), 8u);
  EXPECT_EQ(s.runs[0].id, "adam,lr=0.001-s3");
  EXPECT_EQ(s.out, "results/demo");
  EXPECT_EQ(s.baseline, "adam,lr=0.001");
  const auto& c = s.runs[1].cfg;  // adam, lr 1e-3, seed 7
  EXPECT_EQ(c.env, "pendulum");
  EXPECT_EQ(c.trunk, "mlp");  // the task's defaults came first
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.total_steps, 40000);
  EXPECT_EQ(c.eval_every, 10000);
  EXPECT_EQ(c.eval_episodes, 4);
  EXPECT_EQ(c.threads, 1);
  EXPECT_DOUBLE_EQ(c.lr, 0.001);
  EXPECT_DOUBLE_EQ(c.beta2, 0.999);
  EXPECT_EQ(c.lr_schedule, "constant");
  EXPECT_EQ(s.runs[6].cfg.optimizer, "nonstationary_adam");
  EXPECT_DOUBLE_EQ(s.collapse.delta, 0.25);
  EXPECT_EQ(s.bootstrap.reps, 500);
}

TEST(StudySpec, OnlyChoosesConfigsOrRunsAndListsTheConfigsOnAMiss) {
  const StudySpec s = parse_study(kGood, "t.yaml");
  EXPECT_EQ(describe_runs(s), "4 configs x 2 seeds = 8 runs");
  const StudySpec c = select_runs(s, {"ns,lr=0.0003", "adam,lr=0.001-s7"});
  std::vector<std::string> ids;
  for (const auto& r : c.runs) ids.push_back(r.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"adam,lr=0.001-s7", "ns,lr=0.0003-s3", "ns,lr=0.0003-s7"}));
  EXPECT_EQ(describe_runs(c), "3 of its 8 runs (--only)");
  try {
    select_runs(s, {"adam,lr=0.001", "adam,lr=0.001-s9"});
    FAIL() << "a name that chooses no run was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'adam,lr=0.001-s9' is neither a config nor a run"), std::string::npos) << what;
    EXPECT_NE(what.find("ns,lr=0.001, ns,lr=0.0003"), std::string::npos) << what;
    EXPECT_NE(what.find("CONFIG-sSEED (seeds 3..7)"), std::string::npos) << what;
  }
}

TEST(StudySpec, ZipPairsAxesAndSeedCountsFromOne) {
  const StudySpec s = parse_study(R"(base: {env: pendulum}
zip: {beta1: [0.9, 0.99], beta2: [0.999, 0.99]}
seeds: 3
budget: 1000
collapse: {threshold: -400, floor: -1400}
)",
                                  "dir/zipped.yaml");
  EXPECT_EQ(s.name, "zipped");
  ASSERT_EQ(s.configs.size(), 2u);
  EXPECT_EQ(s.configs[1].name, "beta1=0.99,beta2=0.99");
  ASSERT_EQ(s.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(s.runs[3].cfg.beta1, 0.99);
}

TEST(StudySpec, ErrorsNameTheLineAndTheFix) {
  EXPECT_NE(error_of(with("workers: 2", "wrokers: 2")).find("t.yaml:11: unknown key 'wrokers'"), std::string::npos);
  EXPECT_NE(error_of(with("beta1: 0.9,", "beta_1: 0.9,")).find("did you mean 'beta1'"), std::string::npos);
  EXPECT_NE(error_of(with("budget: 40000", "budget: lots")).find("t.yaml:9: 'budget' needs a whole number"),
            std::string::npos);
  EXPECT_NE(error_of(with("lr_schedule: constant", "seed: 4")).find("'seed' is set by the study; use 'seeds'"),
            std::string::npos);
  EXPECT_NE(error_of(with("grid: {lr: [0.001, 0.0003]}", "grid: {lr: []}")).find("non-empty list"), std::string::npos);
  EXPECT_NE(error_of(with("grid: {lr: [0.001, 0.0003]}", "zip: {lr: [0.001, 0.0003], clip: [0.2]}"))
                .find("zipped lists pair up"),
            std::string::npos);
  EXPECT_NE(error_of(with("name: ns,", "name: adam,")).find("both named 'adam,lr=0.001'"), std::string::npos);
  EXPECT_NE(error_of(with("configs:\n  - {name: adam, beta1: 0.9, beta2: 0.999}\n  - {name: ns, optimizer: "
                          "nonstationary_adam}\n",
                          "configs: []\n"))
                .find("non-empty list"),
            std::string::npos);
  EXPECT_NE(error_of(with("collapse: {threshold: -400, floor: -1400, delta: 0.25}\n", "")).find("'collapse' is required"),
            std::string::npos);
  EXPECT_NE(error_of(with("delta: 0.25", "delta: 2")).find("'delta' must be in (0, 1)"), std::string::npos);
  EXPECT_NE(error_of(with("beta2: 0.999}", "beta2: 1.5}")).find("beta2"), std::string::npos);
  EXPECT_NE(error_of("name: [unclosed\n").find("malformed YAML"), std::string::npos);
  EXPECT_NE(error_of(with("seeds: [3, 7]", "seeds: [3, 3]")).find("lists a seed twice"), std::string::npos);
  EXPECT_EQ(error_of(kGood), "(no error)");
  // No `name:` and a file name that cannot name a directory.
  try {
    parse_study(with("name: demo\n", ""), "dir/my study.yaml");
    FAIL() << "a study named by an unsafe file stem was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("set `name:`"), std::string::npos) << e.what();
  }
}

// A mapping or a list where a plain value belongs made yaml-cpp's own exception escape the parser.
TEST(StudySpec, ValuesOfTheWrongKindNameTheLine) {
  EXPECT_NE(error_of(with("name: demo", "name: {a: 1}")).find("t.yaml:1: "), std::string::npos);
  EXPECT_NE(error_of(with("name: demo", "name: {a: 1}")).find("has the wrong type"), std::string::npos);
  EXPECT_NE(error_of(with("description: a test study", "description: [x, y]")).find("t.yaml:2: "), std::string::npos);
  EXPECT_NE(error_of(with("name: adam,", "name: [adam],")).find("has the wrong type"), std::string::npos);
  EXPECT_NE(error_of(kGood + std::string("backend: {x: 1}\n")).find("t.yaml:15: "), std::string::npos);
}

TEST(StudySpec, OutOfRangeRunConfigNamesTheConfig) {
  // Each key is valid alone; the combination is not (an MLP is required for pendulum).
  const std::string e = error_of(with("{name: ns, optimizer: nonstationary_adam}", "{name: ns, trunk: nature}"));
  EXPECT_NE(e.find("config 'ns,lr=0.001'"), std::string::npos) << e;
  EXPECT_NE(e.find("trunk"), std::string::npos) << e;
}

TEST(StudySpec, ShippedStudiesParseAndBareNamesResolve) {
  for (const char* name : {"adam_betas", "adam_betas_quick"}) {
    const StudySpec s = load_study(name);
    EXPECT_EQ(s.name, name);
    EXPECT_GE(s.configs.size(), 4u);
    EXPECT_GE(s.seeds.size(), 5u);
  }
  EXPECT_THROW(load_study("no_such_study"), std::invalid_argument);
}

// What the main job runs is what the studies measured: `ppo-train --continuous` on its defaults is
// carracing_laps' gamma_0.995_logstd_2 config, `--config carracing_4m` is carracing_recipe's,
// `--config carracing_cnn` is carracing_cnn's (the two-run recipe's members),
// `--config carracing_cnn_skips` is carracing_cnn_skips' (the same with the skip aid), and the
// studies made before the defaults changed still resolve to the old defaults' gaussian.
TEST(StudySpec, TheMainJobsRecipesAreTheConfigsTheStudiesMeasured) {
  using kerb::ppo::PpoConfig;
  // A ppo-train config as a study's run of the given config and seed would be given it.
  auto as_run = [](PpoConfig c, const std::string& study, const std::string& config, std::uint64_t seed) {
    const StudySpec s = load_study(study);
    const StudyConfig* found = nullptr;
    for (const auto& sc : s.configs)
      if (sc.name == config) found = &sc;
    if (!found) throw std::invalid_argument(study + " has no config " + config);
    const PpoConfig run = resolve_run_config(s, *found, seed);
    for (const auto& [key, study_key] : study_owned_keys()) kerb::ppo::set_key(c, key, kerb::ppo::get_key(run, key));
    return std::make_pair(kerb::ppo::to_yaml(c), kerb::ppo::to_yaml(run));
  };
  const PpoConfig main_job = kerb::ppo::defaults_for("carracing", true);
  const auto [defaults, laps] = as_run(main_job, "carracing_laps", "gamma_0.995_logstd_2", 1);
  EXPECT_EQ(defaults, laps);

  PpoConfig four = main_job;
  kerb::ppo::apply_yaml_file(four, kerb::ppo::recipe_path("carracing_4m"));
  const auto [recipe, study] = as_run(four, "carracing_recipe", "gamma_0.995_logstd_2_4m", 3);
  EXPECT_EQ(recipe, study);
  EXPECT_EQ(four.total_steps, 4'000'000);

  PpoConfig cnn = main_job;
  kerb::ppo::apply_yaml_file(cnn, kerb::ppo::recipe_path("carracing_cnn"));
  const auto [cnn_recipe, cnn_study] = as_run(cnn, "carracing_cnn", "cnn1", 3);
  EXPECT_EQ(cnn_recipe, cnn_study);
  EXPECT_EQ(cnn.cnn_width, 1.0);

  PpoConfig skips = main_job;
  kerb::ppo::apply_yaml_file(skips, kerb::ppo::recipe_path("carracing_cnn_skips"));
  const auto [skips_recipe, skips_study] = as_run(skips, "carracing_cnn_skips", "cnn1_skip5", 18);
  EXPECT_EQ(skips_recipe, skips_study);
  EXPECT_EQ(skips.skip_penalty, 5.0);

  PpoConfig old = main_job;
  old.gamma = 0.99;
  old.log_std_schedule = "learned";
  old.log_std_final = -1.6;
  const auto [old_defaults, gaussian] = as_run(old, "carracing_laps", "gaussian", 2);
  EXPECT_EQ(old_defaults, gaussian);
  EXPECT_NE(defaults, old_defaults);
}

// A config with `learner: dqn` is dqn-train's: its keys, dqn-train's defaults, the study's keys.
TEST(StudySpec, DqnConfigsTakeDqnTrainsKeysAndDefaults) {
  const std::string text = R"(name: mixed
configs:
  - {name: ppo, continuous: false}
  - {name: dqn, learner: dqn, buffer_size: 5000, learning_starts: 1000}
seeds: 2
budget: 30000
eval: {every: 10000, episodes: 3}
threads: 1
collapse: {threshold: 500}
)";
  const StudySpec s = parse_study(text, "m.yaml");
  ASSERT_EQ(s.runs.size(), 4u);
  EXPECT_EQ(s.runs[0].learner, "ppo");
  EXPECT_NE(s.runs[0].config_yaml.find("clip: 0.2"), std::string::npos);
  const StudyRun& d = s.runs[3];
  EXPECT_EQ(d.learner, "dqn");
  EXPECT_EQ(d.id, "dqn-s2");
  for (const char* line : {"buffer_size: 5000\n", "seed: 2\n", "total_steps: 30000\n", "eval_every: 10000\n",
                           "eval_episodes: 3\n", "threads: 1\n", "double_dqn: true\n"})
    EXPECT_NE(d.config_yaml.find(line), std::string::npos) << line << d.config_yaml;
  // A PPO key in a DQN config, an unknown learner, a key neither knows.
  auto err = error_of(kerb::test::replaced(text, "buffer_size: 5000", "clip: 0.3"));
  EXPECT_NE(err.find("config 'dqn' (learner dqn)"), std::string::npos) << err;
  EXPECT_NE(err.find("'clip'"), std::string::npos) << err;
  err = error_of(kerb::test::replaced(text, "learner: dqn", "learner: sac"));
  EXPECT_NE(err.find("t.yaml:4"), std::string::npos) << err;
  EXPECT_NE(err.find("ppo or dqn"), std::string::npos) << err;
  err = error_of(kerb::test::replaced(text, "buffer_size: 5000", "bufer_size: 5000"));
  EXPECT_NE(err.find("t.yaml:4"), std::string::npos) << err;
  EXPECT_NE(err.find("unknown config key 'bufer_size'; did you mean 'buffer_size'?"), std::string::npos) << err;
  err = error_of(kerb::test::replaced(text, "buffer_size: 5000", "buffer_size: lots"));
  EXPECT_NE(err.find("'lots' is not an integer"), std::string::npos) << err;
}
