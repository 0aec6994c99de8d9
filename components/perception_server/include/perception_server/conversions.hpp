#pragma once

/// @file
/// Between perception_server's messages and the library types: a perception result as a PerceptionResult
/// message (its WorldState in sim_server's object conversions), and a CameraImage as an 8-bit BGR cv::Mat
/// with the validation that keeps bad frames out of the pipeline.

#include <string>

#include <opencv2/core.hpp>

#include "stap_interfaces/msg/Perception.h"
#include "stap_perception/perception.hpp"

namespace perception_server {

stap::msg::PerceptionStatus to_message(stap::perception::PerceptionStatus status);

/// The whole result; `frame` names the image's origin, `stamp_ns` its time.
stap::msg::PerceptionResult to_message(const stap::perception::PerceptionResult& result, const std::string& frame,
                                       long long stamp_ns);

/// The image as 8-bit BGR. @throws stap::InvalidArgumentError naming the cause: an unknown encoding, a raw
/// frame whose width, height, step and data size disagree, an encoded frame the decoder cannot read.
cv::Mat to_bgr(const stap::msg::CameraImage& image);

/// `bgr` (8-bit, 3 channels) as a message: raw "bgr8", or "jpeg"/"png" encoded.
/// @throws stap::InvalidArgumentError for another image type or encoding.
stap::msg::CameraImage to_message(const cv::Mat& bgr, const std::string& encoding, const std::string& frame_id);

}  // namespace perception_server
