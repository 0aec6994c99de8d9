#pragma once

/// @file
/// What skill_server's services do, without DDS: validate a request, convert it to the library's types, run
/// the skill library (stap::nn::SkillLibrary, stap::nn::BatchedRollout) and fill the reply. The component
/// (skill_server.hpp) only binds this to DDS; tests call it in-process.
///
/// Validation (stap::InvalidArgumentError naming the field, answered INVALID_ARGUMENT):
///   - state / initial_state: at most 7 objects, names non-empty and unique, kinds table/box/hook/rack,
///     every number finite;
///   - a skill call: a skill of the library, an argument count within its signature, arguments that name
///     distinct objects of the state;
///   - rollout: 1 ≤ skeleton length ≤ max_steps, 1 ≤ batch ≤ max_batch, given actions exactly T·B·4 finite
///     values in [−1, 1], top_k ≤ min(batch, max_top_k), uncertainty only when the library has a model.

#include <memory>
#include <mutex>
#include <string>

#include "stap_core/config.hpp"
#include "stap_interfaces/msg/Skills.h"
#include "stap_nn/rollout.hpp"
#include "stap_nn/skill_library.hpp"

namespace skill_server {

/// The component's parameters.
struct SkillServerConfig {
  std::string library_directory = "models";  ///< relative paths: from the working directory
  /// none | ensemble (<skill>/ensemble.*, or a dataset skill's Q-heads) | critic_heads | scod (SCOD on the
  /// Q-heads, factors from <skill>/scod_calibration.safetensors, cached in scod_cache)
  std::string uncertainty = "none";
  std::string scod_cache;                    ///< SCOD factor cache; "" = $STAP_SCOD_CACHE, $XDG_CACHE_HOME/stap/scod
  int max_batch = 100000;
  int max_top_k = 100;
  int max_steps = 16;
  int num_threads = 2;
  bool shuffle_other_objects = false;        ///< shuffle the non-argument objects (seeded by the request)

  template <class Archive>
  void serialize(Archive& a) {
    using stap::config::Choices;
    using stap::config::Range;
    a.field("library_directory", library_directory, "skill library directory (models/)");
    a.field("uncertainty", uncertainty, "uncertainty model of Q",
            Choices{"none", "ensemble", "critic_heads", "scod"});
    a.field("scod_cache", scod_cache, "SCOD factor cache directory; empty: $STAP_SCOD_CACHE, ~/.cache/stap/scod");
    a.field("max_batch", max_batch, "most action plans per Rollout call", Range{1, 10000000});
    a.field("max_top_k", max_top_k, "most best samples whose states a Rollout returns", Range{0, 100000});
    a.field("max_steps", max_steps, "longest skeleton", Range{1, 64});
    a.field("num_threads", num_threads, "threads of the rollout", Range{1, 256});
    a.field("shuffle_other_objects", shuffle_other_objects,
            "shuffle the non-argument objects of the policy state, as the reference encoder");
  }
};

class SkillService {
 public:
  /// Loads the library. @throws stap::nn::ModelMismatchError / FileFormatError with the reason.
  explicit SkillService(const SkillServerConfig& config);
  ~SkillService();

  stap::msg::SkillLibraryInfo info() const;
  /// @throws stap::InvalidArgumentError (see the file comment).
  stap::msg::PolicyActionReply policy_action(const stap::msg::PolicyActionRequest& request);
  /// @throws stap::InvalidArgumentError (see the file comment).
  stap::msg::RolloutReply rollout(const stap::msg::RolloutRequest& request);

 private:
  SkillServerConfig config_;
  std::unique_ptr<stap::nn::SkillLibrary> library_;
  std::unique_ptr<stap::nn::ThreadPool> pool_;
  std::mutex mutex_;  // one rollout at a time: the engine's buffers are shared
  stap::nn::BatchedRollout engine_;
  stap::nn::RolloutResult result_;
};

}  // namespace skill_server
