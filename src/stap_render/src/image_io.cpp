#include "stap_render/image_io.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "stap_core/errors.hpp"

namespace stap::render {

void write_png(const std::string& path, const cv::Mat& image) {
  if (path.empty()) throw InvalidArgumentError("write_png: empty path");
  if (image.empty()) throw InvalidArgumentError("write_png: empty image for '" + path + "'");
  const int depth = image.depth();
  const int channels = image.channels();
  if ((depth != CV_8U && depth != CV_16U) || (channels != 1 && channels != 3 && channels != 4)) {
    throw InvalidArgumentError("write_png: '" + path + "': PNG holds 8- or 16-bit images with 1, 3 or 4 channels");
  }
  std::vector<unsigned char> bytes;
  try {
    if (!cv::imencode(".png", image, bytes)) throw RenderIoError(path, "PNG encoding failed");
  } catch (const cv::Exception& e) {
    throw RenderIoError(path, std::string("PNG encoding failed: ") + e.what());
  }

  const std::filesystem::path target(path);
  std::error_code error;
  if (target.has_parent_path()) {
    std::filesystem::create_directories(target.parent_path(), error);
    if (error) throw RenderIoError(target.parent_path().string(), "cannot create directory: " + error.message());
  }
  // Write beside the target, then rename: readers never see a half-written file.
  const std::filesystem::path temporary =
      target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw RenderIoError(path, std::strerror(errno));
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::filesystem::remove(temporary, error);
      throw RenderIoError(path, "write failed: " + reason);
    }
  }
  std::filesystem::rename(temporary, target, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw RenderIoError(path, error.message());
  }
}

}  // namespace stap::render
