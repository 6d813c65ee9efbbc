// model.bin's weights format: it round-trips exactly, refuses a network of another shape even when
// the parameter count agrees (naming the part and layer), refuses truncated and corrupted files,
// and still reads the flat files older runs wrote.
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "env/pendulum/pendulum.h"
#include "ppo/actor_critic.h"

using namespace kerb::ppo;

namespace {

PpoConfig mlp(std::vector<int> hidden, std::uint64_t seed) {
  PpoConfig c = defaults_for("pendulum");
  c.mlp_hidden = std::move(hidden);
  c.seed = seed;
  return c;
}

std::string load_error(ActorCritic& m, const std::string& blob) {
  std::istringstream in(blob);
  try {
    m.load_weights(in);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string weights_of(const ActorCritic& m) {
  std::ostringstream out;
  m.save_weights(out);
  return out.str();
}

void expect_same_params(ActorCritic& a, ActorCritic& b) {
  ASSERT_EQ(a.params().size(), b.params().size());
  for (std::size_t i = 0; i < a.params().size(); ++i) ASSERT_EQ(a.params()[i], b.params()[i]) << i;
}

}  // namespace

TEST(ModelWeights, RoundTripsExactly) {
  kerb::env::Pendulum p;
  ActorCritic a(p.spec(), mlp({8, 6}, 1)), b(p.spec(), mlp({8, 6}, 2));
  ASSERT_EQ(load_error(b, weights_of(a)), "");
  expect_same_params(a, b);
}

TEST(ModelWeights, AnotherShapeWithTheSameParameterCountIsRefused) {
  kerb::env::Pendulum p;
  // Hidden layers (8, 6) and (18, 1) both make 187 parameters on Pendulum's 3 inputs.
  ActorCritic a(p.spec(), mlp({8, 6}, 1)), b(p.spec(), mlp({18, 1}, 2));
  ASSERT_EQ(a.params().size(), b.params().size());
  const std::vector<float> before(b.params().begin(), b.params().end());
  const std::string err = load_error(b, weights_of(a));
  EXPECT_NE(err.find("policy trunk"), std::string::npos) << err;
  EXPECT_NE(err.find("linear(3->8)"), std::string::npos) << err;
  EXPECT_NE(err.find("linear(3->18)"), std::string::npos) << err;
  for (std::size_t i = 0; i < before.size(); ++i) ASSERT_EQ(b.params()[i], before[i]) << "changed by a refused load";
}

TEST(ModelWeights, TruncatedAndCorruptedFilesAreRefused) {
  kerb::env::Pendulum p;
  ActorCritic a(p.spec(), mlp({8, 6}, 1)), b(p.spec(), mlp({8, 6}, 2));
  const std::string blob = weights_of(a);
  EXPECT_NE(load_error(b, blob.substr(0, blob.size() - 3)).find("truncated"), std::string::npos);
  EXPECT_NE(load_error(b, blob.substr(0, 20)).find("truncated"), std::string::npos);
  std::string flipped = blob;
  flipped[blob.size() - 20] ^= 0x10;
  EXPECT_NE(load_error(b, flipped).find("corrupted"), std::string::npos);
}

TEST(ModelWeights, OlderFlatFilesStillLoad) {
  kerb::env::Pendulum p;
  ActorCritic a(p.spec(), mlp({8, 6}, 1)), b(p.spec(), mlp({8, 6}, 2));
  std::ostringstream out;
  a.save(out);
  ASSERT_EQ(load_error(b, out.str()), "");
  expect_same_params(a, b);
}
