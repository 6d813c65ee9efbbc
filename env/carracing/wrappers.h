#pragma once
// The observation pipeline of the project report, as composable wrappers over a pixel env:
//   CarRacingFrames -> SkipZoom(50) -> FrameSkip(4) -> GrayResize(84) -> FrameStack(4)
// Each stage is a FrameEnv, so each is usable and testable on its own. Rendering is on request:
// FrameSkip asks only for the frame the agent sees; skipped frames run physics alone.
// Rewards passed along are always the env's true rewards; training aids live in AgentRewardShaping.
#include <deque>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "env/carracing/car_racing.h"

namespace kerb::env {

class FrameEnv {
 public:
  virtual ~FrameEnv() = default;
  virtual const cv::Mat& reset(std::optional<std::uint64_t> seed) = 0;
  // render = false may leave frame() stale; the next step with render = true brings it up to date.
  virtual StepResult step(const Action& a, bool render = true) = 0;
  virtual const cv::Mat& frame() const = 0;
  // Brings frame() up to date with the current state without stepping (after render = false steps).
  virtual void render() = 0;
  // True rewards earned inside the last reset() (e.g. the skipped zoom frames), so episode returns
  // can count every frame the env paid for.
  virtual double reset_reward() const { return 0; }
};

// CarRacing as a FrameEnv (96x96x3 RGB frames).
class CarRacingFrames final : public FrameEnv {
 public:
  explicit CarRacingFrames(CarRacingConfig cfg = {});
  const cv::Mat& reset(std::optional<std::uint64_t> seed) override { return env_.reset(seed); }
  StepResult step(const Action& a, bool render) override { return render ? env_.step(a) : env_.step_no_render(a); }
  const cv::Mat& frame() const override { return env_.observation(); }
  void render() override { env_.render_observation(); }
  CarRacing& env() { return env_; }

 private:
  CarRacing env_;
};

// reset() steps `frames` no-op frames (the zoom-in animation) and returns the frame after them.
class SkipZoom final : public FrameEnv {
 public:
  SkipZoom(std::unique_ptr<FrameEnv> inner, int frames = 50);
  const cv::Mat& reset(std::optional<std::uint64_t> seed) override;
  StepResult step(const Action& a, bool render) override { return inner_->step(a, render); }
  const cv::Mat& frame() const override { return inner_->frame(); }
  void render() override { inner_->render(); }
  double reset_reward() const override { return reset_reward_; }

 private:
  std::unique_ptr<FrameEnv> inner_;
  int frames_;
  double reset_reward_ = 0;
};

// Repeats the action k frames, sums the rewards, stops early on termination or truncation, and
// renders only the last frame it steps.
class FrameSkip final : public FrameEnv {
 public:
  FrameSkip(std::unique_ptr<FrameEnv> inner, int k = 4);
  const cv::Mat& reset(std::optional<std::uint64_t> seed) override { return inner_->reset(seed); }
  StepResult step(const Action& a, bool render) override;
  const cv::Mat& frame() const override { return inner_->frame(); }
  void render() override { inner_->render(); }
  double reset_reward() const override { return inner_->reset_reward(); }
  int frames_last_step() const { return frames_last_; }

 private:
  std::unique_ptr<FrameEnv> inner_;
  int k_;
  int frames_last_ = 0;
};

enum class GrayLayout {
  kCrop,    // the report's: drop the indicator bar (rows 84..95) and columns 0..5 and 90..95: 84x84, no resize
  kResize,  // keep the bar: the whole 96x96 frame area-resized to 84x84
};

// Luminance (ITU-R 601, OpenCV's RGB2GRAY) at 84x84, CV_8UC1 — or CV_32FC1 in [0, 1] with as_float.
class GrayResize final : public FrameEnv {
 public:
  GrayResize(std::unique_ptr<FrameEnv> inner, GrayLayout layout = GrayLayout::kCrop, bool as_float = false);
  const cv::Mat& reset(std::optional<std::uint64_t> seed) override;
  StepResult step(const Action& a, bool render) override;
  const cv::Mat& frame() const override { return out_; }
  void render() override {
    inner_->render();
    convert(inner_->frame());
  }
  double reset_reward() const override { return inner_->reset_reward(); }
  static constexpr int kSize = 84;

 private:
  void convert(const cv::Mat& rgb);
  std::unique_ptr<FrameEnv> inner_;
  GrayLayout layout_;
  bool as_float_;
  cv::Mat gray_, small_, out_;
};

// Stacks the last n single-channel frames channels-first: frame() is an n x (H*W) matrix whose row
// 0 is the oldest, row n-1 the newest (so a reshape gives (n, H, W)). reset fills every row with
// the first frame.
class FrameStack final : public FrameEnv {
 public:
  FrameStack(std::unique_ptr<FrameEnv> inner, int n = 4);
  const cv::Mat& reset(std::optional<std::uint64_t> seed) override;
  StepResult step(const Action& a, bool render) override;
  const cv::Mat& frame() const override { return stack_; }
  void render() override;  // redraws the newest row
  double reset_reward() const override { return inner_->reset_reward(); }

 private:
  void push(const cv::Mat& f);
  std::unique_ptr<FrameEnv> inner_;
  int n_;
  cv::Mat stack_;
};

struct PipelineConfig {
  CarRacingConfig car;
  int zoom_frames = 50;
  int frame_skip = 4;
  GrayLayout layout = GrayLayout::kCrop;
  bool as_float = false;
  int stack = 4;
};

// The report's pipeline: (stack, 84, 84) observations.
// base, when given, receives the CarRacing at the bottom (for videos of what the agent does).
std::unique_ptr<FrameEnv> make_carracing_pipeline(const PipelineConfig& cfg = {}, CarRacing** base = nullptr);

}  // namespace kerb::env
