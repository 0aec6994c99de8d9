#pragma once

/// The cell camera (config/perception/camera.yaml) at half resolution, 320x240: the images target perceives
/// frames of this size so that one input stays within its time budget, and the seed generator renders them.

#include "stap_perception/camera_model.hpp"

namespace stap::fuzz {

inline perception::CameraInfo small_camera() {
  perception::CameraInfo c = perception::load_camera_info(STAP_FUZZ_SOURCE_DIR "/config/perception/camera.yaml");
  c.width /= 2;
  c.height /= 2;
  c.fx /= 2;
  c.fy /= 2;
  c.cx = (c.cx + 0.5) / 2 - 0.5;
  c.cy = (c.cy + 0.5) / 2 - 0.5;
  c.projection.setZero();
  c.projection.topLeftCorner<3, 3>() << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1;
  return c;
}

}  // namespace stap::fuzz
