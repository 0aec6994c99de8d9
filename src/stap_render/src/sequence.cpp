#include "stap_render/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "canvas.hpp"
#include "stap_core/errors.hpp"
#include "stap_render/image_io.hpp"

namespace stap::render {

namespace {

RenderOptions frame_options(const SequenceFrame& frame, const RenderOptions& options) {
  RenderOptions o = options;
  o.title = options.title.empty() ? frame.caption : options.title + " | " + frame.caption;
  if (frame.success) {
    o.subtitle = "step succeeded";
    o.subtitle_style = TextStyle::kSuccess;
  } else {
    o.subtitle = "FAILED: " + (frame.failure_reason.empty() ? std::string("(no reason given)") : frame.failure_reason);
    o.subtitle_style = TextStyle::kFailure;
  }
  o.trace.insert(o.trace.end(), frame.trace.begin(), frame.trace.end());
  o.ghost_arm_joints.insert(o.ghost_arm_joints.end(), frame.ghost_arm_joints.begin(), frame.ghost_arm_joints.end());
  return o;
}

std::string frame_name(const std::string& prefix, std::size_t index, std::size_t count) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), count > 100 ? "_%03zu.png" : "_%02zu.png", index);
  return prefix + buffer;
}

}  // namespace

std::vector<cv::Mat> render_sequence(const std::vector<SequenceFrame>& frames, const RenderOptions& options) {
  std::vector<cv::Mat> images;
  images.reserve(frames.size());
  for (const auto& frame : frames) images.push_back(render_scene(frame.state, frame_options(frame, options)));
  return images;
}

cv::Mat render_contact_sheet(const std::vector<SequenceFrame>& frames, const std::vector<cv::Mat>& images,
                             int columns, int header_crop) {
  if (images.size() != frames.size()) {
    throw InvalidArgumentError("render_contact_sheet: " + std::to_string(frames.size()) + " frames but " +
                               std::to_string(images.size()) + " images");
  }
  if (columns < 0) throw InvalidArgumentError("render_contact_sheet: columns must be >= 0");
  if (header_crop < 0) throw InvalidArgumentError("render_contact_sheet: header_crop must be >= 0");
  for (const auto& image : images) {
    if (image.empty() || image.type() != CV_8UC3) {
      throw InvalidArgumentError("render_contact_sheet: every image must be a non-empty CV_8UC3 image");
    }
    if (header_crop >= image.rows) {
      throw InvalidArgumentError("render_contact_sheet: header_crop " + std::to_string(header_crop) +
                                 " leaves nothing of a " + std::to_string(image.rows) + "-row image");
    }
  }
  const cv::Scalar background = colors::kBackground.bgr();
  if (frames.empty()) {
    cv::Mat sheet(80, 400, CV_8UC3, background);
    detail::put_text(sheet, cv::Rect(0, 0, sheet.cols, sheet.rows), "no frames", cv::Point(12, 46), 0.7,
                     colors::kText.bgr(), 2);
    return sheet;
  }
  const int n = static_cast<int>(frames.size());
  if (columns == 0) columns = std::clamp(static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))), 1, 4);
  columns = std::min(columns, n);
  const int rows = (n + columns - 1) / columns;

  // Tiles are half size; every tile has the size of the largest image, halved.
  std::vector<cv::Mat> cropped;
  int width = 0, height = 0;
  for (const auto& image : images) {
    cropped.push_back(image.rowRange(header_crop, image.rows));
    width = std::max(width, (cropped.back().cols + 1) / 2);
    height = std::max(height, (cropped.back().rows + 1) / 2);
  }
  const int band = 44, border = 4, pad = 10, title = 40;
  const int tile_w = width + 2 * border, tile_h = height + band + 2 * border;
  cv::Mat sheet(title + rows * (tile_h + pad) + pad, pad + columns * (tile_w + pad), CV_8UC3, background);
  const cv::Rect all(0, 0, sheet.cols, sheet.rows);

  int failed = 0;
  for (const auto& f : frames) failed += f.success ? 0 : 1;
  std::string heading = "Sequence overview: " + std::to_string(n) + (n == 1 ? " frame, " : " frames, ");
  heading += failed == 0 ? "all succeeded" : std::to_string(failed) + " failed";
  detail::put_text(sheet, all, heading, cv::Point(pad, 27), 0.7, (failed ? colors::kFailure : colors::kText).bgr(), 2,
                   sheet.cols - 2.0 * pad, 0.4);

  for (int i = 0; i < n; ++i) {
    const int x = pad + (i % columns) * (tile_w + pad);
    const int y = title + (i / columns) * (tile_h + pad);
    const cv::Scalar frame_color = (frames[i].success ? colors::kSuccess : colors::kFailure).bgr();
    cv::rectangle(sheet, cv::Rect(x, y, tile_w, tile_h), frame_color, cv::FILLED);
    const cv::Rect band_rect(x + border, y + border, width, band);
    sheet(band_rect).setTo(cv::Scalar(255, 255, 255));
    const std::string caption = frames[i].caption.empty() ? "frame " + std::to_string(i) : frames[i].caption;
    detail::put_text(sheet, band_rect, caption, cv::Point(band_rect.x + 6, band_rect.y + 18), 0.5,
                     colors::kText.bgr(), 1, width - 12.0, 0.32);
    const std::string status =
        frames[i].success ? "succeeded"
                          : "FAILED: " + (frames[i].failure_reason.empty() ? std::string("(no reason given)")
                                                                            : frames[i].failure_reason);
    detail::put_text(sheet, band_rect, status, cv::Point(band_rect.x + 6, band_rect.y + 38), 0.48, frame_color,
                     frames[i].success ? 1 : 2, width - 12.0, 0.32);
    cv::Mat small;
    cv::resize(cropped[i], small, cv::Size((cropped[i].cols + 1) / 2, (cropped[i].rows + 1) / 2), 0, 0,
               cv::INTER_AREA);
    const cv::Rect image_rect(x + border, y + border + band, small.cols, small.rows);
    sheet(image_rect).setTo(background);
    small.copyTo(sheet(image_rect));
  }
  return sheet;
}

std::vector<std::string> write_sequence_pngs(const std::vector<SequenceFrame>& frames, const std::string& directory,
                                             const std::string& prefix, const RenderOptions& options) {
  if (prefix.empty() || prefix.find('/') != std::string::npos) {
    throw InvalidArgumentError("write_sequence_pngs: prefix must be a non-empty file name without '/', got '" +
                               prefix + "'");
  }
  const std::vector<cv::Mat> images = render_sequence(frames, options);
  const std::filesystem::path dir(directory.empty() ? "." : directory);
  std::vector<std::string> written;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string path = (dir / frame_name(prefix, i, images.size())).string();
    write_png(path, images[i]);
    written.push_back(path);
  }
  const std::string overview = (dir / (prefix + "_overview.png")).string();
  write_png(overview, render_contact_sheet(frames, images, 0, options.header_height));
  written.push_back(overview);
  return written;
}

}  // namespace stap::render
