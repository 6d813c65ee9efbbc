#include "env/mujoco/offscreen.h"

#include <stdexcept>
#include <vector>

#include <GL/osmesa.h>
#include <opencv2/core.hpp>

namespace kerb::env {

struct OffscreenRenderer::Gl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // OSMesa's own colour buffer; MuJoCo draws into its FBO
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext context;
  bool scene_made = false, context_made = false;
};

ChaseCamera chase_camera(LocomotionTask task) {
  ChaseCamera c;
  if (task == LocomotionTask::kHalfCheetah) c.distance = 3.5;
  if (task == LocomotionTask::kAnt) {
    c.distance = 5.0;
    c.elevation = -35.0;
    c.azimuth = 135.0;
  }
  return c;
}

OffscreenRenderer::OffscreenRenderer(mjModel* model, int width, int height)
    : m_(model), w_(width), h_(height), gl_(std::make_unique<Gl>()) {
  if (width < 16 || height < 16 || width > 4096 || height > 4096)
    throw std::invalid_argument("video size " + std::to_string(width) + "x" + std::to_string(height) +
                                " must be within 16..4096 on each side");
  gl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl_->ctx) throw std::runtime_error("offscreen rendering: OSMesa could not create a context (is libosmesa6 installed?)");
  gl_->buffer.resize(static_cast<std::size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(gl_->ctx, gl_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(gl_->ctx);
    throw std::runtime_error("offscreen rendering: OSMesaMakeCurrent failed");
  }
  m_->vis.global.offwidth = width;
  m_->vis.global.offheight = height;
  mjv_defaultScene(&gl_->scene);
  mjv_defaultOption(&gl_->option);
  mjv_defaultCamera(&gl_->camera);
  mjr_defaultContext(&gl_->context);
  mjv_makeScene(m_, &gl_->scene, 2000);
  gl_->scene_made = true;
  mjr_makeContext(m_, &gl_->context, mjFONTSCALE_100);
  gl_->context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->context);
  if (gl_->context.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&gl_->context);  // the destructor does not run for a constructor that throws
    mjv_freeScene(&gl_->scene);
    OSMesaDestroyContext(gl_->ctx);
    throw std::runtime_error("offscreen rendering: MuJoCo's offscreen framebuffer is not available on this GL");
  }
  rgb_.create(height, width, CV_8UC3);
  flipped_.create(height, width, CV_8UC3);
}

OffscreenRenderer::~OffscreenRenderer() {
  if (gl_->context_made) mjr_freeContext(&gl_->context);
  if (gl_->scene_made) mjv_freeScene(&gl_->scene);
  if (gl_->ctx) OSMesaDestroyContext(gl_->ctx);
}

const cv::Mat& OffscreenRenderer::render(mjData* data, const ChaseCamera& cam) {
  mjvCamera& c = gl_->camera;
  c.type = mjCAMERA_TRACKING;
  c.trackbodyid = cam.body;
  c.distance = cam.distance;
  c.elevation = cam.elevation;
  c.azimuth = cam.azimuth;
  mjv_updateScene(m_, data, &gl_->option, nullptr, &c, mjCAT_ALL, &gl_->scene);
  const mjrRect viewport = {0, 0, w_, h_};
  mjr_render(viewport, &gl_->scene, &gl_->context);
  mjr_readPixels(rgb_.data, nullptr, viewport, &gl_->context);
  cv::flip(rgb_, flipped_, 0);  // GL's rows run bottom-up
  return flipped_;
}

}  // namespace kerb::env
