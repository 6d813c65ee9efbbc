#pragma once
// Test helpers for YAML readers: the error a text produces, and a text with one part replaced.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace kerb::test {

// What `parse(text, "t.yaml")` throws as std::invalid_argument, or "(no error)".
template <class Parse>
std::string yaml_error(Parse parse, const std::string& text) {
  try {
    parse(text, "t.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

// `text` with the first `from` replaced by `to`; a `from` that is not there fails the test.
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

}  // namespace kerb::test
