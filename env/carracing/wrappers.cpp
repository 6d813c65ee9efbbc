#include "env/carracing/wrappers.h"

#include <cstring>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace kerb::env {

CarRacingFrames::CarRacingFrames(CarRacingConfig cfg) : env_([&] {
  cfg.render_observation = true;  // the wrappers decide per step
  return cfg;
}()) {}

SkipZoom::SkipZoom(std::unique_ptr<FrameEnv> inner, int frames) : inner_(std::move(inner)), frames_(frames) {
  if (frames_ < 0) throw std::invalid_argument("zoom_frames must be >= 0, got " + std::to_string(frames_));
}

const cv::Mat& SkipZoom::reset(std::optional<std::uint64_t> seed) {
  inner_->reset(seed);
  reset_reward_ = 0;
  for (int i = 0; i < frames_; ++i) reset_reward_ += inner_->step(Action{}, i == frames_ - 1).reward;
  return inner_->frame();
}

FrameSkip::FrameSkip(std::unique_ptr<FrameEnv> inner, int k) : inner_(std::move(inner)), k_(k) {
  if (k_ < 1) throw std::invalid_argument("frame_skip must be >= 1, got " + std::to_string(k_));
}

StepResult FrameSkip::step(const Action& a, bool render) {
  StepResult total;
  frames_last_ = 0;
  for (int i = 0; i < k_; ++i) {
    // Only the last frame of the repeat can be observed; an early end renders where it stops.
    const bool last = i == k_ - 1;
    StepResult r = inner_->step(a, render && last);
    ++frames_last_;
    total.reward += r.reward;
    total.info = r.info;
    total.terminated = r.terminated;
    total.truncated = r.truncated;
    if (r.terminated || r.truncated) {
      if (render && !last) inner_->render();  // the agent observes the frame where the episode ended
      break;
    }
  }
  return total;
}

GrayResize::GrayResize(std::unique_ptr<FrameEnv> inner, GrayLayout layout, bool as_float)
    : inner_(std::move(inner)), layout_(layout), as_float_(as_float) {}

void GrayResize::convert(const cv::Mat& rgb) {
  cv::cvtColor(rgb, gray_, cv::COLOR_RGB2GRAY);
  if (layout_ == GrayLayout::kCrop) {
    small_ = gray_(cv::Rect(6, 0, kSize, kSize));
  } else {
    cv::resize(gray_, small_, cv::Size(kSize, kSize), 0, 0, cv::INTER_AREA);
  }
  if (as_float_) {
    small_.convertTo(out_, CV_32F, 1.0 / 255.0);
  } else {
    small_.copyTo(out_);
  }
}

const cv::Mat& GrayResize::reset(std::optional<std::uint64_t> seed) {
  convert(inner_->reset(seed));
  return out_;
}

StepResult GrayResize::step(const Action& a, bool render) {
  StepResult r = inner_->step(a, render);
  if (render) convert(inner_->frame());
  return r;
}

FrameStack::FrameStack(std::unique_ptr<FrameEnv> inner, int n) : inner_(std::move(inner)), n_(n) {
  if (n_ < 1) throw std::invalid_argument("stack must be >= 1, got " + std::to_string(n_));
}

void FrameStack::push(const cv::Mat& f) {
  if (!f.isContinuous()) throw std::logic_error("FrameStack: frames must be continuous");
  const int len = static_cast<int>(f.total());
  if (stack_.empty() || stack_.cols != len || stack_.type() != f.type()) stack_.create(n_, len, f.type());
  const std::size_t row_bytes = static_cast<std::size_t>(len) * f.elemSize();
  // Shift rows up by one (oldest out) and put the newest last.
  std::memmove(stack_.ptr(0), stack_.ptr(0) + row_bytes, row_bytes * (n_ - 1));
  std::memcpy(stack_.ptr(n_ - 1), f.data, row_bytes);
}

void FrameStack::render() {
  inner_->render();
  const cv::Mat& f = inner_->frame();
  std::memcpy(stack_.ptr(n_ - 1), f.data, f.total() * f.elemSize());
}

const cv::Mat& FrameStack::reset(std::optional<std::uint64_t> seed) {
  const cv::Mat& f = inner_->reset(seed);
  stack_.release();
  for (int i = 0; i < n_; ++i) push(f);
  return stack_;
}

StepResult FrameStack::step(const Action& a, bool render) {
  StepResult r = inner_->step(a, render);
  if (render) push(inner_->frame());
  return r;
}

std::unique_ptr<FrameEnv> make_carracing_pipeline(const PipelineConfig& cfg, CarRacing** base) {
  auto frames = std::make_unique<CarRacingFrames>(cfg.car);
  if (base) *base = &frames->env();
  std::unique_ptr<FrameEnv> e = std::move(frames);
  if (cfg.zoom_frames > 0) e = std::make_unique<SkipZoom>(std::move(e), cfg.zoom_frames);
  if (cfg.frame_skip > 1) e = std::make_unique<FrameSkip>(std::move(e), cfg.frame_skip);
  e = std::make_unique<GrayResize>(std::move(e), cfg.layout, cfg.as_float);
  if (cfg.stack > 1) e = std::make_unique<FrameStack>(std::move(e), cfg.stack);
  return e;
}

}  // namespace kerb::env
