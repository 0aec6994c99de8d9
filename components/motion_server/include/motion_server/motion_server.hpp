#pragma once

#include <memory>

#include "motion_server/transit_service.hpp"
#include "stap_dds/component.hpp"
#include "stap_interfaces/msg/MotionPubSubTypes.h"
#include "stap_motion/panda_model.hpp"

namespace motion_server {

/// Collision-free transit paths for external callers (DESIGN §4): service `<name>/plan_transit`
/// (PlanTransitRequest → PlanTransitReply, idl/msg/Motion.idl). From start joints to goal joints or an
/// end-effector pose, in the request's scene, optionally carrying one of its objects; answers the trajectory
/// (waypoints and times, optionally sampled), the outcome and why. Bad input gets INVALID_ARGUMENT naming the
/// field (transit_service.hpp); the server keeps serving.
///
/// Parameters (MotionServerConfig): `planner.*` (TransitPlannerConfig: planner, time_limit, max_checks, range,
/// resolution, …), `safety_margin`, `max_time_limit`, `max_objects`, `max_samples`.
class MotionServer : public stap::dds::Component {
 public:
  explicit MotionServer(stap::dds::ComponentOptions options);
  ~MotionServer() override;

 protected:
  stap::dds::TransitionResult on_configure() override;
  stap::dds::TransitionResult on_cleanup() override;

 private:
  MotionServerConfig config_;
  stap::motion::PandaModel model_;
  std::unique_ptr<stap::dds::ServiceServer<stap::msg::PlanTransitRequestPubSubType,
                                           stap::msg::PlanTransitReplyPubSubType>> service_;
};

}  // namespace motion_server
