#include "perception_server/image_source.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "stap_core/errors.hpp"

namespace perception_server {

namespace fs = std::filesystem;

long long wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool is_image_file(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* known : {".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".pgm", ".tif", ".tiff"}) {
    if (ext == known) return true;
  }
  return false;
}

cv::Mat read_image_file(const fs::path& path) {
  if (!fs::is_regular_file(path)) throw stap::InvalidArgumentError("no image file '" + path.string() + "'");
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty()) {
    throw stap::InvalidArgumentError("cannot read image '" + path.string() + "' (not an image OpenCV decodes)");
  }
  return image;
}

DirectorySource::DirectorySource(const fs::path& directory, bool loop) : directory_(directory), loop_(loop) {
  if (!fs::is_directory(directory)) throw stap::NotFoundError("image directory '" + directory.string() + "' does not exist");
  for (const auto& entry : fs::directory_iterator(directory)) {
    if (entry.is_regular_file() && is_image_file(entry.path())) files_.push_back(entry.path());
  }
  std::sort(files_.begin(), files_.end());
  if (files_.empty()) {
    throw stap::NotFoundError("image directory '" + directory.string() +
                              "' holds no image file (png, jpg, jpeg, bmp, ppm, pgm, tif, tiff)");
  }
}

std::optional<Frame> DirectorySource::next() {
  if (next_ >= files_.size()) {
    if (!loop_) return std::nullopt;
    next_ = 0;
  }
  const fs::path file = files_[next_++];  // moved past first: a bad file does not block the ones after it
  Frame frame;
  frame.bgr = read_image_file(file);
  frame.name = file.string();
  frame.stamp_ns = wall_clock_ns();
  return frame;
}

std::string DirectorySource::describe() const {
  return "directory " + directory_.string() + " (" + std::to_string(files_.size()) + " images" +
         (loop_ ? ", looping)" : ")");
}

struct VideoSource::Capture {
  cv::VideoCapture capture;
};

namespace {

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

VideoSource::VideoSource(const std::string& video, bool loop)
    : video_(video), loop_(loop), capture_(std::make_unique<Capture>()) {
  // A bare number is a camera index, as VideoCapture(int) takes it; anything else a file or device path
  // (or a URL, which VideoCapture's backends may read). A missing path is named before the backends try it.
  if (!all_digits(video) && video.find("://") == std::string::npos && !fs::exists(video)) {
    throw stap::NotFoundError("video '" + video + "' does not exist");
  }
  const bool opened = all_digits(video) ? capture_->capture.open(std::stoi(video)) : capture_->capture.open(video);
  if (!opened || !capture_->capture.isOpened()) {
    throw stap::NotFoundError("cannot open video '" + video + "' with OpenCV VideoCapture");
  }
}

VideoSource::~VideoSource() = default;

std::optional<Frame> VideoSource::next() {
  cv::Mat image;
  if (!capture_->capture.read(image) || image.empty()) {
    if (!loop_ || index_ == 0 || !capture_->capture.set(cv::CAP_PROP_POS_FRAMES, 0) ||
        !capture_->capture.read(image) || image.empty()) {
      return std::nullopt;
    }
    index_ = 0;
  }
  const std::uint64_t index = index_++;
  if (image.type() != CV_8UC3) {
    throw stap::InvalidArgumentError("video '" + video_ + "' frame " + std::to_string(index) +
                                     " is not 8-bit BGR (OpenCV type " + std::to_string(image.type()) + ")");
  }
  Frame frame;
  frame.bgr = image;
  frame.name = "video:" + video_ + "#" + std::to_string(index);
  frame.stamp_ns = wall_clock_ns();
  return frame;
}

std::string VideoSource::describe() const { return "video " + video_ + (loop_ ? " (looping)" : ""); }

}  // namespace perception_server
