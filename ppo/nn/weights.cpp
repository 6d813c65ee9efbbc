#include "ppo/nn/weights.h"

#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "util/binary_io.h"

namespace kerb::nn {
namespace {

const std::string kMagic = "KERBNN01";
constexpr std::uint32_t kVersion = 1;

}  // namespace

void save_weights(const Sequential<float>& net, std::ostream& out) {
  util::BinaryWriter w(out);
  w.bytes(kMagic.data(), kMagic.size());
  w.pod(kVersion);
  w.pod(static_cast<std::uint32_t>(net.num_layers()));
  for (std::size_t i = 0; i < net.num_layers(); ++i) {
    w.str<std::uint32_t>(net.layer(i).name());
    w.pod(static_cast<std::uint64_t>(net.layer(i).num_params()));
  }
  const auto p = net.params();
  w.pod(static_cast<std::uint64_t>(p.size()));
  w.bytes(p.data(), p.size_bytes());
  w.finish("the weights");
}

void load_weights(Sequential<float>& net, std::istream& in) {
  util::BinaryReader r(in, "weights file");
  r.expect_magic(kMagic, "not a Kerb weights file (bad header)");
  const auto version = r.pod<std::uint32_t>("version");
  if (version != kVersion)
    r.fail("of version " + std::to_string(version) + ", which is not supported (expected " + std::to_string(kVersion) + ")");
  const auto layers = r.pod<std::uint32_t>("layer count");
  if (layers != net.num_layers())
    r.fail("for " + std::to_string(layers) + " layers; the network has " + std::to_string(net.num_layers()) + " (" +
           net.describe() + ")");
  for (std::size_t i = 0; i < layers; ++i) {
    const std::string name = r.str<std::uint32_t>("layer name", 4096);
    const auto n = r.pod<std::uint64_t>("layer size");
    if (name != net.layer(i).name() || n != net.layer(i).num_params())
      r.fail("for a layer " + std::to_string(i) + " that is " + name + " with " + std::to_string(n) +
             " parameters; the network has " + net.layer(i).name() + " with " +
             std::to_string(net.layer(i).num_params()));
  }
  const auto total = r.pod<std::uint64_t>("parameter count");
  if (total != net.params().size()) r.fail("for another parameter count than the network's");
  std::vector<float> staged(total);
  r.bytes(staged.data(), total * sizeof(float), "parameters");
  r.finish();
  std::memcpy(net.params().data(), staged.data(), total * sizeof(float));
}

}  // namespace kerb::nn
