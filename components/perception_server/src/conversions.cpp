#include "perception_server/conversions.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"

namespace perception_server {

namespace msg = stap::msg;
namespace sp = stap::perception;

namespace {

msg::PixelPoint to_pixel(const Eigen::Vector2d& p) {
  msg::PixelPoint out;
  out.u(p.x());
  out.v(p.y());
  return out;
}

msg::PixelEvidence to_message(const sp::PixelEvidence& e) {
  msg::PixelEvidence out;
  out.bbox().x(e.bbox.x);
  out.bbox().y(e.bbox.y);
  out.bbox().width(e.bbox.width);
  out.bbox().height(e.bbox.height);
  out.pixels(e.pixels);
  out.centroid(to_pixel(e.centroid));
  out.tag_ids(std::vector<int32_t>(e.tag_ids.begin(), e.tag_ids.end()));
  for (const Eigen::Vector2d& p : e.outline) out.outline().push_back(to_pixel(p));
  out.residual_px(e.residual_px);
  return out;
}

msg::Pose to_pose(const Eigen::Isometry3d& t) {
  msg::Pose out;
  out.position().x(t.translation().x());
  out.position().y(t.translation().y());
  out.position().z(t.translation().z());
  const Eigen::Quaterniond q(t.linear());
  out.orientation().x(q.x());
  out.orientation().y(q.y());
  out.orientation().z(q.z());
  out.orientation().w(q.w());
  return out;
}

}  // namespace

msg::PerceptionStatus to_message(sp::PerceptionStatus status) {
  switch (status) {
    case sp::PerceptionStatus::kOk: return msg::PERCEPTION_STATUS_OK;
    case sp::PerceptionStatus::kNoTableTag: return msg::PERCEPTION_STATUS_NO_TABLE_TAG;
    case sp::PerceptionStatus::kBadTableFit: return msg::PERCEPTION_STATUS_BAD_TABLE_FIT;
  }
  return msg::PERCEPTION_STATUS_BAD_INPUT;
}

msg::PerceptionResult to_message(const sp::PerceptionResult& result, const std::string& frame, long long stamp_ns) {
  msg::PerceptionResult out;
  out.perception_status(to_message(result.status));
  out.message(result.message);
  out.frame(frame);
  out.image_stamp_ns(stamp_ns);
  out.world_state().stamp_ns(stamp_ns);
  // The camera does not see the arm's state: the end-effector row stays zero (DESIGN §3).
  out.world_state().end_effector().kind("end_effector");
  for (const sp::PerceivedObject& o : result.objects) {
    out.world_state().objects().push_back(sim_server::to_message(o.object));
    msg::PerceivedObject p;
    p.name(o.object.name);
    p.confidence(o.confidence);
    p.support(o.support);
    p.evidence(to_message(o.evidence));
    out.objects().push_back(p);
  }
  for (const sp::RejectedObject& r : result.rejected) {
    msg::RejectedObject m;
    m.name(r.name);
    m.reason(r.reason);
    m.evidence(to_message(r.evidence));
    out.rejected().push_back(m);
  }
  out.world_from_camera(to_pose(result.world_from_camera));
  out.table_rms_px(result.table_rms_px);
  out.table_tags(std::vector<int32_t>(result.table_tags.begin(), result.table_tags.end()));
  out.tags_detected(static_cast<uint32_t>(result.tags.size()));
  out.perception_time_s(result.seconds);
  return out;
}

cv::Mat to_bgr(const msg::CameraImage& image) {
  const std::string& encoding = image.encoding();
  const std::vector<uint8_t>& data = image.data();
  if (data.empty()) throw stap::InvalidArgumentError("image.data is empty");
  if (encoding == "jpeg" || encoding == "png") {
    // imdecode only reads: wrap the bytes in a Mat header instead of copying them.
    const cv::Mat bytes(1, static_cast<int>(data.size()), CV_8UC1, const_cast<uint8_t*>(data.data()));
    cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_COLOR);
    if (decoded.empty()) {
      throw stap::InvalidArgumentError("image: " + std::to_string(data.size()) + " bytes of '" + encoding +
                                       "' that the decoder cannot read");
    }
    return decoded;
  }
  int channels = 0;
  if (encoding == "bgr8" || encoding == "rgb8") channels = 3;
  if (encoding == "mono8") channels = 1;
  if (channels == 0) {
    throw stap::InvalidArgumentError("image.encoding '" + encoding + "' is not one of bgr8, rgb8, mono8, jpeg, png");
  }
  const uint64_t width = image.width(), height = image.height(), step = image.step();
  if (width == 0 || height == 0 || width > 1 << 15 || height > 1 << 15) {
    throw stap::InvalidArgumentError("image is " + std::to_string(width) + "x" + std::to_string(height) +
                                     ": a raw frame needs a width and a height in 1..32768");
  }
  if (step < width * channels) {
    throw stap::InvalidArgumentError("image.step " + std::to_string(step) + " is below width x channels = " +
                                     std::to_string(width * channels));
  }
  if (data.size() != step * height) {
    throw stap::InvalidArgumentError("image.data has " + std::to_string(data.size()) + " bytes, step x height = " +
                                     std::to_string(step * height));
  }
  const cv::Mat view(static_cast<int>(height), static_cast<int>(width), CV_8UC(channels),
                     const_cast<uint8_t*>(data.data()), step);
  cv::Mat bgr;
  if (encoding == "bgr8") bgr = view.clone();
  if (encoding == "rgb8") cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  if (encoding == "mono8") cv::cvtColor(view, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

msg::CameraImage to_message(const cv::Mat& bgr, const std::string& encoding, const std::string& frame_id) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw stap::InvalidArgumentError("expected a non-empty 8-bit BGR image");
  msg::CameraImage out;
  out.frame_id(frame_id);
  out.encoding(encoding);
  if (encoding == "bgr8") {
    const cv::Mat packed = bgr.isContinuous() ? bgr : bgr.clone();
    out.width(packed.cols);
    out.height(packed.rows);
    out.step(static_cast<uint32_t>(packed.cols * 3));
    out.data(std::vector<uint8_t>(packed.data, packed.data + packed.total() * 3));
  } else if (encoding == "jpeg" || encoding == "png") {
    std::vector<uint8_t> bytes;
    if (!cv::imencode(encoding == "jpeg" ? ".jpg" : ".png", bgr, bytes)) {
      throw stap::InvalidArgumentError("cannot encode the image as " + encoding);
    }
    out.data(std::move(bytes));
  } else {
    throw stap::InvalidArgumentError("encoding '" + encoding + "' is not one of bgr8, jpeg, png");
  }
  return out;
}

}  // namespace perception_server
