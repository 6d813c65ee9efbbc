#pragma once
// The action scripts the replay commands read: a header line naming the columns, then one row of
// numbers per agent step (blank lines are skipped). Every error names path:line, the column and
// what is wrong; a file that parses holds only finite numbers of the stated kind.
#include <string>
#include <vector>

namespace kerb::env {

enum class ActionCell {
  kFloat32,  // parsed as float32, then widened: what a Gymnasium float32 action space holds
  kFloat64,  // taken as written
  kInteger,  // a discrete action index
};

// text: the file's contents. header_hint follows the expected header in the error for a wrong one
// (e.g. " (without --discrete)").
std::vector<std::vector<double>> parse_action_csv(const std::string& text, const std::string& path,
                                                  const std::vector<std::string>& columns, ActionCell cell,
                                                  const std::string& header_hint = "");
// The same from a file; a missing file is an error naming it.
std::vector<std::vector<double>> read_action_csv(const std::string& path, const std::vector<std::string>& columns,
                                                 ActionCell cell, const std::string& header_hint = "");

}  // namespace kerb::env
