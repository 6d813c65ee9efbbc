// The run config registries of ppo-train and dqn-train: YAML text, then `--set key=value` lines
// after a "---" line, given to each. Holds: bad input is a std::invalid_argument with a message (any
// other exception or a crash is a finding); an accepted config passes validate() and round-trips
// through to_yaml exactly.
#include <stdexcept>
#include <string>

#include "dqn/config.h"
#include "fuzz_check.h"
#include "ppo/config.h"

namespace {

template <class C>
struct Registry {
  void (*apply)(C&, const std::string&, const std::string&);
  void (*set)(C&, const std::string&, const std::string&);
  void (*validate)(const C&);
  std::string (*to_yaml)(const C&);
};

template <class C>
void check(const Registry<C>& r, C c, const std::string& yaml, const std::string& sets) {
  try {
    r.apply(c, yaml, "fuzz.yaml");
    std::size_t at = 0;
    while (at < sets.size()) {
      const std::size_t nl = sets.find('\n', at);
      const std::string line = sets.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
      at = nl == std::string::npos ? sets.size() : nl + 1;
      const std::size_t eq = line.find('=');
      if (eq == std::string::npos) continue;
      r.set(c, line.substr(0, eq), line.substr(eq + 1));
    }
    r.validate(c);
  } catch (const std::invalid_argument& e) {
    FUZZ_REQUIRE(std::string(e.what()).size() > 10, "a rejection says what is wrong");
    return;
  }
  const std::string yaml_out = r.to_yaml(c);
  C d{};
  try {
    r.apply(d, yaml_out, "round trip");
    r.validate(d);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    FUZZ_REQUIRE(false, "an accepted config's YAML is accepted again");
  }
  FUZZ_REQUIRE(r.to_yaml(d) == yaml_out, "an accepted config round-trips through YAML");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t sep = input.find("\n---\n");
  const std::string yaml = input.substr(0, sep), sets = sep == std::string::npos ? "" : input.substr(sep + 5);
  namespace ppo = kerb::ppo;
  namespace dqn = kerb::dqn;
  check(Registry<ppo::PpoConfig>{ppo::apply_yaml_text, ppo::set_key, ppo::validate, ppo::to_yaml},
        ppo::defaults_for("pendulum"), yaml, sets);
  check(Registry<dqn::DqnConfig>{dqn::apply_yaml_text, dqn::set_key, dqn::validate, dqn::to_yaml}, dqn::DqnConfig{},
        yaml, sets);
  return 0;
}
