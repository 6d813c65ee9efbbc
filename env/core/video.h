#pragma once
// Recording episodes: MP4 through OpenCV's video writer and animated GIF through giflib (each frame
// with its own palette of the frame's colours: gif_palette.h), plus a contact sheet of what the
// agent sees after preprocessing — the quickest way to debug the pipeline.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cv {
class VideoWriter;
}

namespace kerb::env {

// Frames are RGB CV_8UC3 of one size. The format comes from the extension: .mp4 or .gif.
class VideoRecorder {
 public:
  VideoRecorder(const std::string& path, int width, int height, double fps = 50);
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;
  void add(const cv::Mat& rgb);
  // Writes the file (GIF) or finalises it (MP4). Throws on failure naming the path.
  void close();
  int frames() const { return frames_; }

 private:
  struct Gif;
  std::string path_;
  int w_, h_, frames_ = 0;
  double fps_;
  bool closed_ = false;
  std::unique_ptr<cv::VideoWriter> mp4_;
  std::unique_ptr<Gif> gif_;
};

// A grid of single-channel observations (e.g. the 4 stacked 84x84 frames of several steps), each
// scaled up `scale` times, written as PNG. obs: rows x (H*W) matrices of CV_8UC1 or CV_32FC1 in [0,1].
void write_contact_sheet(const std::string& path, const std::vector<cv::Mat>& stacks, int h, int w, int scale = 3);

}  // namespace kerb::env
