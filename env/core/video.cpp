#include "env/core/video.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include <sys/stat.h>

#include <gif_lib.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "env/core/gif_palette.h"

namespace kerb::env {

struct VideoRecorder::Gif {
  std::string tmp;
  GifFileType* file = nullptr;
  bool ok = true;
  int delay_cs = 2;
};

VideoRecorder::VideoRecorder(const std::string& path, int width, int height, double fps)
    : path_(path), w_(width), h_(height), fps_(fps) {
  auto ends_with = [&](const char* ext) {
    const std::string e(ext);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends_with(".mp4")) {
    mp4_ = std::make_unique<cv::VideoWriter>(path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, cv::Size(w_, h_));
    if (!mp4_->isOpened()) throw std::runtime_error("cannot open '" + path + "' for MP4 writing");
  } else if (ends_with(".gif")) {
    // Frames go to PATH.tmp as they come, each with its own palette, so memory does not grow with
    // the episode; close() renames the finished file over PATH.
    gif_ = std::make_unique<Gif>();
    gif_->tmp = path + ".tmp";
    gif_->delay_cs = std::max(2, static_cast<int>(100.0 / fps_ + 0.5));
    int err = 0;
    gif_->file = EGifOpenFileName(gif_->tmp.c_str(), false, &err);
    if (!gif_->file) throw std::runtime_error("cannot create '" + gif_->tmp + "': " + GifErrorString(err));
    EGifSetGifVersion(gif_->file, true);
    bool ok = EGifPutScreenDesc(gif_->file, w_, h_, 8, 0, nullptr) == GIF_OK;
    unsigned char loop[3] = {1, 0, 0};  // Netscape loop extension: loop forever
    ok = ok && EGifPutExtensionLeader(gif_->file, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
         EGifPutExtensionBlock(gif_->file, 11, "NETSCAPE2.0") == GIF_OK && EGifPutExtensionBlock(gif_->file, 3, loop) == GIF_OK &&
         EGifPutExtensionTrailer(gif_->file) == GIF_OK;
    gif_->ok = ok;
  } else {
    throw std::invalid_argument("video path '" + path + "' must end in .mp4 or .gif");
  }
}

VideoRecorder::~VideoRecorder() {
  try {
    close();
  } catch (...) {  // destructors must not throw; call close() to see errors
  }
}

void VideoRecorder::add(const cv::Mat& rgb) {
  if (closed_) throw std::logic_error("VideoRecorder: add() after close()");
  if (rgb.cols != w_ || rgb.rows != h_ || rgb.type() != CV_8UC3)
    throw std::invalid_argument("VideoRecorder: frames must be " + std::to_string(w_) + "x" + std::to_string(h_) +
                                " RGB");
  ++frames_;
  if (mp4_) {
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    mp4_->write(bgr);
    return;
  }
  if (!gif_->ok) return;  // reported by close()
  const IndexedFrame f = quantize_frame(rgb);
  ColorMapObject* cmap = GifMakeMapObject(256, nullptr);
  for (int i = 0; i < 256; ++i) {
    const auto c = i < static_cast<int>(f.palette.size()) ? f.palette[i] : std::array<std::uint8_t, 3>{0, 0, 0};
    cmap->Colors[i] = GifColorType{c[0], c[1], c[2]};
  }
  GraphicsControlBlock gcb{DISPOSE_DO_NOT, false, gif_->delay_cs, NO_TRANSPARENT_COLOR};
  GifByteType ext[4];
  EGifGCBToExtension(&gcb, ext);
  bool ok = EGifPutExtension(gif_->file, GRAPHICS_EXT_FUNC_CODE, 4, ext) == GIF_OK;
  ok = ok && EGifPutImageDesc(gif_->file, 0, 0, w_, h_, false, cmap) == GIF_OK;
  for (int y = 0; ok && y < h_; ++y)
    ok = EGifPutLine(gif_->file, const_cast<GifByteType*>(f.index.data() + static_cast<std::size_t>(y) * w_), w_) == GIF_OK;
  GifFreeMapObject(cmap);
  gif_->ok = ok;
}

void VideoRecorder::close() {
  if (closed_) return;
  closed_ = true;
  if (mp4_) {
    mp4_->release();
    return;
  }
  int err = 0;
  bool ok = gif_->ok;
  if (EGifCloseFile(gif_->file, &err) != GIF_OK) ok = false;
  const std::string tmp = gif_->tmp;
  gif_.reset();
  ::chmod(tmp.c_str(), 0644);  // giflib creates the file 0600
  if (!ok || std::rename(tmp.c_str(), path_.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("writing GIF '" + path_ + "' failed (disk full?)");
  }
}

void write_contact_sheet(const std::string& path, const std::vector<cv::Mat>& stacks, int h, int w, int scale) {
  if (stacks.empty()) throw std::invalid_argument("contact sheet: no observations");
  const int rows = static_cast<int>(stacks.size()), cols = stacks[0].rows, gap = 2;
  cv::Mat sheet((h * scale + gap) * rows, (w * scale + gap) * cols, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      cv::Mat one = stacks[r].row(c).clone().reshape(1, h), u8;
      if (one.type() == CV_32FC1) one.convertTo(u8, CV_8U, 255.0);
      else u8 = one;
      cv::Mat big;
      cv::resize(u8, big, cv::Size(w * scale, h * scale), 0, 0, cv::INTER_NEAREST);
      big.copyTo(sheet(cv::Rect(c * (w * scale + gap), r * (h * scale + gap), w * scale, h * scale)));
    }
  if (!cv::imwrite(path, sheet)) throw std::runtime_error("cannot write contact sheet '" + path + "'");
}

}  // namespace kerb::env
