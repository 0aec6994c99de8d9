#pragma once

/// @file
/// Writing images as PNG files.

#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

namespace stap::render {

/// A file could not be written (directory not creatable, disk full, permission denied, ...).
class RenderIoError : public std::runtime_error {
 public:
  RenderIoError(std::string path, const std::string& reason)
      : std::runtime_error("cannot write '" + path + "': " + reason), path_(std::move(path)) {}
  /// The file (or directory) that could not be written.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Writes `image` (8- or 16-bit, 1, 3 or 4 channels; BGR order) as a PNG file at `path`, whatever its extension,
/// creating missing parent directories. The file appears atomically: the image goes to a temporary file beside
/// it, which is then renamed over `path`.
/// @throws InvalidArgumentError (stap_core) if the image is empty or of a type PNG cannot hold;
///         RenderIoError if a directory or the file cannot be created or written.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace stap::render
