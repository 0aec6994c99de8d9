#pragma once

/// The skills of a running skill_server as stap::planning::SkillModels: every rollout() is one
/// `<skills>/rollout` call carrying the whole batch (at most the server's max_batch, which the latched
/// `<skills>/info` gives, as do the signatures and the uncertainty models). The planners cannot tell it from
/// the in-process LibrarySkillModels.

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "stap_dds/service_client.hpp"
#include "stap_dds/subscription.hpp"
#include "stap_interfaces/msg/SkillsPubSubTypes.h"
#include "stap_planning/skill_models.hpp"

namespace planner_server {

class SkillServerModels : public stap::planning::SkillModels {
 public:
  struct Options {
    std::string service = "skills";  ///< the skill_server's name
    std::chrono::milliseconds timeout{30000};  ///< waiting for the info topic, and per rollout call
  };
  SkillServerModels(std::shared_ptr<stap::dds::Participant> participant, Options options);
  ~SkillServerModels() override;

  /// @throws stap::NotFoundError for a skill skill_server does not serve; stap::dds::ServiceError UNAVAILABLE
  ///         when no library info arrives within the timeout.
  const stap::nn::SkillSignature& signature(const std::string& skill) const override;
  bool has_uncertainty(const stap::planning::PlanningProblem& problem) const override;
  /// The skills' `uncertainty` of skills/info; "none" if one lacks it, the names joined when they differ.
  std::string uncertainty_model(const stap::planning::PlanningProblem& problem) const override;
  Eigen::Index max_batch() const override;
  const stap::NormalizationTable& normalization() const override;
  /// One Rollout call. @throws stap::InvalidArgumentError for a batch outside 1..max_batch() or a request
  ///         skill_server rejects; stap::dds::ServiceError with skill_server's code for its other errors
  ///         (TIMEOUT when it does not answer); std::runtime_error for a malformed reply.
  void rollout(const stap::planning::PlanningProblem& problem, Eigen::Index batch, const float* actions,
               const stap::planning::RolloutQuery& query, stap::nn::RolloutResult& result) override;

  /// The library info (waits for it as signature() does).
  const stap::msg::SkillLibraryInfo& info() const;

 private:
  Options options_;
  mutable stap::dds::Subscription<stap::msg::SkillLibraryInfoPubSubType> info_topic_;
  stap::dds::ServiceClient<stap::msg::RolloutRequestPubSubType, stap::msg::RolloutReplyPubSubType> client_;
  mutable std::mutex mutex_;
  mutable std::optional<stap::msg::SkillLibraryInfo> info_;  // set once, then read only
  mutable std::vector<stap::nn::SkillSignature> signatures_;
  mutable stap::NormalizationTable normalization_;
};

}  // namespace planner_server
