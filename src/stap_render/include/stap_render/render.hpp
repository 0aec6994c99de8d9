#pragma once

/// @file
/// Pictures of a table scene: what a user looks at to see why a plan failed.
///
/// render_scene() draws one WorldSnapshot as an image of two views side by side, under a header band (title
/// and subtitle lines) and over a footer band (end effector, gripper, held object, arm joints):
///
///   +-----------------------------------------------------------------------+  header_height
///   | title                                                                 |
///   | subtitle (neutral, green or red)                                      |
///   +-----------------------------------+-----------------------------------+
///   | top view: orthographic from above | oblique view: perspective camera  |  view_height
///   | x up the image, y to the left     | front-right-above the table       |
///   +-----------------------------------+-----------------------------------+
///   | ee (x, y, z) yaw | gripper | holding | q                              |  footer_height
///   +-----------------------------------------------------------------------+
///     view_width                          view_width
///
/// Both views show the table with a 0.1 m grid, the objects (boxes, hook, rack) shaded from one light, the
/// Panda arm from `arm_joints` (PandaModel link frames and collision capsules; the gripper body and pads from
/// `gripper_opening`), the robot base, the end-effector frame of `end_effector`, the world frame at the
/// origin and object names. The top view adds the workspace boundary (x >= 0.40 and r < 0.70), the operational
/// zone x in [0.50, 0.60) and the obstruction zone x >= 0.575 (reference §1.2), tick labels in metres and a
/// scale bar; the arm is drawn translucent there so objects under it stay visible. Objects with a non-finite
/// pose are left out and listed in the footer; the table is drawn even when the snapshot has none.
///
/// The arm is drawn as its collision geometry (PandaModel::collision_geometry(): capsules inflated about 1 cm
/// over the real housings, so it looks chunkier than a Panda), which is also what the collision checker sees.
/// Solids are ordered by the painter's algorithm, part by part (box faces, rack slabs and legs, 8 cm pieces of the
/// hook's cylinders, link capsules), far to near; parts that interpenetrate can still come out in the wrong order.
/// The oblique camera looks from the front, so world +y is to the right there but to the left in the top view:
/// both views draw the world frame at the origin (x red, y green, z blue).
///
/// Colours come from object_color(): boxes by the colour word in their name (blue_box, red_box, yellow_box,
/// cyan_box, green/orange/purple/...), otherwise a stable colour from a hash of the name.
///
/// Text uses OpenCV's Hershey fonts, which have ASCII only: other characters are written as '?'. Lines too
/// long for the image are shrunk, then cut with "...".

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stap_core/object_state.hpp"
#include "stap_core/snapshot.hpp"

namespace stap::render {

/// An 8-bit RGB colour. OpenCV images are BGR: use bgr() to draw with it, and read pixels as cv::Vec3b
/// {blue, green, red}.
struct Color {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;

  /// The colour as an OpenCV BGR scalar.
  cv::Scalar bgr() const { return cv::Scalar(b, g, r); }
};

bool operator==(const Color& a, const Color& b);
bool operator!=(const Color& a, const Color& b);

/// Base (unshaded) colour of an object. Boxes: the first colour word found in the name ("blue", "red",
/// "yellow", "cyan", "green", "orange", "purple", "magenta", "white", "black", "grey"/"gray"), else a colour
/// picked by a stable hash of the name from a palette distinct from those. Hook: purple-grey; rack: wood
/// brown; table: light beige.
Color object_color(const std::string& name, ObjectKind kind);

/// Colours of the non-object parts, for tests and legends.
namespace colors {
inline constexpr Color kArm{222, 224, 228};
inline constexpr Color kGripper{70, 72, 78};
inline constexpr Color kTrace{200, 0, 170};
inline constexpr Color kGhostArm{120, 160, 230};
inline constexpr Color kSuccess{0, 140, 40};
inline constexpr Color kFailure{215, 0, 0};
inline constexpr Color kText{30, 30, 30};
inline constexpr Color kBackground{246, 246, 244};
}  // namespace colors

/// Style of the subtitle line of the header.
enum class TextStyle {
  kNormal,   ///< dark grey
  kSuccess,  ///< green (colors::kSuccess)
  kFailure,  ///< red (colors::kFailure); render_scene also draws a red frame around the image
};

/// The fixed perspective camera of the oblique view. `eye` and `target` in world metres; the image's up is the
/// projection of world +z.
struct ObliqueCamera {
  Eigen::Vector3d eye{1.95, -1.30, 1.30};
  Eigen::Vector3d target{0.36, 0.02, 0.12};
  /// Vertical field of view, degrees, over the view's height.
  double vertical_fov_deg = 37.0;
};

struct RenderOptions {
  /// Size of each of the two views, pixels. The image is 2·view_width wide and
  /// header_height + view_height + footer_height tall (see scene_image_size()).
  int view_width = 600;
  int view_height = 680;
  int header_height = 56;
  int footer_height = 28;

  /// Top view: pixels per metre, and the world (x, y) drawn at the centre of the view.
  double top_view_scale = 450.0;
  Eigen::Vector3d top_view_center{0.30, 0.0, 0.0};

  ObliqueCamera oblique;

  /// Header lines. An empty title becomes "STAP scene".
  std::string title;
  std::string subtitle;
  TextStyle subtitle_style = TextStyle::kNormal;

  bool draw_arm = true;     ///< the arm and gripper from arm_joints (the base is always drawn)
  bool draw_zones = true;   ///< workspace boundary and operational/obstruction zones
  bool draw_labels = true;  ///< object names next to the objects
  bool draw_grid = true;    ///< 0.1 m grid on the table

  /// Overlay: a planned end-effector trace (world points, metres), drawn as a magenta polyline with a hollow
  /// circle at the start and an arrow at the end, on top of everything in both views.
  std::vector<Eigen::Vector3d> trace;
  /// Overlay: ghost arm poses (joint vectors, radians), drawn translucent light blue in both views, e.g. the
  /// pre-grasp and post-grasp configurations of a plan.
  std::vector<std::array<double, 7>> ghost_arm_joints;
};

/// Width and height of the image render_scene() returns for `options`.
cv::Size scene_image_size(const RenderOptions& options);

/// Draws `snapshot` (see the file comment). Returns an 8-bit BGR image (CV_8UC3) of scene_image_size(options).
/// @throws InvalidArgumentError if a size in `options` is not positive (or absurd: views over 8192 pixels),
/// the top-view scale is not positive and finite, or the oblique camera is degenerate (eye = target, or
/// looking straight down, or a field of view outside (1°, 170°)).
cv::Mat render_scene(const WorldSnapshot& snapshot, const RenderOptions& options = {});

}  // namespace stap::render
