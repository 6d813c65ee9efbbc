// Steps CarRacing-v3 and trains a few PPO updates on Pendulum through an installed Kerb.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "env/carracing/car_racing.h"
#include "env/mujoco/locomotion.h"
#include "kerb/version.h"
#include "ppo/config.h"
#include "ppo/trainer.h"

int main(int argc, char** argv) {
  std::printf("Kerb %s\n", KERB_VERSION_STRING);
  kerb::env::CarRacing car;
  car.reset(0);
  double total = 0;
  for (int t = 0; t < 100; ++t) total += car.step(kerb::env::Action{0.f, 0.5f, 0.f}).reward;
  std::printf("CarRacing: %zu track points, 100 steps, return %.3f\n", car.track().size(), total);

  kerb::env::Locomotion hopper(kerb::env::LocomotionConfig::defaults(kerb::env::LocomotionTask::kHopper));
  hopper.reset(0);  // finds Kerb's installed model file
  std::printf("Hopper: %d observations\n", hopper.obs_size());

  kerb::ppo::PpoConfig cfg = kerb::ppo::defaults_for("pendulum");
  kerb::ppo::apply_yaml_file(cfg, kerb::ppo::recipe_path("cleanrl"));  // an installed recipe
  cfg.total_steps = 4096;
  cfg.eval_every = 4096;
  cfg.eval_episodes = 2;
  cfg.threads = 1;
  const std::string dir = (std::filesystem::temp_directory_path() / "kerb_consumer_run").string();
  std::filesystem::remove_all(dir);
  const int rc = kerb::ppo::Trainer(cfg, dir, {argc > 0 ? argv[0] : "kerb_consumer"}).run(false);
  std::ifstream eval(dir + "/eval.csv");
  std::string header, row;
  std::getline(eval, header), std::getline(eval, row);
  std::printf("PPO on Pendulum: exit %d, eval row %s\n", rc, row.c_str());
  return rc == 0 && !row.empty() ? 0 : 1;
}
