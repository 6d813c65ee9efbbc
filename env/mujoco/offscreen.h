#pragma once
// Offscreen pictures of a MuJoCo scene, with no display and no GPU: Mesa's software OpenGL (OSMesa)
// behind MuJoCo's own renderer. For videos only: a 480x480 frame takes tens of milliseconds.
// One renderer per thread; OSMesa's context is made current on the calling thread.
#include <memory>
#include <string>

#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>

#include "env/mujoco/locomotion.h"

namespace kerb::env {

struct ChaseCamera {
  double distance = 4.0;
  double elevation = -20.0;  // degrees
  double azimuth = 90.0;     // degrees: 90 looks along +y, at the robot's side
  int body = 1;              // the camera follows this body (1: the torso)
};

// The side of the square videos of the robots (locomotion record, ppo-eval --video).
inline constexpr int kRobotVideoSize = 480;

// A view that frames the task's robot whole: the planar robots from the side, Ant from above and behind.
ChaseCamera chase_camera(LocomotionTask task);

class OffscreenRenderer {
 public:
  // Sets the model's offscreen buffer size to width x height. Throws std::runtime_error naming
  // what failed (OSMesa context, MuJoCo's framebuffer) when offscreen GL cannot work here.
  OffscreenRenderer(mjModel* model, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // The scene as an RGB CV_8UC3 image, top row first.
  const cv::Mat& render(mjData* data, const ChaseCamera& camera);

 private:
  struct Gl;
  mjModel* m_;
  int w_, h_;
  std::unique_ptr<Gl> gl_;
  cv::Mat rgb_, flipped_;
};

}  // namespace kerb::env
