// The ppo-train config registry: YAML text, then `--set key=value` lines after a "---" line.
// Holds: bad input is a std::invalid_argument with a message (any other exception or a crash is a
// finding); an accepted config passes validate() and round-trips through to_yaml exactly.
#include <stdexcept>
#include <string>

#include "fuzz_check.h"
#include "ppo/config.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t sep = input.find("\n---\n");
  const std::string yaml = input.substr(0, sep), sets = sep == std::string::npos ? "" : input.substr(sep + 5);
  kerb::ppo::PpoConfig c = kerb::ppo::defaults_for("pendulum");
  try {
    kerb::ppo::apply_yaml_text(c, yaml, "fuzz.yaml");
    std::size_t at = 0;
    while (at < sets.size()) {
      const std::size_t nl = sets.find('\n', at);
      const std::string line = sets.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
      at = nl == std::string::npos ? sets.size() : nl + 1;
      const std::size_t eq = line.find('=');
      if (eq == std::string::npos) continue;
      kerb::ppo::set_key(c, line.substr(0, eq), line.substr(eq + 1));
    }
    kerb::ppo::validate(c);
  } catch (const std::invalid_argument& e) {
    FUZZ_REQUIRE(std::string(e.what()).size() > 10, "a rejection says what is wrong");
    return 0;
  }
  const std::string yaml_out = kerb::ppo::to_yaml(c);
  kerb::ppo::PpoConfig d;
  try {
    kerb::ppo::apply_yaml_text(d, yaml_out, "round trip");
    kerb::ppo::validate(d);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    FUZZ_REQUIRE(false, "an accepted config's YAML is accepted again");
  }
  FUZZ_REQUIRE(kerb::ppo::to_yaml(d) == yaml_out, "an accepted config round-trips through YAML");
  return 0;
}
