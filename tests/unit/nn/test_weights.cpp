// Weight files: round trip, and clear errors for truncated, corrupted and mismatched files.
#include <sstream>

#include <gtest/gtest.h>

#include "ppo/nn/weights.h"

using namespace kerb::nn;

namespace {
std::string load_error(Sequential<float>& net, const std::string& bytes) {
  std::stringstream in(bytes);
  try {
    load_weights(net, in);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "loaded";
}
}  // namespace

TEST(Weights, RoundTripAndErrors) {
  auto net = mlp<float>(6, {16, 16}, 3);
  net.init(InitKind::kOrthogonal, 1.0, 0.01, 7);
  std::stringstream ss;
  save_weights(net, ss);
  const std::string blob = ss.str();

  auto other = mlp<float>(6, {16, 16}, 3);
  other.init(InitKind::kTorchDefault, 1.0, 1.0, 8);
  EXPECT_EQ(load_error(other, blob), "loaded");
  for (std::size_t i = 0; i < net.params().size(); ++i) ASSERT_EQ(other.params()[i], net.params()[i]);

  EXPECT_NE(load_error(other, blob.substr(0, blob.size() / 2)).find("truncated"), std::string::npos);
  std::string corrupt = blob;
  corrupt[blob.size() - 30] ^= 0x01;
  EXPECT_NE(load_error(other, corrupt).find("checksum"), std::string::npos);
  EXPECT_NE(load_error(other, "not a weights file at all").find("bad header"), std::string::npos);

  auto wider = mlp<float>(6, {32, 16}, 3);
  const std::string msg = load_error(wider, blob);
  EXPECT_NE(msg.find("linear(6->16)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("linear(6->32)"), std::string::npos) << msg;
  auto deeper = mlp<float>(6, {16, 16, 16}, 3);
  EXPECT_NE(load_error(deeper, blob).find("layers"), std::string::npos);
}
