// The ROS camera-info YAML format, read with yaml-cpp: every bad key is named.
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "stap_core/errors.hpp"
#include "stap_perception/camera_model.hpp"

namespace stap::perception {

namespace {

std::vector<double> read_matrix(const YAML::Node& root, const std::string& key, int rows, int cols) {
  const YAML::Node node = root[key];
  if (!node) throw ConfigError(key, "missing");
  const YAML::Node data = node["data"];
  if (!node.IsMap() || !data || !data.IsSequence()) throw ConfigError(key, "expected {rows, cols, data: [...]}");
  if (node["rows"] && node["cols"] && (node["rows"].as<int>() != rows || node["cols"].as<int>() != cols)) {
    throw ConfigError(key, "expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix");
  }
  if (static_cast<int>(data.size()) != rows * cols) {
    throw ConfigError(key + ".data", "expected " + std::to_string(rows * cols) + " numbers, got " +
                                         std::to_string(data.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < data.size(); ++i) {
    try {
      out.push_back(data[i].as<double>());
    } catch (const YAML::Exception&) {
      throw ConfigError(key + ".data[" + std::to_string(i) + "]", "not a number");
    }
  }
  return out;
}

template <class T>
T read_scalar(const YAML::Node& root, const std::string& key, const T& fallback, bool required) {
  const YAML::Node node = root[key];
  if (!node) {
    if (required) throw ConfigError(key, "missing");
    return fallback;
  }
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(key, "malformed value '" + YAML::Dump(node) + "'");
  }
}

std::vector<double> read_list(const YAML::Node& node, const std::string& key, std::size_t n) {
  if (!node || !node.IsSequence() || node.size() != n) {
    throw ConfigError(key, "expected a list of " + std::to_string(n) + " numbers");
  }
  std::vector<double> out;
  for (const auto& v : node) out.push_back(v.as<double>());
  return out;
}

}  // namespace

CameraInfo parse_camera_info(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("", source + ": bad YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError("", source + ": expected a mapping of camera-info keys");
  try {
    CameraInfo info;
    info.camera_name = read_scalar<std::string>(root, "camera_name", info.camera_name, false);
    info.frame_id = read_scalar<std::string>(root, "frame_id", info.frame_id, false);
    info.parent_frame = read_scalar<std::string>(root, "parent_frame", info.parent_frame, false);
    info.width = read_scalar<int>(root, "image_width", 0, true);
    info.height = read_scalar<int>(root, "image_height", 0, true);
    if (info.width <= 0) throw ConfigError("image_width", "must be positive, got " + std::to_string(info.width));
    if (info.height <= 0) throw ConfigError("image_height", "must be positive, got " + std::to_string(info.height));
    const std::vector<double> k = read_matrix(root, "camera_matrix", 3, 3);
    if (!(k[0] > 0)) throw ConfigError("camera_matrix.data[0]", "focal length fx must be positive, got " + std::to_string(k[0]));
    if (!(k[4] > 0)) throw ConfigError("camera_matrix.data[4]", "focal length fy must be positive, got " + std::to_string(k[4]));
    info.fx = k[0];
    info.cx = k[2];
    info.fy = k[4];
    info.cy = k[5];
    const std::string model = read_scalar<std::string>(root, "distortion_model", "plumb_bob", false);
    if (model != "plumb_bob" && model != "rational_polynomial") {
      throw ConfigError("distortion_model", "expected plumb_bob, got '" + model + "'");
    }
    if (root["distortion_coefficients"]) {
      const YAML::Node d = root["distortion_coefficients"];
      const int n = d["data"] && d["data"].IsSequence() ? static_cast<int>(d["data"].size()) : 0;
      if (n != 0 && n != 4 && n != 5) throw ConfigError("distortion_coefficients.data", "expected 0, 4 or 5 numbers");
      const std::vector<double> values = n ? read_matrix(root, "distortion_coefficients", 1, n) : std::vector<double>{};
      for (int i = 0; i < n; ++i) info.distortion[i] = values[i];
    }
    if (root["rectification_matrix"]) {
      const std::vector<double> r = read_matrix(root, "rectification_matrix", 3, 3);
      info.rectification = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.data());
    }
    if (root["projection_matrix"]) {
      const std::vector<double> p = read_matrix(root, "projection_matrix", 3, 4);
      info.projection = Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(p.data());
    } else {
      info.projection << info.fx, 0, info.cx, 0, 0, info.fy, info.cy, 0, 0, 0, 1, 0;
    }
    if (const YAML::Node pose = root["parent_from_camera"]) {
      const std::vector<double> t = read_list(pose["position"], "parent_from_camera.position", 3);
      const std::vector<double> q = read_list(pose["orientation"], "parent_from_camera.orientation", 4);
      const Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);
      if (rotation.norm() < 1e-6) throw ConfigError("parent_from_camera.orientation", "zero quaternion [x, y, z, w]");
      info.parent_from_camera = Eigen::Translation3d(t[0], t[1], t[2]) * rotation.normalized();
    }
    return info;
  } catch (const ConfigError& e) {
    throw ConfigError(e.key(), source + ": " + std::string(e.what()));
  } catch (const YAML::Exception& e) {
    throw ConfigError("", source + ": " + e.what());
  }
}

CameraInfo load_camera_info(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("", "camera file '" + path + "': cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return parse_camera_info(text.str(), "camera file '" + path + "'");
}

std::string camera_info_to_yaml(const CameraInfo& info) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  auto matrix = [&](const char* key, int rows, int cols, const double* data) {
    out << YAML::Key << key << YAML::Value << YAML::BeginMap << YAML::Key << "rows" << YAML::Value << rows
        << YAML::Key << "cols" << YAML::Value << cols << YAML::Key << "data" << YAML::Value << YAML::Flow
        << YAML::BeginSeq;
    for (int i = 0; i < rows * cols; ++i) out << data[i];
    out << YAML::EndSeq << YAML::EndMap;
  };
  out << YAML::BeginMap;
  out << YAML::Key << "camera_name" << YAML::Value << info.camera_name;
  out << YAML::Key << "frame_id" << YAML::Value << info.frame_id;
  out << YAML::Key << "parent_frame" << YAML::Value << info.parent_frame;
  out << YAML::Key << "image_width" << YAML::Value << info.width;
  out << YAML::Key << "image_height" << YAML::Value << info.height;
  const double k[9] = {info.fx, 0, info.cx, 0, info.fy, info.cy, 0, 0, 1};
  matrix("camera_matrix", 3, 3, k);
  out << YAML::Key << "distortion_model" << YAML::Value << "plumb_bob";
  matrix("distortion_coefficients", 1, 5, info.distortion.data());
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r = info.rectification;
  matrix("rectification_matrix", 3, 3, r.data());
  const Eigen::Matrix<double, 3, 4, Eigen::RowMajor> p = info.projection;
  matrix("projection_matrix", 3, 4, p.data());
  const Eigen::Vector3d t = info.parent_from_camera.translation();
  const Eigen::Quaterniond q(info.parent_from_camera.linear());
  out << YAML::Key << "parent_from_camera" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << t.x() << t.y() << t.z()
      << YAML::EndSeq;
  out << YAML::Key << "orientation" << YAML::Value << YAML::Flow << YAML::BeginSeq << q.x() << q.y() << q.z()
      << q.w() << YAML::EndSeq;
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace stap::perception
