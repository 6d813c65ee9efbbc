// The action scripts of `carracing replay` and `locomotion replay` (env/core/action_csv.h). The
// first byte picks the columns and the cell kind. Holds: a parsed script has one value per column
// in every row, every value finite (and integral for discrete indices, float32-representable for
// float32 cells); a rejection is a std::runtime_error that names the file.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "env/core/action_csv.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using kerb::env::ActionCell;
  if (size == 0) return 0;
  static const std::vector<std::string> car{"steer", "gas", "brake"}, index{"action"},
      robot{"a0", "a1", "a2", "a3", "a4", "a5", "a6", "a7"};
  const int mode = data[0] % 3;
  const auto& columns = mode == 0 ? car : mode == 1 ? index : robot;
  const ActionCell cell = mode == 0 ? ActionCell::kFloat32 : mode == 1 ? ActionCell::kInteger : ActionCell::kFloat64;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const auto rows = kerb::env::parse_action_csv(text, "actions.csv", columns, cell);
    for (const auto& row : rows) {
      FUZZ_REQUIRE(row.size() == columns.size(), "every row has one value per column");
      for (double v : row) {
        FUZZ_REQUIRE(std::isfinite(v), "every value is finite");
        if (cell == ActionCell::kInteger) FUZZ_REQUIRE(v == std::floor(v), "an index is an integer");
        if (cell == ActionCell::kFloat32) FUZZ_REQUIRE(static_cast<double>(static_cast<float>(v)) == v, "a float32 cell holds a float32");
      }
    }
  } catch (const std::runtime_error& e) {
    FUZZ_REQUIRE(std::string(e.what()).rfind("actions.csv", 0) == 0, "a rejection names the file first");
  }
  return 0;
}
