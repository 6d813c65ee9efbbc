#include "env/core/gif_palette.h"

#include <algorithm>
#include <limits>
#include <unordered_map>

namespace kerb::env {

namespace {

struct Colour {
  std::uint8_t c[3];
  std::uint32_t count;
};

std::uint32_t key(const std::uint8_t* p) { return (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2]; }
bool is_gray(const std::uint8_t* p) { return p[0] == p[1] && p[1] == p[2]; }

// Median cut: split the box whose widest channel spans most, at the pixel-weighted median of that
// channel, until `slots` boxes; each box's entry is its pixel-weighted mean.
std::vector<std::array<std::uint8_t, 3>> median_cut(std::vector<Colour> colours, int slots) {
  struct Box {
    std::size_t begin, end;
    int axis = 0, span = 0;
  };
  auto measure = [&](Box& b) {
    int lo[3] = {255, 255, 255}, hi[3] = {0, 0, 0};
    for (std::size_t i = b.begin; i < b.end; ++i)
      for (int k = 0; k < 3; ++k) lo[k] = std::min<int>(lo[k], colours[i].c[k]), hi[k] = std::max<int>(hi[k], colours[i].c[k]);
    b.axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[b.axis] - lo[b.axis]) b.axis = k;
    b.span = hi[b.axis] - lo[b.axis];
  };
  std::vector<Box> boxes{{0, colours.size()}};
  measure(boxes[0]);
  while (static_cast<int>(boxes.size()) < slots) {
    std::size_t pick = boxes.size();
    for (std::size_t i = 0; i < boxes.size(); ++i)
      if (boxes[i].end - boxes[i].begin > 1 && boxes[i].span > 0 && (pick == boxes.size() || boxes[i].span > boxes[pick].span))
        pick = i;
    if (pick == boxes.size()) break;  // every box holds one colour
    Box& b = boxes[pick];
    const int axis = b.axis;
    std::sort(colours.begin() + static_cast<std::ptrdiff_t>(b.begin), colours.begin() + static_cast<std::ptrdiff_t>(b.end),
              [axis](const Colour& x, const Colour& y) { return x.c[axis] < y.c[axis]; });
    std::uint64_t total = 0, run = 0;
    for (std::size_t i = b.begin; i < b.end; ++i) total += colours[i].count;
    std::size_t cut = b.begin + 1;
    for (std::size_t i = b.begin; i + 1 < b.end; ++i) {
      run += colours[i].count;
      cut = i + 1;
      if (2 * run >= total) break;
    }
    Box second{cut, b.end};
    b.end = cut;
    measure(b);
    measure(second);
    boxes.push_back(second);
  }
  std::vector<std::array<std::uint8_t, 3>> out;
  for (const Box& b : boxes) {
    double sum[3] = {0, 0, 0}, n = 0;
    for (std::size_t i = b.begin; i < b.end; ++i) {
      for (int k = 0; k < 3; ++k) sum[k] += static_cast<double>(colours[i].c[k]) * colours[i].count;
      n += colours[i].count;
    }
    out.push_back({static_cast<std::uint8_t>(sum[0] / n + 0.5), static_cast<std::uint8_t>(sum[1] / n + 0.5),
                   static_cast<std::uint8_t>(sum[2] / n + 0.5)});
  }
  return out;
}

int nearest(const std::uint8_t* p, const std::vector<std::array<std::uint8_t, 3>>& pal, std::size_t begin, std::size_t end) {
  int best = static_cast<int>(begin), best_d = std::numeric_limits<int>::max();
  for (std::size_t i = begin; i < end; ++i) {
    const int dr = p[0] - pal[i][0], dg = p[1] - pal[i][1], db = p[2] - pal[i][2];
    const int d = dr * dr + dg * dg + db * db;
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

}  // namespace

IndexedFrame quantize_frame(const cv::Mat& rgb) {
  CV_Assert(rgb.type() == CV_8UC3);
  std::unordered_map<std::uint32_t, std::uint32_t> hist;
  hist.reserve(4096);
  for (int y = 0; y < rgb.rows; ++y) {
    const std::uint8_t* row = rgb.ptr<std::uint8_t>(y);
    for (int x = 0; x < rgb.cols; ++x) ++hist[key(row + 3 * x)];
  }
  std::vector<Colour> grays, others;
  std::uint64_t gray_pixels = 0;
  for (const auto& [k, n] : hist) {
    const Colour c{{static_cast<std::uint8_t>(k >> 16), static_cast<std::uint8_t>(k >> 8), static_cast<std::uint8_t>(k)}, n};
    if (is_gray(c.c)) grays.push_back(c), gray_pixels += n;
    else others.push_back(c);
  }
  IndexedFrame f;
  std::size_t gray_end = 0;  // palette[0, gray_end) are the grays' entries
  if (hist.size() <= 256) {
    for (const auto& c : grays) f.palette.push_back({c.c[0], c.c[1], c.c[2]});
    gray_end = f.palette.size();
    for (const auto& c : others) f.palette.push_back({c.c[0], c.c[1], c.c[2]});
  } else {
    const double share = static_cast<double>(gray_pixels) / (static_cast<double>(rgb.rows) * rgb.cols);
    int gray_slots = grays.empty() ? 0 : std::clamp(static_cast<int>(256 * share + 0.5), 1, 255);
    gray_slots = std::min<int>(gray_slots, static_cast<int>(grays.size()));
    if (others.empty()) gray_slots = std::min<int>(256, static_cast<int>(grays.size()));
    f.palette = median_cut(grays, gray_slots);
    gray_end = f.palette.size();
    if (!others.empty()) {
      const auto rest = median_cut(others, 256 - static_cast<int>(gray_end));
      f.palette.insert(f.palette.end(), rest.begin(), rest.end());
    }
  }
  // Each distinct colour is mapped once; a gray only to a gray entry.
  std::unordered_map<std::uint32_t, std::uint8_t> map;
  map.reserve(hist.size() * 2);
  for (const auto& c : grays) map[key(c.c)] = static_cast<std::uint8_t>(nearest(c.c, f.palette, 0, gray_end));
  for (const auto& c : others) map[key(c.c)] = static_cast<std::uint8_t>(nearest(c.c, f.palette, 0, f.palette.size()));
  f.index.resize(static_cast<std::size_t>(rgb.rows) * rgb.cols);
  for (int y = 0; y < rgb.rows; ++y) {
    const std::uint8_t* row = rgb.ptr<std::uint8_t>(y);
    for (int x = 0; x < rgb.cols; ++x) f.index[static_cast<std::size_t>(y) * rgb.cols + x] = map[key(row + 3 * x)];
  }
  return f;
}

}  // namespace kerb::env
