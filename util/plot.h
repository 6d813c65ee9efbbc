#pragma once
// Minimal line plots drawn with OpenCV (axes, ticks, legend), enough for learning curves: a
// series is x/y points with a colour; an optional band draws y_lo..y_hi shaded.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace kerb::util {

struct Series {
  std::string label;
  std::vector<double> x, y;
  cv::Scalar color{40, 90, 200};  // BGR
  int thickness = 2;
  std::vector<double> y_lo, y_hi;  // optional band, same length as x
  bool points = false;             // a scatter: dots, no line
};

struct Bar {
  std::string label;
  double value = 0, lo = 0, hi = 0;  // lo..hi drawn as an error bar
  cv::Scalar color{40, 90, 200};
};

// Writes a PNG (throws on failure naming the path).
void write_line_plot(const std::string& path, const std::string& title, const std::string& xlabel,
                     const std::string& ylabel, const std::vector<Series>& series, int width = 900, int height = 500);
// Bars with error bars, labelled underneath; the y axis spans [y_min, y_max].
void write_bar_plot(const std::string& path, const std::string& title, const std::string& ylabel,
                    const std::vector<Bar>& bars, double y_min, double y_max, int width = 900, int height = 500);

}  // namespace kerb::util
