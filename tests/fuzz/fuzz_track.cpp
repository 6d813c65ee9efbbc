// Track JSON (env/carracing/track.h). Holds: bad input is a std::runtime_error with a message; an
// accepted track round-trips through track_to_json bit for bit.
#include <stdexcept>
#include <string>

#include "env/carracing/track.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  kerb::env::Track t;
  try {
    t = kerb::env::track_from_json(text, "fuzz.json");
  } catch (const std::runtime_error& e) {
    FUZZ_REQUIRE(std::string(e.what()).size() > 10, "a rejection says what is wrong");
    return 0;
  }
  const kerb::env::Track again = kerb::env::track_from_json(kerb::env::track_to_json(t), "round trip");
  FUZZ_REQUIRE(again.points.size() == t.points.size(), "round trip keeps the points");
  for (std::size_t i = 0; i < t.points.size(); ++i)
    FUZZ_REQUIRE(again.points[i].x == t.points[i].x && again.points[i].y == t.points[i].y &&
                     again.points[i].alpha == t.points[i].alpha && again.points[i].beta == t.points[i].beta,
                 "round trip keeps every bit");
  return 0;
}
