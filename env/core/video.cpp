#include "env/core/video.h"

#include <stdexcept>

#include <sys/stat.h>

#include <gif_lib.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace kerb::env {

namespace {
constexpr int kR = 6, kG = 7, kB = 6;  // 252 colours
std::uint8_t cube_index(const std::uint8_t* p) {
  const int r = (p[0] * (kR - 1) + 127) / 255, g = (p[1] * (kG - 1) + 127) / 255, b = (p[2] * (kB - 1) + 127) / 255;
  return static_cast<std::uint8_t>((r * kG + g) * kB + b);
}
}  // namespace

struct VideoRecorder::Gif {
  std::vector<std::vector<GifByteType>> frames;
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
    gif_ = std::make_unique<Gif>();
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
  std::vector<GifByteType> idx(static_cast<std::size_t>(w_) * h_);
  for (int y = 0; y < h_; ++y) {
    const std::uint8_t* row = rgb.ptr<std::uint8_t>(y);
    for (int x = 0; x < w_; ++x) idx[static_cast<std::size_t>(y) * w_ + x] = cube_index(row + 3 * x);
  }
  gif_->frames.push_back(std::move(idx));
}

void VideoRecorder::close() {
  if (closed_) return;
  closed_ = true;
  if (mp4_) {
    mp4_->release();
    return;
  }
  int err = 0;
  const std::string tmp = path_ + ".tmp";
  GifFileType* g = EGifOpenFileName(tmp.c_str(), false, &err);
  if (!g) throw std::runtime_error("cannot create '" + tmp + "': " + GifErrorString(err));
  ColorMapObject* cmap = GifMakeMapObject(256, nullptr);
  for (int i = 0; i < 256; ++i) {
    const int r = i / (kG * kB), gg = (i / kB) % kG, b = i % kB;
    cmap->Colors[i] = i < kR * kG * kB ? GifColorType{static_cast<GifByteType>(r * 255 / (kR - 1)),
                                                       static_cast<GifByteType>(gg * 255 / (kG - 1)),
                                                       static_cast<GifByteType>(b * 255 / (kB - 1))}
                                       : GifColorType{0, 0, 0};
  }
  EGifSetGifVersion(g, true);
  bool ok = EGifPutScreenDesc(g, w_, h_, 8, 0, cmap) == GIF_OK;
  // Netscape loop extension: loop forever.
  unsigned char loop[3] = {1, 0, 0};
  ok = ok && EGifPutExtensionLeader(g, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
       EGifPutExtensionBlock(g, 11, "NETSCAPE2.0") == GIF_OK && EGifPutExtensionBlock(g, 3, loop) == GIF_OK &&
       EGifPutExtensionTrailer(g) == GIF_OK;
  const int delay_cs = std::max(2, static_cast<int>(100.0 / fps_ + 0.5));
  for (auto& f : gif_->frames) {
    GraphicsControlBlock gcb{DISPOSE_DO_NOT, false, delay_cs, NO_TRANSPARENT_COLOR};
    GifByteType ext[4];
    EGifGCBToExtension(&gcb, ext);
    ok = ok && EGifPutExtension(g, GRAPHICS_EXT_FUNC_CODE, 4, ext) == GIF_OK;
    ok = ok && EGifPutImageDesc(g, 0, 0, w_, h_, false, nullptr) == GIF_OK;
    for (int y = 0; ok && y < h_; ++y) ok = EGifPutLine(g, f.data() + static_cast<std::size_t>(y) * w_, w_) == GIF_OK;
  }
  GifFreeMapObject(cmap);
  if (EGifCloseFile(g, &err) != GIF_OK) ok = false;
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
