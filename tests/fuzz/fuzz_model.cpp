// model.bin as ppo-eval loads it (ppo/evaluate.h read_policy), mutated from real files: the
// weights of a Pendulum policy with and without an observation normaliser, in the named-part
// format and the older flat one. Holds: a file is loaded whole or rejected with a
// std::runtime_error naming model.bin; a loaded policy maps an observation to an action inside the
// env's bounds, or to NaN when the weights themselves are not finite.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fuzz_check.h"
#include "ppo/config.h"
#include "ppo/evaluate.h"

namespace {
kerb::ppo::PpoConfig config(bool norm_obs) {
  kerb::ppo::PpoConfig cfg = kerb::ppo::defaults_for("pendulum");
  cfg.norm_obs = norm_obs;
  return cfg;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  // The first byte picks the config the file is read for: with or without the normaliser. The
  // policies are made once (an orthogonal init per input would dominate) and read into.
  static kerb::ppo::Policy policies[2] = {kerb::ppo::make_policy(config(false)), kerb::ppo::make_policy(config(true))};
  kerb::ppo::Policy& p = policies[size > 0 && (data[0] & 1)];
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + (size > 0), size - (size > 0)));
  try {
    kerb::ppo::read_policy(in, "run/model.bin", p);
    float obs[3] = {1.f, 0.f, 0.5f}, seen[3], u = 0, action = 0;
    if (p.norm) p.norm->normalize(obs, seen);
    p.model->load_obs(reinterpret_cast<const std::uint8_t*>(p.norm ? seen : obs), 1);
    p.model->forward(false);
    p.model->head().mode(p.model->policy_out().row(0).data(), &u);
    p.model->head().env_action(&u, &action);
    bool finite_weights = true;
    for (float w : p.model->params()) finite_weights &= std::isfinite(w);
    if (finite_weights && std::isfinite(u)) FUZZ_REQUIRE(action >= -2.f && action <= 2.f, "an action inside the bounds");
  } catch (const std::runtime_error& e) {
    FUZZ_REQUIRE(std::string(e.what()).find("model.bin") != std::string::npos, "a rejection names model.bin");
  }
  return 0;
}
