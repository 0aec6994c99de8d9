#pragma once

/// @file
/// Pictures of an executed (or planned) skill sequence: one scene image per step and an overview sheet.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stap_core/snapshot.hpp"
#include "stap_render/render.hpp"

namespace stap::render {

/// One step of a sequence: the state to draw (usually the state after the step) and what happened.
struct SequenceFrame {
  WorldSnapshot state;
  /// Header title of the frame, e.g. "2/4 pull(blue_box, hook) a=[0.12, -0.40, 0.05, 0.90]".
  std::string caption;
  bool success = true;
  /// Why the step failed, written in red on the frame; ignored when `success`.
  std::string failure_reason;
  /// Per-frame overlays, added to RenderOptions::trace / ghost_arm_joints (e.g. the step's executed EE path).
  std::vector<Eigen::Vector3d> trace;
  std::vector<std::array<double, 7>> ghost_arm_joints;
};

/// One image per frame (render_scene with title = caption, or "options.title | caption" when options.title is
/// set). The subtitle is "step succeeded" in green or "FAILED: <reason>" in red, and a failed frame gets a red
/// frame around the image.
std::vector<cv::Mat> render_sequence(const std::vector<SequenceFrame>& frames, const RenderOptions& options = {});

/// An overview sheet of already rendered frames: a grid of half-size tiles, `columns` wide (0 = about square,
/// at most 4), each under a band with its caption and status (green "succeeded" or the red failure reason)
/// inside a green or red border, and a title line saying how many steps failed. `header_crop` rows are cut
/// off the top of every image first (pass RenderOptions::header_height: the band repeats the header, larger).
/// Empty `frames` gives a small image saying "no frames".
/// @throws InvalidArgumentError if `images` and `frames` differ in length, an image is empty or not CV_8UC3,
/// columns < 0, or header_crop < 0 or not less than an image's height.
cv::Mat render_contact_sheet(const std::vector<SequenceFrame>& frames, const std::vector<cv::Mat>& images,
                             int columns = 0, int header_crop = 0);

/// Renders the frames and writes `<directory>/<prefix>_00.png`, `<prefix>_01.png`, ... (three digits when
/// there are more than 100 frames) and the overview `<prefix>_overview.png`, creating `directory` if needed. Returns the paths
/// written, frames first, the overview last.
/// @throws InvalidArgumentError if `prefix` is empty or contains '/'; RenderIoError if a file cannot be written.
std::vector<std::string> write_sequence_pngs(const std::vector<SequenceFrame>& frames, const std::string& directory,
                                             const std::string& prefix = "step", const RenderOptions& options = {});

}  // namespace stap::render
