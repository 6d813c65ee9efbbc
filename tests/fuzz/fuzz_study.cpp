// Study files and tuning files (studies/spec.h, studies/tune.h). Holds: bad input is a
// std::invalid_argument with a message; an accepted study has configs x seeds runs, each with a
// config that validates and the study's budget and seed.
#include <stdexcept>
#include <string>

#include "fuzz_check.h"
#include "ppo/config.h"
#include "studies/spec.h"
#include "studies/tune.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const kerb::studies::StudySpec s = kerb::studies::parse_study(text, "fuzz.yaml");
    FUZZ_REQUIRE(!s.configs.empty() && !s.seeds.empty(), "a study has configs and seeds");
    FUZZ_REQUIRE(s.runs.size() == s.configs.size() * s.seeds.size(), "runs = configs x seeds");
    for (const auto& r : s.runs) {
      kerb::ppo::validate(r.cfg);
      FUZZ_REQUIRE(r.cfg.total_steps == s.budget, "every run trains the budget");
      FUZZ_REQUIRE(r.cfg.seed == r.seed, "every run has its seed");
    }
  } catch (const std::invalid_argument& e) {
    FUZZ_REQUIRE(std::string(e.what()).size() > 10, "a rejection says what is wrong");
  }
  try {
    (void)kerb::studies::parse_tune(text, "fuzz.yaml");
  } catch (const std::invalid_argument& e) {
    FUZZ_REQUIRE(std::string(e.what()).size() > 10, "a rejection says what is wrong");
  }
  return 0;
}
