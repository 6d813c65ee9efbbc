#include "ppo/nn/weights.h"

#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "optim/checksum.h"

namespace kerb::nn {
namespace {

constexpr char kMagic[8] = {'K', 'E', 'R', 'B', 'N', 'N', '0', '1'};
constexpr std::uint32_t kVersion = 1;

struct Writer {
  std::ostream& out;
  std::uint64_t h = kFnvOffset;
  void bytes(const void* p, std::size_t n) {
    out.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    h = fnv1a(p, n, h);
  }
  template <class T>
  void pod(const T& v) { bytes(&v, sizeof v); }
  void str(const std::string& s) {
    pod(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
};

struct Reader {
  std::istream& in;
  std::uint64_t h = kFnvOffset;
  void bytes(void* p, std::size_t n, const char* what) {
    if (!in.read(static_cast<char*>(p), static_cast<std::streamsize>(n)))
      throw std::runtime_error(std::string("weights file is truncated (while reading ") + what + ")");
    h = fnv1a(p, n, h);
  }
  template <class T>
  T pod(const char* what) {
    T v{};
    bytes(&v, sizeof v, what);
    return v;
  }
  std::string str(const char* what) {
    const auto n = pod<std::uint32_t>(what);
    if (n > 4096) throw std::runtime_error("weights file is corrupted (string length)");
    std::string s(n, '\0');
    bytes(s.data(), n, what);
    return s;
  }
};

}  // namespace

void save_weights(const Sequential<float>& net, std::ostream& out) {
  Writer w{out};
  w.bytes(kMagic, sizeof kMagic);
  w.pod(kVersion);
  w.pod(static_cast<std::uint32_t>(net.num_layers()));
  for (std::size_t i = 0; i < net.num_layers(); ++i) {
    w.str(net.layer(i).name());
    w.pod(static_cast<std::uint64_t>(net.layer(i).num_params()));
  }
  const auto p = net.params();
  w.pod(static_cast<std::uint64_t>(p.size()));
  w.bytes(p.data(), p.size_bytes());
  const std::uint64_t sum = w.h;
  out.write(reinterpret_cast<const char*>(&sum), sizeof sum);
  if (!out) throw std::runtime_error("writing the weights failed (disk full?)");
}

void load_weights(Sequential<float>& net, std::istream& in) {
  Reader r{in};
  char magic[8];
  r.bytes(magic, sizeof magic, "header");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) throw std::runtime_error("not a Kerb weights file (bad header)");
  const auto version = r.pod<std::uint32_t>("version");
  if (version != kVersion)
    throw std::runtime_error("weights file version " + std::to_string(version) + " is not supported (expected " +
                             std::to_string(kVersion) + ")");
  const auto layers = r.pod<std::uint32_t>("layer count");
  if (layers != net.num_layers())
    throw std::runtime_error("weights file has " + std::to_string(layers) + " layers; the network has " +
                             std::to_string(net.num_layers()) + " (" + net.describe() + ")");
  for (std::size_t i = 0; i < layers; ++i) {
    const std::string name = r.str("layer name");
    const auto n = r.pod<std::uint64_t>("layer size");
    if (name != net.layer(i).name() || n != net.layer(i).num_params())
      throw std::runtime_error("weights file layer " + std::to_string(i) + " is " + name + " with " +
                               std::to_string(n) + " parameters; the network has " + net.layer(i).name() + " with " +
                               std::to_string(net.layer(i).num_params()));
  }
  const auto total = r.pod<std::uint64_t>("parameter count");
  if (total != net.params().size()) throw std::runtime_error("weights file parameter count does not match the network");
  std::vector<float> staged(total);
  r.bytes(staged.data(), total * sizeof(float), "parameters");
  std::uint64_t stored = 0;
  if (!in.read(reinterpret_cast<char*>(&stored), sizeof stored))
    throw std::runtime_error("weights file is truncated (checksum missing)");
  if (stored != r.h) throw std::runtime_error("weights file is corrupted (checksum mismatch)");
  std::memcpy(net.params().data(), staged.data(), total * sizeof(float));
}

}  // namespace kerb::nn
