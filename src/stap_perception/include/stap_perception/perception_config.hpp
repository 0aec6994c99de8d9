#pragma once

/// @file
/// What perception is told about the cell, as plain config structs (stap_core/config.hpp): the AprilTag detector
/// with apriltag_ros's parameter names (`family`, `size`, `max_hamming`, `detector.{threads, decimate, blur,
/// refine, sharpening, debug}`, `tag.{ids, frames, sizes}`), where each tag frame is mounted (on the table or on
/// an object), the four boxes' HSV thresholds and sizes, and the box fit's settings.
/// config/perception/perception.yaml is the cell's file.

#include <array>
#include <string>
#include <vector>

#include "stap_core/config.hpp"

namespace stap::perception {

/// apriltag_ros `detector.*`: the C library's apriltag_detector_t fields.
struct DetectorConfig {
  int threads = 1;           ///< nthreads
  double decimate = 1.0;     ///< quad_decimate: quads are searched at 1/decimate resolution (faster, far tags lost)
  double blur = 0.0;         ///< quad_sigma: Gaussian blur before the quad search (negative: sharpen)
  bool refine = true;        ///< refine_edges
  double sharpening = 0.25;  ///< decode_sharpening
  bool debug = false;        ///< the library's debug images (written to the working directory)

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("threads", threads, "detector threads", Range{1, 64});
    a.field("decimate", decimate, "quad decimation", Range{1.0, 8.0});
    a.field("blur", blur, "quad sigma [px]", Range{-5.0, 5.0});
    a.field("refine", refine, "refine edges");
    a.field("sharpening", sharpening, "decode sharpening", Range{0.0, 2.0});
    a.field("debug", debug, "write debug images");
  }
};

/// apriltag_ros `tag.*`: the known tags; ids[i] is published as frames[i] with edge length sizes[i] (metres; the
/// black square's edge, as the library means it). An id not listed is ignored.
struct TagListConfig {
  std::vector<int> ids;
  std::vector<std::string> frames;
  std::vector<double> sizes;

  template <class Archive>
  void serialize(Archive& a) {
    a.field("ids", ids, "tag ids");
    a.field("frames", frames, "frame name of each id");
    a.field("sizes", sizes, "edge length of each id [m] (default: size)");
  }
};

struct AprilTagConfig {
  std::string family = "36h11";  ///< apriltag_ros spelling; "tag36h11" is accepted too
  double size = 0.05;            ///< default tag edge [m]
  int max_hamming = 0;           ///< bit errors corrected (0..3)
  DetectorConfig detector;
  TagListConfig tag;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("family", family, "tag family (36h11, 25h9, 16h5, 36h10, Circle21h7, Standard41h12, ...)");
    a.field("size", size, "default tag edge [m]", Range{1e-3, 2.0});
    a.field("max_hamming", max_hamming, "bit errors corrected", Range{0, 3});
    a.field("detector", detector, "detector settings");
    a.field("tag", tag, "known tags");
  }
};

/// Where a tag frame is glued: on `object` ("table" = fixed in the world frame; or an object name such as
/// "hook", "rack"), its centre at `position` in the object's frame, face up, with the tag's x axis (the bitmap's
/// rightward direction) turned by `yaw` from the object's x axis.
struct TagMount {
  std::string frame;
  std::string object = "table";
  std::array<double, 3> position{0, 0, 0};
  double yaw = 0.0;

  template <class Archive>
  void serialize(Archive& a) {
    a.field("frame", frame, "tag frame (one of tag.frames)");
    a.field("object", object, "table or the object carrying the tag");
    a.field("position", position, "tag centre in the object frame [m]");
    a.field("yaw", yaw, "tag x axis from the object x axis [rad]");
  }
};

/// One box: its name, colour thresholds (OpenCV HSV: H in [0, 180), S and V in [0, 256); h_min > h_max wraps
/// around red) and full extents.
struct BoxColorConfig {
  std::string name;
  std::array<int, 3> hsv_min{0, 0, 0};
  std::array<int, 3> hsv_max{179, 255, 255};
  std::array<double, 3> size{0.05, 0.05, 0.1};

  template <class Archive>
  void serialize(Archive& a) {
    a.field("name", name, "box name, e.g. red_box");
    a.field("hsv_min", hsv_min, "lower H, S, V");
    a.field("hsv_max", hsv_max, "upper H, S, V (H below hsv_min's wraps around)");
    a.field("size", size, "box extents x, y, z [m]");
  }
};

/// The box fit (box_fit.hpp).
struct BoxFitConfig {
  int min_pixels = 40;              ///< fewer colour pixels: the box is not seen
  int open_kernel = 3;              ///< morphological opening of each mask [px] (1 = none)
  double residual_scale = 1.0;      ///< Cauchy scale of the silhouette residuals [px]
  double tipped_margin = 0.7;       ///< tipped if its fit cost is below this fraction of the upright one
  double max_residual = 3.0;        ///< RMS residual above which a box is rejected [px]
  double support_margin = 0.02;     ///< a box is on the rack when its centre is this far inside its top [m]
  double min_confidence = 0.3;      ///< boxes below it are rejected (mostly hidden boxes fit badly)

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("min_pixels", min_pixels, "least colour pixels of a seen box", Range{1, 1000000});
    a.field("open_kernel", open_kernel, "opening kernel [px]", Range{1, 15});
    a.field("residual_scale", residual_scale, "robust residual scale [px]", Range{0.05, 20.0});
    a.field("tipped_margin", tipped_margin, "tipped cost ratio", Range{0.0, 1.0});
    a.field("max_residual", max_residual, "largest accepted RMS residual [px]", Range{0.1, 100.0});
    a.field("support_margin", support_margin, "rack top margin [m]", Range{-0.2, 0.2});
    a.field("min_confidence", min_confidence, "least confidence of a reported box", Range{0.0, 1.0});
  }
};

/// A tagged object (hook, rack): what its world-state entry carries besides the pose, and the height of its frame
/// when it rests on the table (the plane its tags are intersected with).
struct TaggedObjectConfig {
  std::string name;
  std::string kind = "hook";  ///< "hook" or "rack"
  double resting_z = 0.02;
  std::array<double, 3> box_size{0, 0, 0};  ///< rack: full extents
  double head_length = 0.0;                  ///< hook only
  double handle_length = 0.0;
  double handle_y = 0.0;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Choices;
    a.field("name", name, "object name (the mounts' object)");
    a.field("kind", kind, "hook or rack", Choices{"hook", "rack"});
    a.field("resting_z", resting_z, "frame height when resting on the table [m]");
    a.field("box_size", box_size, "rack extents [m]");
    a.field("head_length", head_length, "hook head length [m]");
    a.field("handle_length", handle_length, "hook handle length [m]");
    a.field("handle_y", handle_y, "hook handle_y");
  }
};

struct PerceptionConfig {
  AprilTagConfig apriltag;
  std::vector<TagMount> mounts;
  std::vector<TaggedObjectConfig> objects;
  std::vector<BoxColorConfig> boxes;
  BoxFitConfig fit;
  /// A tagged object rests on the table when its tag corners fit the resting pose within this RMS reprojection
  /// error [px]; otherwise its largest tag's 6-DoF pose is reported when that fits better.
  double planar_max_residual = 1.5;
  /// Largest RMS reprojection error of the table tags' corners [px]; above it the table frame is not trusted.
  double max_table_reprojection = 3.0;
  /// The table's own state entry: its frame's centre in the world (the table tags define the world frame).
  std::array<double, 3> table_center{0.3, 0.0, -0.025};
  std::array<double, 3> table_size{1.2, 0.9, 0.05};
  /// How far a resting object sits into what holds it up [m]: its tags and its silhouette are fitted that much
  /// below the nominal heights (resting_z, the table's top, the rack's top). 0 for rigid contacts; the simulated
  /// cell's contacts allow stap_sim's surface_layer (1 mm) of interpenetration, and its objects rest there.
  double support_depth = 0.0;

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Range;
    a.field("apriltag", apriltag, "AprilTag detector (apriltag_ros names)");
    a.field("mounts", mounts, "where each tag frame is mounted");
    a.field("objects", objects, "the tagged objects (hook, rack)");
    a.field("boxes", boxes, "the boxes: names, HSV thresholds, sizes");
    a.field("fit", fit, "box fit");
    a.field("planar_max_residual", planar_max_residual, "resting fit RMS limit [px]", Range{0.01, 100.0});
    a.field("max_table_reprojection", max_table_reprojection, "table tag RMS reprojection limit [px]",
            Range{0.01, 100.0});
    a.field("table_center", table_center, "table frame in the world [m]");
    a.field("table_size", table_size, "table extents [m]");
    a.field("support_depth", support_depth, "how far a resting object sits into its support [m]", Range{0.0, 0.01});
  }
};

/// Loads and checks a perception config (YAML). @throws stap::ConfigError naming the key: unreadable file, bad
/// YAML, unknown key, ids/frames/sizes of different lengths, a mount naming an unknown frame, no table tag.
PerceptionConfig load_perception_config(const std::string& path);
/// The checks of load_perception_config on a config built in code.
void validate(const PerceptionConfig& config);

/// Edge length of tag `index` (tag.sizes[index], or size when sizes is empty).
double tag_size(const AprilTagConfig& config, std::size_t index);

}  // namespace stap::perception
