#pragma once

#include <memory>

#include "skill_server/skill_service.hpp"
#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/SkillsPubSubTypes.h"

namespace skill_server {

/// Batched inference of the learned skills (DESIGN §4): services `<name>/policy_action`
/// (PolicyActionRequest → PolicyActionReply) and `<name>/rollout` (RolloutRequest → RolloutReply, a whole batch
/// of action plans or the policy rollout per call), and the latched topic `<name>/info` (SkillLibraryInfo:
/// skills, argument types, dimensions, model revision). Configure loads `library_directory` and fails with
/// the reason when a manifest does not match this build. Bad input gets INVALID_ARGUMENT naming the field
/// (skill_service.hpp); the server keeps serving.
///
/// Parameters: SkillServerConfig (library_directory, uncertainty, max_batch, max_top_k, max_steps,
/// num_threads, shuffle_other_objects); changes take effect at the next configure.
class SkillServer : public stap::dds::Component {
 public:
  explicit SkillServer(stap::dds::ComponentOptions options);
  ~SkillServer() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  SkillServerConfig config_;
  std::unique_ptr<SkillService> service_;
  std::unique_ptr<stap::dds::Publisher<stap::msg::SkillLibraryInfoPubSubType>> info_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::PolicyActionRequestPubSubType,
                                           stap::msg::PolicyActionReplyPubSubType>> policy_action_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::RolloutRequestPubSubType,
                                           stap::msg::RolloutReplyPubSubType>> rollout_;
};

}  // namespace skill_server
