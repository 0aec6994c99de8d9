#pragma once

/// @file
/// Where perception_server's frames come from when a request does not carry one: the image files of a
/// directory in name order, or the frames of a video through OpenCV's VideoCapture (a file, or a V4L2 device
/// such as /dev/video0 or its index "0" on a real cell). The image topic is the component's own (it keeps the
/// latest sample). No DDS here.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace perception_server {

/// One frame: the image (8-bit BGR) and where it came from.
struct Frame {
  cv::Mat bgr;
  std::string name;        ///< the file, or "video:PATH#N"
  long long stamp_ns = 0;  ///< when it was read (wall clock)
};

class ImageSource {
 public:
  virtual ~ImageSource() = default;
  /// The next frame; std::nullopt when the source has no frame left.
  /// @throws stap::InvalidArgumentError naming the file when a frame cannot be read: the source moves past
  ///         it, so the next call gets the frame after.
  virtual std::optional<Frame> next() = 0;
  virtual std::string describe() const = 0;
};

/// The image files (png, jpg, jpeg, bmp, ppm, pgm, tif, tiff; any case) directly in a directory, in name
/// order; with `loop`, the first again after the last.
class DirectorySource : public ImageSource {
 public:
  /// @throws stap::NotFoundError if `directory` does not exist or holds no image file.
  DirectorySource(const std::filesystem::path& directory, bool loop);
  std::optional<Frame> next() override;
  std::string describe() const override;
  const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  std::filesystem::path directory_;
  bool loop_;
  std::vector<std::filesystem::path> files_;
  std::size_t next_ = 0;
};

/// The frames of a video file or camera device (cv::VideoCapture); with `loop`, a file starts over at its end.
class VideoSource : public ImageSource {
 public:
  /// @throws stap::NotFoundError when VideoCapture cannot open `video`.
  VideoSource(const std::string& video, bool loop);
  ~VideoSource() override;
  std::optional<Frame> next() override;
  std::string describe() const override;

 private:
  struct Capture;
  std::string video_;
  bool loop_;
  std::unique_ptr<Capture> capture_;
  std::uint64_t index_ = 0;
};

/// True for the file extensions DirectorySource reads.
bool is_image_file(const std::filesystem::path& path);

/// Reads an image file as 8-bit BGR. @throws stap::InvalidArgumentError naming the file when it cannot.
cv::Mat read_image_file(const std::filesystem::path& path);

long long wall_clock_ns();

}  // namespace perception_server
