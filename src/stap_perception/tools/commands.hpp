#pragma once
// The subcommands of the stap_perception program.
#include <cstdint>
#include <string>
#include <vector>

namespace stap::perception::tools {

struct CommonOptions {
  std::string camera;   // camera YAML (default: config/perception/camera.yaml)
  std::string config;   // perception YAML (default: config/perception/perception.yaml)
};

struct EvaluateOptions {
  CommonOptions common;
  int scenes = 200;
  std::vector<std::string> tasks;  // empty: the nine evaluation tasks
  std::uint64_t seed = 0;
  double decimate = 1.0;
  bool no_noise = false;
  std::string csv;                 // per-object rows
  std::string out;                 // overlays of scenes with a miss, an invention or a large error
};
int evaluate(const EvaluateOptions& o);

/// The default config files: $STAP_PERCEPTION_CONFIG_DIR, else the installed share/stap_perception/config.
std::string default_config_file(const std::string& name);

}  // namespace stap::perception::tools
