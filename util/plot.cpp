#include "util/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace kerb::util {
namespace {

double nice_step(double range) {
  const double raw = range / 6;
  const double p = std::pow(10, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

std::string tick_label(double v) {
  char b[32];
  const double a = std::abs(v);
  if (a >= 1e6) std::snprintf(b, sizeof b, "%.1fM", v / 1e6);
  else if (a >= 1e4) std::snprintf(b, sizeof b, "%.0fk", v / 1e3);
  else if (a >= 100 || v == std::floor(v)) std::snprintf(b, sizeof b, "%.0f", v);
  else std::snprintf(b, sizeof b, "%.2g", v);
  return b;
}

void save_png(const std::string& path, const cv::Mat& img) {
  const std::string tmp = path + ".tmp.png";
  if (!cv::imwrite(tmp, img) || std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot write plot '" + path + "'");
}

}  // namespace

void write_line_plot(const std::string& path, const std::string& title, const std::string& xlabel,
                     const std::string& ylabel, const std::vector<Series>& series, int W, int H) {
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const int l = 80, r = 20, t = 40, b = 60;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
      if (!s.y_lo.empty()) y0 = std::min(y0, s.y_lo[i]), y1 = std::max(y1, s.y_hi[i]);
    }
  }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad, y1 += pad;
  auto px = [&](double x) { return l + (x - x0) / (x1 - x0) * (W - l - r); };
  auto py = [&](double y) { return H - b - (y - y0) / (y1 - y0) * (H - t - b); };
  const double xs = nice_step(x1 - x0), ys = nice_step(y1 - y0);
  for (double x = std::ceil(x0 / xs) * xs; x <= x1; x += xs) {
    cv::line(img, {int(px(x)), t}, {int(px(x)), H - b}, {230, 230, 230}, 1);
    cv::putText(img, tick_label(x), {int(px(x)) - 15, H - b + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {60, 60, 60}, 1, cv::LINE_AA);
  }
  for (double y = std::ceil(y0 / ys) * ys; y <= y1; y += ys) {
    cv::line(img, {l, int(py(y))}, {W - r, int(py(y))}, {230, 230, 230}, 1);
    cv::putText(img, tick_label(y), {8, int(py(y)) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {60, 60, 60}, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {l, t}, {W - r, H - b}, {0, 0, 0}, 1);
  for (const auto& s : series) {
    if (!s.y_lo.empty() && s.x.size() > 1) {
      std::vector<cv::Point> poly;
      for (std::size_t i = 0; i < s.x.size(); ++i) poly.emplace_back(int(px(s.x[i])), int(py(s.y_hi[i])));
      for (std::size_t i = s.x.size(); i-- > 0;) poly.emplace_back(int(px(s.x[i])), int(py(s.y_lo[i])));
      cv::Mat overlay = img.clone();
      cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{poly}, s.color, cv::LINE_AA);
      cv::addWeighted(overlay, 0.2, img, 0.8, 0, img);
    }
    std::vector<cv::Point> pts;
    for (std::size_t i = 0; i < s.x.size(); ++i) pts.emplace_back(int(px(s.x[i])), int(py(s.y[i])));
    if (s.points) {
      for (const auto& p : pts) cv::circle(img, p, 3, s.color, -1, cv::LINE_AA);
      continue;
    }
    if (pts.size() == 1) cv::circle(img, pts[0], 3, s.color, -1, cv::LINE_AA);
    cv::polylines(img, pts, false, s.color, s.thickness, cv::LINE_AA);
  }
  int ly = t + 18;
  for (const auto& s : series) {
    if (s.label.empty()) continue;
    cv::line(img, {l + 12, ly - 4}, {l + 36, ly - 4}, s.color, 3);
    cv::putText(img, s.label, {l + 42, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {30, 30, 30}, 1, cv::LINE_AA);
    ly += 18;
  }
  cv::putText(img, title, {l, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, xlabel, {W / 2 - 40, H - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, ylabel, {8, t - 4}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  save_png(path, img);
}

void write_bar_plot(const std::string& path, const std::string& title, const std::string& ylabel,
                    const std::vector<Bar>& bars, double y0, double y1, int W, int H) {
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const int l = 80, r = 20, t = 40, b = 90;
  if (!(y1 > y0)) y1 = y0 + 1;
  auto py = [&](double y) { return int(H - b - (std::clamp(y, y0, y1) - y0) / (y1 - y0) * (H - t - b)); };
  const double ys = nice_step(y1 - y0);
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-12; y += ys) {
    cv::line(img, {l, py(y)}, {W - r, py(y)}, {230, 230, 230}, 1);
    cv::putText(img, tick_label(y), {8, py(y) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {60, 60, 60}, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {l, t}, {W - r, H - b}, {0, 0, 0}, 1);
  const double slot = double(W - l - r) / std::max<std::size_t>(1, bars.size());
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const auto& bar = bars[i];
    const int cx = int(l + slot * (i + 0.5)), half = int(slot * 0.3);
    cv::rectangle(img, {cx - half, py(bar.value)}, {cx + half, py(y0)}, bar.color, -1);
    cv::line(img, {cx, py(bar.lo)}, {cx, py(bar.hi)}, {0, 0, 0}, 2);
    cv::line(img, {cx - 6, py(bar.lo)}, {cx + 6, py(bar.lo)}, {0, 0, 0}, 2);
    cv::line(img, {cx - 6, py(bar.hi)}, {cx + 6, py(bar.hi)}, {0, 0, 0}, 2);
    cv::putText(img, bar.label, {cx - half, H - b + 18 + 16 * int(i % 2)}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {30, 30, 30},
                1, cv::LINE_AA);
  }
  cv::putText(img, title, {l, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, ylabel, {8, t - 4}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  save_png(path, img);
}

}  // namespace kerb::util
