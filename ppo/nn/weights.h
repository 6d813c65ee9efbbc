#pragma once
// Network weights as a versioned binary: magic "KERBNN01", version, the layer list (each layer's
// description and parameter count, so a file for another architecture is refused by name), the
// float32 parameters, and an FNV-1a checksum. Stream-based; callers write files atomically.
#include <iosfwd>

#include "ppo/nn/sequential.h"

namespace kerb::nn {

void save_weights(const Sequential<float>& net, std::ostream& out);
// Throws std::runtime_error on a truncated, corrupted or mismatched file; the network is left
// untouched unless everything checks out.
void load_weights(Sequential<float>& net, std::istream& in);

}  // namespace kerb::nn
