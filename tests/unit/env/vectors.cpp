#include "vectors.h"

#include <fstream>
#include <map>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace kerb::test {

std::string vectors_path(const std::string& name) { return std::string(KERB_VECTORS_DIR) + "/" + name; }

const nlohmann::json& vectors_json(const std::string& name) {
  static std::map<std::string, nlohmann::json> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  std::ifstream f(vectors_path(name));
  if (!f) throw std::runtime_error("missing reference vector " + vectors_path(name));
  return cache[name] = nlohmann::json::parse(f);
}

cv::Mat reference_png_rgb(const std::string& name) {
  const cv::Mat bgr = cv::imread(vectors_path("png/" + name + ".png"), cv::IMREAD_COLOR);
  if (bgr.empty()) throw std::runtime_error("cannot read reference frame " + name);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

std::vector<env::Action> script_actions(const nlohmann::json& run) {
  std::vector<env::Action> out;
  for (const auto& s : run["steps"]) {
    const auto& a = s["action"];
    out.push_back({static_cast<float>(a[0].get<double>()), static_cast<float>(a[1].get<double>()),
                   static_cast<float>(a[2].get<double>())});
  }
  return out;
}

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar s = cv::mean(d);
  return (s[0] + s[1] + s[2]) / 3.0;
}

}  // namespace kerb::test
