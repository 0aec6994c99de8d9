// Camera images as perception gets them: the input is an encoded frame (PNG or JPEG, what a compressed image
// topic or an image directory holds), decoded by OpenCV and perceived with the cell camera at half
// resolution (src/small_camera.hpp). Refusals: a frame that does not decode is dropped; perceive() throws
// stap::InvalidArgumentError for an image of the wrong size or type. Frames are limited to 4 Mpixel before
// decoding (OpenCV's own limit is 1 Gpixel, far beyond a camera's), as an image reader must.

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>

#include "fuzz_support.hpp"
#include "small_camera.hpp"
#include "stap_core/errors.hpp"
#include "stap_perception/perception.hpp"
#include "stap_perception/perception_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const stap::perception::Perception perception(
      stap::fuzz::small_camera(),
      stap::perception::load_perception_config(STAP_FUZZ_SOURCE_DIR "/config/perception/perception.yaml"));
  static const bool limited = [] {
    setenv("OPENCV_IO_MAX_IMAGE_PIXELS", "4194304", 1);  // read by OpenCV when it first decodes
    return true;
  }();
  (void)limited;
  const cv::Mat bytes(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
  cv::Mat bgr;
  try {
    bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    stap::fuzz::refused(e);
    return 0;  // OpenCV's decoders report corrupt files by exception or by an empty image
  }
  if (bgr.empty()) return 0;
  try {
    (void)perception.perceive(bgr);
  } catch (const stap::InvalidArgumentError& e) {
    stap::fuzz::refused(e);
  }
  return 0;
}
