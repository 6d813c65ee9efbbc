#include "ppo/evaluate.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>

#include "env/carracing/carracing_agent_env.h"
#include "env/core/episode_trace.h"
#include "env/core/episodes.h"
#include "env/core/video.h"
#include "env/mujoco/locomotion_env.h"
#include "env/mujoco/offscreen.h"
#include "env/pendulum/pendulum.h"
#include "ppo/value_scale.h"

namespace kerb::ppo {


std::unique_ptr<env::Env> make_env(const PpoConfig& cfg, bool for_evaluation) {
  if (cfg.env == "pendulum") return std::make_unique<env::Pendulum>(200);
  if (env::is_locomotion_task(cfg.env)) {
    env::LocomotionConfig lc = env::LocomotionConfig::defaults(env::parse_locomotion_task(cfg.env));
    lc.floor_friction_scale = cfg.floor_friction;
    env::FrictionSchedule schedule;
    if (cfg.friction_change_every > 0 && !for_evaluation) {  // evaluation holds one friction
      schedule.every = cfg.friction_change_every;
      schedule.values = env::log_uniform_frictions(cfg.seed, static_cast<int>(cfg.total_steps / schedule.every + 2),
                                                   cfg.friction_low, cfg.friction_high);
    }
    return std::make_unique<env::LocomotionEnv>(lc, std::move(schedule));
  }
  env::PipelineConfig p;
  p.car.continuous = cfg.continuous;
  p.frame_skip = cfg.frame_skip;
  p.stack = cfg.frame_stack;
  p.zoom_frames = cfg.zoom_frames;
  p.layout = cfg.indicator_bar ? env::GrayLayout::kResize : env::GrayLayout::kCrop;
  env::TrainingAids aids;
  if (!for_evaluation) {
    aids.no_progress_steps = cfg.no_progress_steps;
    aids.wrong_way_steps = cfg.wrong_way_steps;
    aids.grass_penalty = cfg.grass_penalty;
    aids.skip_penalty = cfg.skip_penalty;
  }
  env::AgentObs extra;
  extra.progress_plane = cfg.progress_plane;
  return std::make_unique<env::CarRacingEnv>(p, aids, extra);
}

Policy make_policy(const PpoConfig& cfg) {
  const auto probe = make_env(cfg, true);
  Policy p;
  p.model = std::make_unique<ActorCritic>(probe->spec(), cfg);
  if (cfg.norm_obs) p.norm = std::make_unique<ObsNormalizer>(probe->spec().obs_size(), cfg.obs_clip);
  return p;
}

void read_policy(std::istream& in, const std::string& path, Policy& p) {
  try {
    p.model->load_weights(in);
    if (p.norm) p.norm->load(in);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

Policy load_policy(const std::string& dir, const PpoConfig& cfg) {
  Policy p = make_policy(cfg);
  const std::string path = dir + "/model.bin";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("no model.bin in '" + dir + "'");
  read_policy(in, path, p);
  return p;
}

namespace {

// Episodes of the evaluation env driven by the act make_act returns for its spec, with the first
// episode on video and traced as evaluate() promises; hooks' on_start and on_result see every episode.
EvalResult play(const PpoConfig& cfg, int episodes, std::uint64_t seed_base, const std::string& video,
                const std::string& trace, const std::function<env::ActFn(const env::EnvSpec&)>& make_act,
                const env::EpisodeObserver& hooks = {}) {
  auto e = make_env(cfg, true);
  const env::EnvSpec& spec = e->spec();
  const env::ActFn act = make_act(spec);
  // The first episode on video, from the car's camera or a chase camera on the robot.
  std::unique_ptr<env::VideoRecorder> rec;
  std::unique_ptr<env::OffscreenRenderer> robot_camera;
  auto* car = dynamic_cast<env::CarRacingEnv*>(e.get());
  auto* robot = dynamic_cast<env::LocomotionEnv*>(e.get());
  env::EpisodeObserver observer;
  if (!video.empty() && (car || robot)) {
    observer.on_start = [&](int ep) {
      if (ep != 0) return;
      if (car) {
        rec = std::make_unique<env::VideoRecorder>(video, env::kVideoW, env::kVideoH, 50.0 / cfg.frame_skip);
      } else {
        robot_camera = std::make_unique<env::OffscreenRenderer>(robot->task().mutable_model(), env::kRobotVideoSize,
                                                                env::kRobotVideoSize);
        rec = std::make_unique<env::VideoRecorder>(video, env::kRobotVideoSize, env::kRobotVideoSize,
                                                   1.0 / robot->task().dt());
      }
    };
    observer.on_step = [&](int) {
      if (!rec) return;
      if (car) rec->add(car->car_racing().render_frame());
      if (robot) rec->add(robot_camera->render(robot->task().mutable_data(), env::chase_camera(robot->task().config().task)));
    };
    observer.on_end = [&](int) {
      if (rec) rec->close();
      rec.reset();
    };
  }
  if (hooks.on_start) {
    auto video_start = observer.on_start;
    observer.on_start = [video_start, &hooks](int ep) {
      if (video_start) video_start(ep);
      hooks.on_start(ep);
    };
  }
  observer.on_result = hooks.on_result;
  const auto steps = env::trace_episode(trace, spec, observer);
  return env::play_episodes(*e, episodes, seed_base, act, observer);
}

// One observation to the env action: the frozen normaliser (into seen), the forward pass, and the
// head's deterministic action, or a sample when rng is given (u holds the head's action).
void env_action(ActorCritic& model, const ObsNormalizer* norm, const std::uint8_t* obs, std::vector<std::uint8_t>& seen,
                std::vector<float>& u, SamplingRng* rng, float* action) {
  if (norm) norm->normalize(reinterpret_cast<const float*>(obs), reinterpret_cast<float*>(seen.data()));
  model.load_obs(norm ? seen.data() : obs, 1);
  model.forward(false);
  const PolicyHead& head = model.head();
  const float* row = model.policy_out().row(0).data();
  if (rng)
    head.sample(row, model.log_std().data(), *rng, u.data());
  else
    head.mode(row, u.data());
  head.env_action(u.data(), action);
}

}  // namespace

EvalResult evaluate(ActorCritic& model, const PpoConfig& cfg, int episodes, std::uint64_t seed_base,
                    const std::string& video, bool stochastic, std::uint64_t sample_seed, const ObsNormalizer* norm,
                    const std::string& trace, ValueScale* value_scale) {
  if (value_scale && stochastic)
    throw std::invalid_argument("the value scale is fitted on the deterministic policy; drop --stochastic");
  SamplingRng rng(sample_seed);
  std::vector<std::uint8_t> seen;
  std::vector<float> u(model.head().action_width());
  // Only a fit that is asked for is made: its discount must be below 1, a run's need not be.
  std::optional<ValueScaleFit> fit;
  if (value_scale) fit.emplace(cfg.gamma);
  double value = 0;  // of the observation last acted on
  env::EpisodeObserver hooks;
  if (fit)
    hooks.on_result = [&](int, const float*, const env::EnvStep& r) {
      fit->step(value, r.reward);
      if (r.episode_done) fit->end_episode(r.terminated);
    };
  const EvalResult scores = play(
      cfg, episodes, seed_base, video, trace,
      [&](const env::EnvSpec& spec) -> env::ActFn {
        seen.resize(norm ? spec.obs_bytes() : 0);
        return [&](const std::uint8_t* obs, float* action) {
          env_action(model, norm, obs, seen, u, stochastic ? &rng : nullptr, action);
          if (fit) value = model.values()(0, 0);
        };
      },
      hooks);
  if (fit) *value_scale = {fit->scale(), fit->mean_scaled_value()};
  return scores;
}

namespace {

// The members' actions in one dimension, combined; reorders column. An even count's median is the
// mean of the middle two.
float combine(std::vector<float>& column, EnsembleRule rule) {
  const std::size_t n = column.size();
  if (rule == EnsembleRule::kMean) {
    float sum = 0.0f;
    for (float v : column) sum += v / static_cast<float>(n);
    return sum;
  }
  const auto mid = column.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(column.begin(), mid, column.end());
  if (n % 2 == 1) return *mid;
  const float below = *std::max_element(column.begin(), mid);
  return 0.5f * (below + *mid);
}

// The member whose action (scratch[m].a, dim floats) is nearest target, in squared distance; the
// first on a tie. Two members are equally near their mean but for rounding: the first.
template <class Scratch>
std::size_t nearest_member(const std::vector<Scratch>& scratch, int dim, const float* target) {
  if (scratch.size() <= 2) return 0;
  std::size_t best = 0;
  float best_d = 0.0f;
  for (std::size_t m = 0; m < scratch.size(); ++m) {
    float d = 0.0f;
    for (int j = 0; j < dim; ++j) d += (scratch[m].a[j] - target[j]) * (scratch[m].a[j] - target[j]);
    if (m == 0 || d < best_d) best = m, best_d = d;
  }
  return best;
}

}  // namespace

void check_ensemble(const std::vector<PpoConfig>& cfgs, const std::vector<std::string>& dirs) {
  if (cfgs.empty()) throw std::invalid_argument("an ensemble needs at least one run");
  const PpoConfig& a = cfgs.front();
  for (std::size_t i = 1; i < cfgs.size(); ++i) {
    const PpoConfig& b = cfgs[i];
    // What the members must share: the env and the observation they are given.
    for (const char* key : {"env", "continuous", "frame_skip", "frame_stack", "zoom_frames", "progress_plane", "indicator_bar"})
      if (get_key(a, key) != get_key(b, key))
        throw std::invalid_argument("ensemble: '" + dirs[i] + "' has " + key + " " + get_key(b, key) + " but '" +
                                    dirs[0] + "' has " + get_key(a, key) + "; its members must share the env and its observation");
  }
}

EnsembleRule parse_ensemble_rule(const std::string& name) {
  if (name == "mean") return EnsembleRule::kMean;
  if (name == "median") return EnsembleRule::kMedian;
  if (name == "nearest") return EnsembleRule::kNearest;
  if (name == "value") return EnsembleRule::kValue;
  throw std::invalid_argument("ensemble rule '" + name + "' is unknown; use mean, median, nearest or value");
}

namespace {

void check_value_rule(const EnsembleChoice& choice, std::size_t members) {
  if (choice.value_scales.size() != members)
    throw std::invalid_argument("the value rule needs one value scale per member (" + std::to_string(members) +
                                "), not " + std::to_string(choice.value_scales.size()) +
                                "; fit each run's with ppo-eval --checkpoint DIR --fit-value-scale --seed 1000000000");
  for (double v : choice.value_scales)
    if (!(std::isfinite(v) && v > 0))
      throw std::invalid_argument("a value scale must be a positive number, not " + std::to_string(v) +
                                  "; fit it with ppo-eval --checkpoint DIR --fit-value-scale");
  if (!choice.value_offsets.empty() && choice.value_offsets.size() != members)
    throw std::invalid_argument("the value rule takes no value offsets or one per member (" + std::to_string(members) +
                                "), not " + std::to_string(choice.value_offsets.size()));
  for (double v : choice.value_offsets)
    if (!std::isfinite(v)) throw std::invalid_argument("a value offset must be a number, not " + std::to_string(v));
  if (!(std::isfinite(choice.value_margin) && choice.value_margin >= 0))
    throw std::invalid_argument("the value margin must be a number >= 0, not " + std::to_string(choice.value_margin));
}

}  // namespace

EvalResult evaluate_ensemble(const std::vector<const Policy*>& members, const PpoConfig& cfg, int episodes,
                             std::uint64_t seed_base, const std::string& video, const std::string& trace,
                             const EnsembleChoice& choice, EnsembleDrivers* drivers) {
  if (members.empty()) throw std::invalid_argument("an ensemble needs at least one run");
  const EnsembleRule rule = choice.rule;
  if (rule == EnsembleRule::kValue) check_value_rule(choice, members.size());
  EnsembleDrivers tally;
  tally.steps.assign(members.size(), 0);
  std::size_t driver = 0;  // the value rule's driver; the driver of the step before, for the tally
  bool episode_start = true;
  env::EpisodeObserver hooks;
  hooks.on_start = [&](int) { driver = 0, episode_start = true; };
  struct Scratch {
    std::vector<std::uint8_t> seen;
    std::vector<float> u, a;
    double value = 0;  // the value rule's: the member's scaled value of this step's observation
  };
  std::vector<Scratch> scratch(members.size());
  std::vector<float> column(members.size());  // one action dimension over the members
  const EvalResult scores = play(cfg, episodes, seed_base, video, trace, [&](const env::EnvSpec& spec) -> env::ActFn {
    if (spec.action_dim == 0)
      throw std::invalid_argument("ensemble: a discrete policy's actions cannot be averaged; use continuous runs");
    for (std::size_t m = 0; m < members.size(); ++m) {
      scratch[m].seen.resize(members[m]->norm ? spec.obs_bytes() : 0);
      scratch[m].u.resize(members[m]->model->head().action_width());
      scratch[m].a.resize(spec.action_dim);
    }
    return [&, dim = spec.action_dim](const std::uint8_t* obs, float* action) {
      for (std::size_t m = 0; m < members.size(); ++m) {
        Scratch& s = scratch[m];
        env_action(*members[m]->model, members[m]->norm.get(), obs, s.seen, s.u, nullptr, s.a.data());
      }
      if (rule == EnsembleRule::kValue) {
        std::size_t best = 0;
        for (std::size_t m = 0; m < members.size(); ++m) {
          const double offset = choice.value_offsets.empty() ? 0.0 : choice.value_offsets[m];
          scratch[m].value = choice.value_scales[m] * members[m]->model->values()(0, 0) - offset;
          if (scratch[m].value > scratch[best].value) best = m;
        }
        if (best != driver && scratch[best].value > scratch[driver].value + choice.value_margin)
          driver = best, ++tally.changes;
        std::copy(scratch[driver].a.begin(), scratch[driver].a.end(), action);
        ++tally.steps[driver];
        return;
      }
      // The nearest rule starts from the mean, then drives with the member nearest it.
      const EnsembleRule per_dimension = rule == EnsembleRule::kMedian ? EnsembleRule::kMedian : EnsembleRule::kMean;
      for (int j = 0; j < dim; ++j) {
        for (std::size_t m = 0; m < members.size(); ++m) column[m] = scratch[m].a[j];
        action[j] = combine(column, per_dimension);
      }
      if (rule == EnsembleRule::kNearest) {
        const std::size_t m = nearest_member(scratch, dim, action);
        if (m != driver && !episode_start) ++tally.changes;
        driver = m;
        std::copy(scratch[m].a.begin(), scratch[m].a.end(), action);
        ++tally.steps[m];
      }
      episode_start = false;
    };
  }, hooks);
  if (drivers) *drivers = tally;
  return scores;
}

}  // namespace kerb::ppo
