// model.bin as ppo-eval loads it (ppo/evaluate.h load_policy), mutated from real files: the
// weights of a Pendulum policy with and without an observation normaliser. Holds: a file is loaded
// whole or rejected with a std::runtime_error naming model.bin; a loaded policy acts finitely.
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "util/file_io.h"
#include "fuzz_check.h"
#include "ppo/config.h"
#include "ppo/evaluate.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("kerb_fuzz_model_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  // The first byte picks the config the file is read for: with or without the normaliser.
  kerb::ppo::PpoConfig cfg = kerb::ppo::defaults_for("pendulum");
  cfg.norm_obs = size > 0 && (data[0] & 1);
  const std::string body(reinterpret_cast<const char*>(data) + (size > 0), size - (size > 0));
  kerb::util::write_file_atomic(dir + "/model.bin", body);
  try {
    const kerb::ppo::Policy p = kerb::ppo::load_policy(dir, cfg);
    const kerb::ppo::EvalResult e = kerb::ppo::evaluate(*p.model, cfg, 1, 7, "", false, 0, p.norm.get());
    FUZZ_REQUIRE(e.returns.size() == 1, "a loaded policy plays an episode");
  } catch (const std::runtime_error& e) {
    FUZZ_REQUIRE(std::string(e.what()).find("model") != std::string::npos, "a rejection names the model file");
  } catch (const std::invalid_argument& e) {  // weights that load but act NaN: the env names it
    FUZZ_REQUIRE(std::string(e.what()).find("NaN") != std::string::npos ||
                     std::string(e.what()).find("finite") != std::string::npos,
                 "only a non-finite action is refused after loading");
  }
  return 0;
}
