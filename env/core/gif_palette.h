#pragma once
// A GIF frame's own palette: every colour of the frame when it has at most 256, else a weighted
// median cut over its colour histogram. Grays get palette entries of their own (a 1-D cut over the
// frame's grays, by their share of the pixels), and gray pixels map only to them, so a gray road
// stays gray. Nothing here knows which env drew the frame.
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace kerb::env {

struct IndexedFrame {
  std::vector<std::array<std::uint8_t, 3>> palette;  // at most 256 colours
  std::vector<std::uint8_t> index;                   // one per pixel, row-major
};

// rgb: CV_8UC3, RGB order.
IndexedFrame quantize_frame(const cv::Mat& rgb);

}  // namespace kerb::env
