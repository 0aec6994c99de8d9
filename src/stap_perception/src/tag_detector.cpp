#include "stap_perception/tag_detector.hpp"

#include <algorithm>

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include "stap_core/errors.hpp"

namespace stap::perception {

namespace {
struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};
const FamilyEntry kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};
}  // namespace

TagFamily::TagFamily(const std::string& name) {
  const std::string wanted = name.rfind("tag", 0) == 0 ? name : "tag" + name;
  std::string known;
  for (const FamilyEntry& e : kFamilies) {
    if (wanted == e.name) {
      family_ = e.create();
      destroy_ = e.destroy;
      name_ = e.name;
      return;
    }
    known += std::string(known.empty() ? "" : ", ") + (e.name + 3);
  }
  throw InvalidArgumentError("unknown AprilTag family '" + name + "' (known: " + known + ")");
}

TagFamily::~TagFamily() {
  if (family_) destroy_(family_);
}

int TagFamily::size() const { return static_cast<int>(family_->ncodes); }
int TagFamily::width_at_border() const { return family_->width_at_border; }

cv::Mat TagFamily::bitmap(int id) const {
  if (id < 0 || id >= size()) {
    throw InvalidArgumentError("tag id " + std::to_string(id) + " is not in " + name_ + " (0.." +
                               std::to_string(size() - 1) + ")");
  }
  image_u8_t* image = apriltag_to_image(family_, id);
  cv::Mat out = cv::Mat(image->height, image->width, CV_8UC1, image->buf, image->stride).clone();
  // image_u8_destroy lives in libapriltag-utils; the image is two plain allocations (debian_stack.md §6).
  free(image->buf);
  free(image);
  return out;
}

double TagDetection::min_edge() const {
  double edge = 1e300;
  for (int i = 0; i < 4; ++i) edge = std::min(edge, (corners[i] - corners[(i + 1) % 4]).norm());
  return edge;
}

TagDetector::TagDetector(const AprilTagConfig& config)
    : family_(std::make_unique<TagFamily>(config.family)), max_hamming_(config.max_hamming) {
  detector_ = apriltag_detector_create();
  apriltag_detector_add_family_bits(detector_, family_->get(), config.max_hamming);
  detector_->nthreads = config.detector.threads;
  detector_->quad_decimate = static_cast<float>(config.detector.decimate);
  detector_->quad_sigma = static_cast<float>(config.detector.blur);
  detector_->refine_edges = config.detector.refine;
  detector_->decode_sharpening = config.detector.sharpening;
  detector_->debug = config.detector.debug;
}

TagDetector::~TagDetector() {
  if (detector_) apriltag_detector_destroy(detector_);
}

std::vector<TagDetection> TagDetector::detect(const cv::Mat& gray) const {
  if (gray.type() != CV_8UC1) throw InvalidArgumentError("tag detection needs an 8-bit grey image");
  image_u8_t image{gray.cols, gray.rows, static_cast<int32_t>(gray.step), gray.data};
  zarray_t* found = apriltag_detector_detect(detector_, &image);
  std::vector<TagDetection> out;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(found, i, &d);
    if (d->hamming > max_hamming_) continue;
    TagDetection t;
    t.id = d->id;
    t.hamming = d->hamming;
    t.decision_margin = d->decision_margin;
    // The library puts pixel centres at +0.5 (pixel i covers [i, i + 1)); OpenCV and the camera model put them
    // at integers. Measured on a bitmap scaled into an image: the black square's edges came back 0.5 px high.
    for (int k = 0; k < 4; ++k) t.corners[k] = Eigen::Vector2d(d->p[k][0] - 0.5, d->p[k][1] - 0.5);
    t.center = Eigen::Vector2d(d->c[0] - 0.5, d->c[1] - 0.5);
    out.push_back(t);
  }
  apriltag_detections_destroy(found);
  std::sort(out.begin(), out.end(), [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
  return out;
}

}  // namespace stap::perception
