#pragma once
// Access to Gymnasium's reference vectors (tests/data/gymnasium-vectors) for the env tests.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "env/carracing/action.h"

namespace kerb::test {

std::string vectors_path(const std::string& name);
const nlohmann::json& vectors_json(const std::string& name);  // parsed once, cached
cv::Mat reference_png_rgb(const std::string& name);            // png/<name>.png as RGB
// The continuous actions of a scripted run, widened from float32 as Gymnasium's step() does.
std::vector<env::Action> script_actions(const nlohmann::json& run);
// Mean absolute difference per channel value, in 0..255 units.
double mean_abs_diff(const cv::Mat& a, const cv::Mat& b);

}  // namespace kerb::test
