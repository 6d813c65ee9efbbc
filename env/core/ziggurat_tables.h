#pragma once
// numpy's 256-layer ziggurat for standard normal doubles: the layer tables (ki: acceptance
// thresholds on the 52-bit draw, wi: layer widths scaled by 2^-52, fi: the density at each layer's
// edge) and the tail cut-off r. NumpyRng::standard_normal is their one user.
#include <cstdint>

namespace kerb::env::ziggurat {

extern const std::uint64_t kKi[256];
extern const double kWi[256];
extern const double kFi[256];
inline constexpr double kR = 3.6541528853610087963519472518;
inline constexpr double kInvR = 0.27366123732975827203338247596;  // numpy's literal, not 1 / kR

}  // namespace kerb::env::ziggurat
